# interlock wheel studies/configs/wheel_tiny.yaml — a tiny wheel case for tests and the tiny
# diagnosis study: one layer of 10 mm tri-spheres (853 grains, bed seed 3) under a 50 mm wheel at
# 20 N, driven fast (10 rad/s) so that it travels 1.5-4.5 grain sizes in 0.1 s. ~20 s a case on
# one core (a polyhedral bed: ~90 s). Not a soil model: one run scatters by ~2.6 N and ~1.8 mm.
preset: quick
bed:
  preset: quick
  bed: {name: tiny, length_m: 0.24, width_m: 0.1, depth_m: 0.03, layers: 1, closed_loop: false, seed: 3}
  grain: {shape: trisphere, equivalent_diameter_m: 0.01}
  run: {rest_energy: 1.0e-4, max_settle_time_s: 0.3}
wheel: {radius_m: 0.05, width_m: 0.06, cleats: 12, cleat_height_m: 0.003, segments: 48}
rig: {slips: [0.1], omegas_rad_s: [10], load_N: 20, ramp_time_s: 0.02, spinup_time_s: 0.01, drive_time_s: 0.1,
      margin_m: 0.03, start_x_m: 0.05, output_interval_s: 0.002, vertical_damping_Ns_m: 100}
output: {checkpoint_every_s: 0, vtk_snapshots: 0}
threads: 1
