# interlock wheel studies/configs/wheel_ding_smooth_polyhedron.yaml — Ding et al. (2011)'s smooth wheel
# (wheel_ding_smooth.yaml) on the quick bed of polyhedra: the same box, layers, target packing and
# volume-equivalent size as the tri-sphere bed, at half the step (a 70 GPa wheel on angular grains).
# Lab data: studies/data/ding2011_smooth.csv.
preset: quick
bed: {preset: quick, grain: {shape: polyhedron}}
wheel: {radius_m: 0.15735, width_m: 0.165, cleats: 0}   # 27.5 mm from each side wall of the 0.22 m box
rig:
  slips: [0, 0.1, 0.2, 0.3, 0.4, 0.6]
  load_N: 80
  dt_scale: 0.5
output: {dir: ../../out/wheel-ding-smooth-polyhedron}
