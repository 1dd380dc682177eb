# interlock's default Wong-Reece soil for the MER test wheel (r = 0.13 m, b = 0.16 m).
name: MMS-like default (set A strength, assumed slip response)
provenance: >-
  Strength and pressure-sinkage (c, phi, k_eq, n, exit angle, c1) from MMS set A
  (transcribed/mms_set_a.yaml: D. Melanz's public wheel-soil model code accompanying Jayakumar
  et al. 2014, J. Terramechanics 54:37-57, via shared/reference/soils.md). The shear
  deformation modulus K and the theta_m slip coefficient c2 are NOT set A's: K = 1.0e-2 m and
  c2 = 0.15 are the values of interlock's generic lunar set (lunar_generic.yaml; c2 as a1 in
  the codes crediting Ishigami et al. 2007, K an interlock assumption there too).
caveats: >-
  Why K and c2 differ from set A: with set A's K = 0.557 mm the rim's kinematic slide at zero
  slip (about 2.4 mm at the exit angle under 110 N) already mobilises ~99 % of the shear
  strength, so thrust cannot grow with slip, and c2 = 0.32 deepens the sinkage with slip: DP
  falls from 49.6 N at i = 0.1 to 38.5 N at 0.99, where the MER and HIT single-wheel tests rise
  and level off. Over the scan K >= 10 mm with c2 <= 0.15 is where set A's DP stops falling
  (docs/wong_reece_soils.md). These two are therefore assumptions chosen for the curve's
  shape, not fitted: calibrate K and c2 against measured DP before trusting slip responses.
cohesion_Pa: 715
friction_angle_deg: 33.08
shear_deformation_modulus_m: 1.0e-2
pressure_sinkage:
  form: reece
  k_eq_Pa: 1.41e5
  b_plate_m: 0
  n: 0.89
exit_angle_deg: -5
theta_m: {c1: 0.43, c2: 0.15}
