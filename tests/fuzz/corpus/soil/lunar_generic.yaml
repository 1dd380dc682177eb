name: Generic lunar simulant (Wong-Reece codes)
provenance: >-
  A set often reused in Wong-Reece codes and credited there to Ishigami et al. (2007); via
  shared/reference/soils.md. a0 = 0.40, a1 = 0.15 in those codes are the theta_m coefficients
  c1, c2 used here.
caveats: >-
  Not checked against the original publication. The source set gives no shear deformation
  modulus K; the 1.0e-2 m below is interlock's assumption, not a published value: replace it
  before drawing conclusions that depend on the slip response.
cohesion_Pa: 800
friction_angle_deg: 37.2
shear_deformation_modulus_m: 1.0e-2
pressure_sinkage:
  form: bekker
  k_c: 1.37e3
  k_phi: 8.14e5
  n: 1.0
exit_angle_deg: 0
theta_m: {c1: 0.40, c2: 0.15}
