#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The quick calibration example end to end, as an identical twin: 1) the "truth" sweep
# (truth_mu055.yaml: quick tri-sphere bed, grain friction 0.55) at slips 0..0.7, 2) synthetic
# measured data from it with seeded noise (DP sd 2 N, sinkage sd 1 mm), 3) the 2 x 2 calibration
# (calibrate_quick.yaml), which should find packing 0.62, friction 0.55 and predict i = 0.5, 0.7.
# Replace step 1-2 by lab data in the same CSV format for a real calibration.
# usage: studies/calibrate/calibrate_quick.sh [JOBS=2]
set -euo pipefail
cd "$(dirname "$0")/../.."
JOBS=${1:-2}
CLI=./build/studies/interlock
$CLI sweep studies/configs/truth_mu055.yaml --jobs "$JOBS"
$CLI synth-data out/truth-mu055 --variant truth --dp-sd-N 2 --sinkage-sd-mm 1 --seed 1 \
  --wheel "MER-like wheel of the quick preset (r 0.13 m, w 0.16 m, 31 cleats of 5 mm)" \
  --soil "quick tri-sphere bed, packing 0.62, grain friction 0.55 (identical twin)" --out out/example_measured.csv
$CLI calibrate studies/configs/calibrate_quick.yaml --jobs "$JOBS"
