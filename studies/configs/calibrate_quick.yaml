# interlock calibrate studies/configs/calibrate_quick.yaml — Johnson et al.'s calibration on the
# quick preset: bed packing x grain friction scored against measured DP and sinkage at low slip,
# then the best fit predicted at the remaining slips. The paper searched 0.58-0.62 x 0.3-0.8 and
# fitted i <= 0.5; this example is a 2 x 2 grid fitted at i <= 0.3 (2 beds, 12 fit cases, 2
# predictions; each packing is its own bed). The example data is an identical twin made by
# studies/calibrate/calibrate_quick.sh (truth_mu055.yaml: packing 0.62, friction 0.55, plus noise).
base: wheel_quick.yaml
measured: ../../out/example_measured.csv   # made by studies/calibrate/calibrate_quick.sh; or lab data in the same format
fit_slips: [0, 0.1, 0.3]
packings: [0.58, 0.62]
frictions: [0.55, 0.8]
predict: true
include_unsteady: true   # the quick drive leaves i = 0.1 and 0.3 unsteady; scored anyway
output: {dir: ../../out/calibrate-quick}
jobs: 2
threads: 1
