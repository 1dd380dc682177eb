# interlock calibrate studies/configs/calibrate_quick.yaml — Johnson et al.'s calibration on the
# quick preset: bed packing x grain friction scored against measured DP and sinkage at i <= 0.5,
# then the best fit predicted at the remaining slips. The paper searched 0.58-0.62 x 0.3-0.8;
# this grid is 2 x 3 to stay within ~30 min on 2 cores (each packing is its own bed).
base: wheel_quick.yaml
measured: ../data/example_measured.csv   # replace with lab data in the same format
fit_slips: [0, 0.1, 0.3, 0.5]
packings: [0.58, 0.62]
frictions: [0.3, 0.55, 0.8]
predict: true
output: {dir: ../../out/calibrate-quick}
jobs: 2
threads: 1
