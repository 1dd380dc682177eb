#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The shape question at the quick scale, end to end (docs/shape_question.md): the verdict (four
# columns and the lanes), the convergence study, the triaxial test at 2,000 grains per shape, and
# the Ding et al. (2011) calibrations with their spread sensitivity. Then the small result files are copied to docs/results/shape_question/.
# Every step is resumable: rerun this script after a kill and the finished cases are kept.
#   usage: studies/verdict/shape_question.sh [BUILD_DIR]      (from the repository root)
# On the 2-core VM of 2026-12-20 this took about 2.5 h of wall time, with 2 jobs of 1 thread each,
# and the triaxial runs about 1 h more (the polyhedra ~45 min of it).
set -euo pipefail
B=${1:-build}
I=$B/studies/interlock
R=docs/results/shape_question
mkdir -p "$R" out
"$I" verdict studies/configs/verdict_quick.yaml
"$I" converge studies/configs/converge_quick.yaml
"$I" triaxial --shape all --grains 2000 --threads 2 --out out/triaxial-2000
"$I" calibrate studies/configs/calibrate_ding_smooth.yaml
"$I" calibrate studies/configs/calibrate_ding_grousered.yaml
/usr/bin/python3 studies/calibrate/spread_sensitivity.py --out out/ding_spread.md \
  smooth=out/calibrate-ding-smooth grousered=out/calibrate-ding-grousered
cp out/verdict-quick/{verdict.md,verdict.json,verdict.csv,differences.csv,verdict.png} "$R"/
cp out/converge-quick/{converge.md,converge.json,converge.csv} "$R"/
mkdir -p "$R/triaxial_2000"
cp out/triaxial-2000/{curves.csv,results.json,triaxial.png} "$R/triaxial_2000"/
for w in smooth grousered; do
  mkdir -p "$R/ding-$w"
  cp out/calibrate-ding-$w/{calibration.md,calibration.json,calibration.csv,best_fit.csv,fit.png} "$R/ding-$w"/
done
cp out/ding_spread.md "$R"/
echo "shape question: results in $R"
