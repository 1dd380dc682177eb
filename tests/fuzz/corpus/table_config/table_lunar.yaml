# Classical Wong-Reece table for the MER test wheel (paper's slips, plus braking).
wheel:
  radius_m: 0.13
  width_m: 0.16
  cleat_height_m: 0.005
  cleat_radius_factor: 0.0   # 1.0: rim + full cleat height as the effective radius
source: wong-reece
soil: base_soil.yaml
loads_N: [110]
slips: [-0.5, -0.1, 0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99]
output:
  csv: ../../out/table_lunar.csv
  json: ../../out/table_lunar.json
