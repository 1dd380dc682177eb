#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The quick diagnosis examples end to end: 1) "measured" data from two models
# (truth_quick.yaml: angular grains, and the baseline's own model), 2) seeded noise (DP sd 3 N,
# sinkage sd 1 mm), 3) `interlock diagnose` of each against the quick tri-sphere baseline with
# the plan diagnose_quick.yaml. Both diagnoses share one runs folder (out/diagnose-quick-runs):
# the second reuses every case of the first. Reports: out/diagnose-quick-{angular,none}/.
# usage: studies/diagnose/diagnose_quick.sh [JOBS=1]
set -euo pipefail
cd "$(dirname "$0")/../.."
JOBS=${1:-1}
CLI=./build/studies/interlock
$CLI sweep studies/configs/truth_quick.yaml --jobs "$JOBS"
seed=10
for v in angular none; do
  seed=$((seed + 1))
  $CLI synth-data out/truth-quick --variant $v --dp-sd-N 3 --sinkage-sd-mm 1 --seed $seed \
    --wheel "MER-like wheel of the quick preset (r 0.13 m, w 0.16 m, 31 cleats of 5 mm)" \
    --soil "quick bed, packing 0.62 (synthetic: model '$v' of truth_quick.yaml)" --out out/diagnose-quick-$v.csv
  /usr/bin/time -v $CLI diagnose out/diagnose-quick-$v.csv --baseline studies/configs/wheel_quick.yaml \
    --plan studies/configs/diagnose_quick.yaml --out out/diagnose-quick-$v --jobs "$JOBS" 2> >(tee out/diagnose-quick-$v.log >&2)
done
