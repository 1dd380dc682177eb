# interlock sweep studies/configs/truth_mu055.yaml — the "identical twin" source for the quick
# calibration example: the quick preset's tri-sphere bed (packing 0.62) run at grain friction
# 0.55 instead of 0.8. studies/calibrate/calibrate_quick.sh turns it into out/example_measured.csv
# (synth-data, seeded noise); calibrate_quick.yaml should then find packing 0.62, friction 0.55.
base: wheel_quick.yaml
slips: [0, 0.1, 0.3, 0.5, 0.7]
variants:
  - {name: truth, set: {grain_contact: {friction: 0.55}}}
output: {dir: ../../out/truth-mu055}
jobs: 1
threads: 1
