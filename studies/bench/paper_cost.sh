#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Cost of one `paper`-preset wheel run at full size, measured for a stated number of steps and
# projected to the run's planned time. Preparing the paper bed properly (7 layers, closed loop)
# took too long to run here, so by default this measures on a stand-in of the same size: all
# 387,667 tri-spheres deposited as one loose layer (a lattice column ~0.5 m tall) at the settling
# friction 0.9 and settled SETTLE_S simulated seconds (default 0.01 s: a falling cloud with almost
# no contacts, which costs less per step than a settled bed). Settling it to rest (SETTLE_S=1)
# takes hours on 2 cores (a try on 2026-12-21 was stopped after 46 min, not yet at rest).
# The wheel then runs two step counts; the difference gives the cost per step without the
# start-up (reading the bed, height map) and the checkpoint written at the stop.
# With BED=path/bed.ilbed the wheel runs on that bed instead, and no stand-in is prepared: a
# settled full-size bed, e.g. a column of the paper bed prepared by the closed loop
# (studies/bench/paper_bed_column.sh) tiled to the full floor (`interlock bed-tile FILE --nx 10
# --ny 4`), as measured on 2026-12-21 (docs/wheel_rig.md).
# usage: [BED=file] studies/bench/paper_cost.sh [OUT=out/paper-cost] [STEPS_A=100] [STEPS_B=200] [THREADS=2] [SETTLE_S=0.01]
# (the rig advances 100 steps at a time: a run stops at the first multiple of 100 past STEPS)
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-out/paper-cost}
A=${2:-100}
B=${3:-200}
T=${4:-2}
SETTLE_S=${5:-0.01}
CLI=${CLI:-./build/studies/interlock}  # CLI=path runs another build (e.g. a copy kept while build/ changes)
mkdir -p "$OUT"
BED=${BED:-}
BED_FILE=bed/bed.ilbed  # relative to $OUT, where wheel.yaml lives
if [ -n "$BED" ]; then
  [ -f "$BED" ] || { echo "paper_cost: BED=$BED: no such bed file" >&2; exit 2; }
  BED_FILE=$(realpath "$BED")
  rm -f "$OUT/bed.time" "$OUT/bed.log" "$OUT/bed.yaml"  # no stand-in of this script's making
elif [ ! -f "$OUT/bed/bed.ilbed" ]; then
  cat > "$OUT/bed.yaml" <<EOF
preset: paper
bed: {name: paper-standin, closed_loop: false, layers: 1}
run: {max_settle_time_s: $SETTLE_S}
EOF
  /usr/bin/time -f "%e %M" -o "$OUT/bed.time" $CLI bed "$OUT/bed.yaml" --out "$OUT/bed" --threads "$T" 2> "$OUT/bed.log" || {
    rc=$?; [ $rc -eq 5 ] || exit $rc; }  # exit 5: the (loose) layer missed the target packing: expected
fi
cat > "$OUT/wheel.yaml" <<EOF
preset: paper
bed: {file: $BED_FILE}
rig: {slips: [0.3]}
output: {checkpoint_every_s: 0, vtk_snapshots: 0}
threads: $T
EOF
run() {
  rm -rf "$OUT/wheel-$1"
  /usr/bin/time -f "%e %M" -o "$OUT/wheel-$1.time" $CLI wheel "$OUT/wheel.yaml" --out "$OUT/wheel-$1" \
    --stop-after-steps "$1" 2> "$OUT/wheel-$1.log" || { rc=$?; [ $rc -eq 3 ] || { cat "$OUT/wheel-$1.log"; exit $rc; }; }
}
run "$A"
run "$B"
python3 - "$OUT" "$A" "$B" "$BED_FILE" <<'EOF'
import json, re, sys
out, a, b, bed_file = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
ta, ma = map(float, open(f"{out}/wheel-{a}.time").read().split()[-2:])
tb, mb = map(float, open(f"{out}/wheel-{b}.time").read().split()[-2:])
log = open(f"{out}/wheel-{b}.log").read()
m = re.search(r"(\d+) grains, time step ([0-9.eE+-]+) s .*?; ([0-9.eE+-]+) s to simulate \((\d+) steps\)", log)
if not m:
    sys.exit("paper_cost: cannot read grains/dt/planned steps from " + f"{out}/wheel-{b}.log:\n" + log[:2000])
grains, dt, planned_s, planned_steps = int(m.group(1)), float(m.group(2)), float(m.group(3)), int(m.group(4))
# The rig stops at the first multiple of its 100-step advance at or past the asked count.
def stopped(n):
    m = re.search(r"stopped at step (\d+)", open(f"{out}/wheel-{n}.log").read())
    return int(m.group(1)) if m else n
sa, sb = stopped(a), stopped(b)
if sb == sa:
    sys.exit(f"paper_cost: both runs stopped at step {sa}; give step counts at least 100 apart")
per_step = (tb - ta) / (sb - sa)
bed = open(f"{out}/bed.time").read().split() if __import__("os").path.exists(f"{out}/bed.time") else None
# The stand-in's settling: grains x steps, from its log (absent for a bed made by an older script).
settle = None
if __import__("os").path.exists(f"{out}/bed.log"):
    sm = re.search(r"settled (\d+) grains in (\d+) steps \(([0-9.eE+-]+) s\)", open(f"{out}/bed.log").read())
    if sm:
        settle = {"grains": int(sm.group(1)), "steps": int(sm.group(2)), "simulated_s": float(sm.group(3))}
r = {"grains": grains, "dt_s": dt, "steps_measured": [sa, sb], "wall_s": [ta, tb], "s_per_step": per_step,
     "us_per_grain_step": 1e6 * per_step / grains, "peak_rss_mb": max(ma, mb) / 1024,
     "planned_s": planned_s, "planned_steps": planned_steps,
     "projected_run_s": per_step * planned_steps, "projected_run_h": per_step * planned_steps / 3600,
     "standin_bed": dict({"wall_s": float(bed[0]), "peak_rss_mb": float(bed[1]) / 1024},
                         **({"settle": settle, "us_per_grain_step": 1e6 * float(bed[0]) / (settle["grains"] * settle["steps"])}
                            if settle else {})) if bed else None,
     "bed_file": bed_file,
     "note": "with standin_bed: all grains deposited as one loose lattice column at friction 0.9 and settled "
             "(to rest or the SETTLE_S limit, see standin_bed.settle); its cost per grain-step is its wall time "
             "over grains x settle steps, deposit, measurement and the bed file's write included"}
json.dump(r, open(f"{out}/paper_cost.json", "w"), indent=1)
print(json.dumps(r, indent=1))
EOF
