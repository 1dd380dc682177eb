# Wong-Reece inputs for a wheel of r = 0.13 m, b = 0.16 m (the MER test wheel).
name: MMS-like, set A (mean values)
provenance: >-
  Public wheel-soil model code of D. Melanz (2013-2015), a co-author of Jayakumar et al. (2014),
  "Scalability of classical terramechanics models for lightweight vehicle applications
  incorporating stochastic modeling and uncertainty propagation", J. Terramechanics 54:37-57,
  which compares Wong-Reece predictions with single-wheel measurements from the same laboratory
  as the reference paper. Transcribed from interlock's shared/reference/soils.md.
caveats: >-
  Kept as transcribed, not as a default: with these values DP falls as driving slip rises
  (docs/wong_reece_soils.md), unlike the measured curves; mms_default.yaml is the shipped soil.
  That these are that paper's fitted values is likely but not confirmed. Spreads (1 sigma):
  phi +-2.88 deg, c +-415 Pa, K +-7.5e-5 m, k_eq +-1.3e4 Pa, n +-0.14. The plate width inside
  k_eq is not stated; interlock takes it as the wheel width (b_plate_m: 0), so
  sigma = k_eq (z / 0.16 m)^n for this wheel.
cohesion_Pa: 715
friction_angle_deg: 33.08
shear_deformation_modulus_m: 5.57e-4
pressure_sinkage:
  form: reece
  k_eq_Pa: 1.41e5
  b_plate_m: 0
  n: 0.89
exit_angle_deg: -5
theta_m: {c1: 0.43, c2: 0.32}
