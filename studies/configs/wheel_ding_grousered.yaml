# interlock wheel studies/configs/wheel_ding_grousered.yaml — Ding et al. (2011)'s grousered wheel:
# the smooth wheel of wheel_ding_smooth.yaml with grousers labelled "30 x 10 mm" in the
# digitised table, read as 30 radial grousers 10 mm high (3 mm thick: not given; the quick
# preset's cleat thickness). Lab data: studies/data/ding2011_grousered.csv.
preset: quick
bed: {preset: quick}
wheel: {radius_m: 0.15735, width_m: 0.165, cleats: 30, cleat_height_m: 0.010, cleat_thickness_m: 0.003}
rig:
  slips: [0, 0.1, 0.2, 0.3, 0.4]
  load_N: 80
output: {dir: ../../out/wheel-ding-grousered}
