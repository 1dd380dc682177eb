name: MMS-like, set B
provenance: >-
  Same source as set A (D. Melanz's public wheel-soil model code accompanying Jayakumar et al.
  2014, J. Terramechanics 54:37-57), second parameter set; via shared/reference/soils.md.
caveats: >-
  Kept as transcribed, not as a default: with these values DP falls as driving slip rises
  (docs/wong_reece_soils.md), unlike the measured curves; mms_default.yaml is the shipped soil.
  Unconfirmed as the paper's fitted values. The plate width inside k_eq is not stated; taken as
  the wheel width (b_plate_m: 0).
cohesion_Pa: 139
friction_angle_deg: 34.74
shear_deformation_modulus_m: 5.15e-4
pressure_sinkage:
  form: reece
  k_eq_Pa: 2.54e5
  b_plate_m: 0
  n: 1.387
exit_angle_deg: 0
theta_m: {c1: 0.43, c2: 0.32}
