# interlock calibrate studies/configs/calibrate_ding_smooth_polyhedron.yaml — Ding et al. (2011)'s smooth
# wheel calibrated as calibrate_ding_smooth.yaml does it for tri-spheres, on the polyhedral bed: the same
# calibration for another shape, so the fits can be set side by side.
base: wheel_ding_smooth_polyhedron.yaml
measured: ../data/ding2011_smooth.csv
fit_slips: [0, 0.1, 0.2]
packings: [0.62]
frictions: [0.1, 0.2, 0.3, 0.55, 0.8]
predict: true
include_unsteady: true   # the quick drive leaves some low-slip cases unsteady; scored anyway
output: {dir: ../../out/calibrate-ding-smooth-polyhedron}
jobs: 2
threads: 1
