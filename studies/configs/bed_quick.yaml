# interlock bed studies/configs/bed_quick.yaml — the quick preset written out, every field shown.
# Any field may be left out (the preset's value is used) or changed.
preset: quick
bed:
  name: quick
  length_m: 0.46          # box x (wheel travel)
  width_m: 0.22           # box y
  depth_m: 0.06           # bed depth: layers x grains per layer fill it at the target packing
  layers: 2               # each layer >= 2 grain sizes thick
  target_packing: 0.62    # solid fraction (Johnson et al.'s best fit)
  tolerance: 0.01
  settle_friction: 0.9    # the loose deposit
  min_friction: 0.0
  run_friction: 0.8       # the friction the bed is used at
  max_trials: 6
  closed_loop: true
  seed: 1
grain:
  shape: trisphere        # sphere | trisphere | polyhedron | ellipsoid
  circumscribed_radius_m: 0.009   # or equivalent_diameter_m (any shape)
  distribution: mono      # mono | uniform (spread = d_max/d_min) | lognormal (spread = sigma of ln d)
  trisphere_spacing_ratio: 1.0
  polyhedron: {vertices: 12, elongation: 0.8, flatness: 0.8, templates: 8}
  ellipsoid: {elongation: 0.8, flatness: 0.8}   # b/a and c/b (Zingg); 1, 1 is the sphere
material:
  shear_modulus_Pa: 5.0e7
  poisson: 0.3
  density_kgm3: 2875
  restitution: 0.5
  wall_friction: 0.5
run:
  dt_safety: 0.2          # time step = 0.2 x the smallest Rayleigh time
  rest_energy: 1.0e-5     # at rest: kinetic energy below 1e-5 x (total mass x g x grain size)
  max_settle_time_s: 1.0
  freeze_depth_d: 0       # hold grains more than this many grain sizes below each new layer while it
                          # settles (0: hold none); all are released, and the bed settles once more,
                          # after the last layer (docs/beds.md, "Holding the layers below")
