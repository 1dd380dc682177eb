#!/usr/bin/env bash
# The wheel-scene benchmark, two builds side by side: `interlock bench wheel` for each shape,
# the builds alternated (A B A B ...), medians of RUNS runs each, on this machine, named.
#
#   studies/bench/wheel_bench.sh OLD_BINARY NEW_BINARY [SHAPES] [RUNS] [STEPS] [THREADS] [OUT]
#     SHAPES   comma-separated (default sphere,trisphere,polyhedron)
#     RUNS     runs per build and shape (default 3, at least 2)
#     STEPS    timed steps per run (default 300)
#     THREADS  OpenMP threads (default 2)
#     OUT      folder for the cached beds, warm states and the per-run JSON (default out/bench-wheel)
#
# Both builds start every run from the same cached state (the bed and the warm rig checkpoint,
# made by OLD on the first run of each shape), so they time the same work. Prints one row per
# shape and build: median us per grain-step, its min and max, the pair phase and the final
# state_hash (equal hashes: the same bits), and the ratio OLD/NEW of the medians.
set -euo pipefail
OLD=${1:?usage: wheel_bench.sh OLD_BINARY NEW_BINARY [SHAPES] [RUNS] [STEPS] [THREADS] [OUT]}
NEW=${2:?usage: wheel_bench.sh OLD_BINARY NEW_BINARY [SHAPES] [RUNS] [STEPS] [THREADS] [OUT]}
SHAPES=${3:-sphere,trisphere,polyhedron}
RUNS=${4:-3}
STEPS=${5:-300}
THREADS=${6:-2}
OUT=${7:-out/bench-wheel}
[ "$RUNS" -ge 2 ] || { echo "wheel_bench.sh: RUNS must be at least 2 (medians of one run mean nothing)" >&2; exit 2; }
for b in "$OLD" "$NEW"; do [ -x "$b" ] || { echo "wheel_bench.sh: $b is not an executable" >&2; exit 2; }; done
mkdir -p "$OUT"
LOG="$OUT/runs.jsonl"
: > "$LOG"
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u +%F)"
echo "old: $OLD"
echo "new: $NEW"
IFS=',' read -ra SH <<< "$SHAPES"
for s in "${SH[@]}"; do
  # The bed and warm state are made once (by OLD), outside the timed runs.
  "$OLD" bench wheel --shape "$s" --steps 1 --threads "$THREADS" --out "$OUT" > /dev/null
  for r in $(seq "$RUNS"); do
    for which in old new; do
      bin=$OLD; [ "$which" = new ] && bin=$NEW
      line=$("$bin" bench wheel --shape "$s" --steps "$STEPS" --threads "$THREADS" --out "$OUT" 2>/dev/null | tail -1)
      echo "{\"build\":\"$which\",\"run\":$r,\"result\":$line}" >> "$LOG"
    done
  done
done
python3 - "$LOG" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
by = {}
for r in rows:
    by.setdefault((r["result"]["shape"], r["build"]), []).append(r["result"])
print(f"{'shape':<11} {'build':<5} {'us/grain-step':>13} {'min':>7} {'max':>7} {'pairs_s':>8} {'grains':>6} {'state_hash':>17}")
for shape in dict.fromkeys(k[0] for k in by):
    med = {}
    for b in ("old", "new"):
        rs = by.get((shape, b), [])
        if not rs: continue
        u = [x["us_per_grain_step"] for x in rs]
        med[b] = statistics.median(u)
        hashes = sorted({x["state_hash"] for x in rs})
        print(f"{shape:<11} {b:<5} {med[b]:13.3f} {min(u):7.3f} {max(u):7.3f} "
              f"{statistics.median(x['profile_s']['pairs'] for x in rs):8.3f} {rs[0]['grains']:6d} {','.join(hashes):>17}")
    if len(med) == 2:
        print(f"{shape:<11} old/new median ratio {med['old'] / med['new']:.2f}")
PY
