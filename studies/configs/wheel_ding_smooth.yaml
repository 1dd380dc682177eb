# interlock wheel studies/configs/wheel_ding_smooth.yaml — Ding et al. (2011)'s smooth rigid wheel
# (r 157.35 mm, 165 mm wide, 80 N) on the quick tri-sphere bed, at the slips of the lab data
# (studies/data/ding2011_smooth.csv). Fields not given are the quick preset's (wheel_quick.yaml).
# The lab drove the wheel slowly; 2 rad/s is the DEM rate of the quick preset (0.31 m/s at i = 0).
preset: quick
bed: {preset: quick}
wheel: {radius_m: 0.15735, width_m: 0.165, cleats: 0}   # 27.5 mm from each side wall of the 0.22 m box
rig:
  slips: [0, 0.1, 0.2, 0.3, 0.4, 0.6]
  load_N: 80
output: {dir: ../../out/wheel-ding-smooth}
