#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Regenerates docs/results/wong_reece_scan.csv (docs/wong_reece_soils.md): for each transcribed
# MMS set, the largest fall of Wong-Reece DP as driving slip rises 0 -> 0.99 (110 N, MER wheel)
# over a grid of shear deformation modulus K and theta_m slip coefficient c2, everything else as
# transcribed. Runs `interlock table` once per grid point on a temporary soil file.
# usage: studies/table/wong_reece_scan.sh [OUT=docs/results/wong_reece_scan.csv]
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-docs/results/wong_reece_scan.csv}
CLI=./build/studies/interlock
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
slips=$(seq -s, 0 0.01 0.99)
echo "soil,K_m,c2,dp_max_N,slip_at_max,dp_drop_N,dp_at_0_N,sinkage_0_mm,sinkage_099_mm" > "$OUT.tmp"
for set in a b; do
  src=wheel/soils/transcribed/mms_set_$set.yaml
  for K in 5.57e-4 1e-3 2e-3 5e-3 1e-2 2e-2 4e-2; do
    for c2 in 0 0.05 0.10 0.15 0.20 0.32; do
      sed -e "s/^shear_deformation_modulus_m:.*/shear_deformation_modulus_m: $K/" \
          -e "s/^theta_m:.*/theta_m: {c1: 0.43, c2: $c2}/" "$src" > "$tmp/soil.yaml"
      cat > "$tmp/t.yaml" <<YAML
wheel: {radius_m: 0.13, width_m: 0.16, cleat_height_m: 0.005, cleat_radius_factor: 0.0}
source: wong-reece
soil: soil.yaml
loads_N: [110]
slips: [$slips]
output: {csv: t.csv, json: t.json}
YAML
      "$CLI" table "$tmp/t.yaml" > /dev/null 2>&1
      awk -F, -v s="set_$set" -v K="$K" -v c2="$c2" '
        /^#/ || /^load_N/ {next}
        { if (NR0++ == 0) { dp0 = $3; z0 = $5 } if ($3 > best || NR0 == 1) { best = $3; at = $2 }
          if (best - $3 > drop) drop = best - $3; zl = $5 }
        END { printf "%s,%s,%s,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f\n", s, K, c2, best, at, drop, dp0, 1e3*z0, 1e3*zl }' \
        "$tmp/t.csv" >> "$OUT.tmp"
    done
  done
done
mv "$OUT.tmp" "$OUT"
echo "wrote $OUT"
