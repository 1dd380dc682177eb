preset: quick
bed: {file: b/bed.ilbed}
wheel: {radius_m: 0.012, width_m: 0.02, cleats: 0, cleat_height_m: 0.0, segments: 24}
rig: {slips: [0.3], load_N: 1, ramp_time_s: 0.002, spinup_time_s: 0.001, drive_time_s: 0.004, margin_m: 0.005, start_x_m: 0.02, output_interval_s: 0.001}
output: {checkpoint_every_s: 0, vtk_snapshots: 0}
threads: 1
