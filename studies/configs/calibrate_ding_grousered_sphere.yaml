# interlock calibrate studies/configs/calibrate_ding_grousered_sphere.yaml — the grousered wheel of
# Ding et al. (2011) calibrated as calibrate_ding_grousered.yaml does it for tri-spheres (friction
# 0.3 / 0.55 / 0.8 at packing 0.62, fitted at slips <= 0.2, predicted at 0.3 and 0.4), on the
# sphere bed: the same calibration for another shape, so the fits can be set side by side.
base: wheel_ding_grousered_sphere.yaml
measured: ../data/ding2011_grousered.csv
fit_slips: [0, 0.1, 0.2]
packings: [0.62]
frictions: [0.3, 0.55, 0.8, 1.0, 1.2]
predict: true
include_unsteady: true   # the quick drive leaves some low-slip cases unsteady; scored anyway
output: {dir: ../../out/calibrate-ding-grousered-sphere}
jobs: 2
threads: 1
