#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Soak run (docs/reliability.md): the tiny wheel case (studies/configs/wheel_tiny.yaml) at slip
# 0.99, where the cleats throw grains, for 10x its drive time (1.0 s instead of 0.1 s). The run
# must finish: the world's guard stops it on the first NaN, a speed over max_speed_m_s (energy
# blow-up) or an overlap over max_overlap_fraction (0.25 of the grain size), and on any failed
# narrowphase query. Prints the bounds it ran under and what the series shows (Fz against the
# load, DP and sinkage drift over the second half, largest |vz|).
# usage: studies/bench/soak.sh [OUT=out/soak] [THREADS=2]
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-out/soak}
THREADS=${2:-2}
CLI=./build/studies/interlock
mkdir -p "$OUT"
# The wheel starts mid-bed (x = 0.12 m of 0.24 m, not 0.05 m): at slip 0.99 it barely moves, and
# from x = 0.05 m its cleats crush thrown grains against the rear wall (t = 0.44 s; the rig now
# names that wall).
sed -e 's/drive_time_s: 0.1,/drive_time_s: 1.0,/' -e 's/slips: \[0.1\]/slips: [0.99]/' -e 's/start_x_m: 0.05,/start_x_m: 0.12,/' \
  studies/configs/wheel_tiny.yaml > "$OUT/soak.yaml"
grep -q "drive_time_s: 1.0," "$OUT/soak.yaml" && grep -q "start_x_m: 0.12," "$OUT/soak.yaml" ||
  { echo "soak: could not set the drive time and start position"; exit 1; }
start=$(date +%s)
"$CLI" wheel "$OUT/soak.yaml" --out "$OUT" --threads "$THREADS"
end=$(date +%s)
case=$(ls -d "$OUT"/slip_+0.990_* | head -1)
/usr/bin/python3 - "$case/series.csv" "$case/summary.json" $((end - start)) <<'PY'
import csv, json, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#'))]
s = json.load(open(sys.argv[2]))
drive = [r for r in rows if r['driving'] == '1']
half = drive[len(drive) // 2:]
f = lambda k, rs: [float(r[k]) for r in rs]
fz, dp, z = f('fz_N', half), f('dp_N', half), f('sinkage_m', half)
mean = lambda v: sum(v) / len(v)
print(f"soak: {len(rows)} samples, {s['steps']} steps, {s['grains']} grains, wall {sys.argv[3]} s")
print(f"  second half of the drive: Fz {mean(fz):.2f} N (load {s['load_N']} N), DP {mean(dp):.2f} N "
      f"(range {min(dp):.2f}..{max(dp):.2f}), sinkage {1e3*mean(z):.2f} mm (range {1e3*min(z):.2f}..{1e3*max(z):.2f})")
print(f"  largest |vz| of the wheel {max(abs(float(r['vz_m_s'])) for r in rows):.3f} m/s; all values finite: "
      f"{all(math.isfinite(float(v)) for r in rows for v in r.values())}")
print(f"  summary: steady={s['steady']} ({s.get('steady_note', '')[:120]})")
PY
