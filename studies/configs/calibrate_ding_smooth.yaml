# interlock calibrate studies/configs/calibrate_ding_smooth.yaml — the quick tri-sphere bed calibrated
# against Ding et al. (2011)'s smooth wheel at slips <= 0.2 (friction only, at the quick bed's packing),
# then predicted at the other measured slips. The data's spread is assumed (studies/data/README.md).
base: wheel_ding_smooth.yaml
measured: ../data/ding2011_smooth.csv
fit_slips: [0, 0.1, 0.2]
packings: [0.62]
frictions: [0.1, 0.2, 0.3, 0.55, 0.8]
predict: true
include_unsteady: true   # the quick drive leaves some low-slip cases unsteady; scored anyway
output: {dir: ../../out/calibrate-ding-smooth}
jobs: 2
threads: 1
