# interlock wheel studies/configs/wheel_ding_grousered_sphere.yaml — Ding et al. (2011)'s grousered
# wheel (wheel_ding_grousered.yaml) on the quick bed of spheres: the same box, layers, target
# packing and volume-equivalent size as the tri-sphere bed. Lab data: studies/data/ding2011_grousered.csv.
preset: quick
bed: {preset: quick, grain: {shape: sphere}}
wheel: {radius_m: 0.15735, width_m: 0.165, cleats: 30, cleat_height_m: 0.010, cleat_thickness_m: 0.003}
rig:
  slips: [0, 0.1, 0.2, 0.3, 0.4]
  load_N: 80
output: {dir: ../../out/wheel-ding-grousered-sphere}
