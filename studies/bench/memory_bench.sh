#!/usr/bin/env bash
# Peak memory per sphere, two builds side by side: `interlock bench settle` on PARTICLES spheres
# (benchmark A's lattice, falling in its closed box) for each of STEPS, the builds alternated
# (A B A B ...), RUNS runs each, on this machine, named. Peak RSS is the process's (getrusage),
# so it includes the program and its libraries (~10 MB) and any transient of a list rebuild.
#
#   studies/bench/memory_bench.sh OLD_BINARY NEW_BINARY [PARTICLES] [STEPS] [RUNS] [THREADS]
#     PARTICLES  default 400000 (#16's figure)
#     STEPS      comma-separated step counts (default 300,2000: the first list rebuilds, and the
#                lattice's lower layers on the floor)
#     RUNS       runs per build and step count (default 2)
#     THREADS    OpenMP threads (default 2)
#
# Prints one row per build and step count: peak RSS [MB], bytes per sphere (median of the runs),
# the particle-step rate (median), the state_hash (equal: the same bits), and the new build's
# World::memoryUse() breakdown [B per sphere] where it prints one; then the medians of each phase's
# wall seconds (World::Profile) and the neighbour-list builds.
set -euo pipefail
OLD=${1:?usage: memory_bench.sh OLD_BINARY NEW_BINARY [PARTICLES] [STEPS] [RUNS] [THREADS]}
NEW=${2:?usage: memory_bench.sh OLD_BINARY NEW_BINARY [PARTICLES] [STEPS] [RUNS] [THREADS]}
N=${3:-400000}
STEPS=${4:-300,2000}
RUNS=${5:-2}
THREADS=${6:-2}
[ "$RUNS" -ge 2 ] || { echo "memory_bench.sh: RUNS must be at least 2" >&2; exit 2; }
for b in "$OLD" "$NEW"; do [ -x "$b" ] || { echo "memory_bench.sh: $b is not an executable" >&2; exit 2; }; done
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u +%F)"
echo "old: $OLD"
echo "new: $NEW"
LOG=$(mktemp)
trap 'rm -f "$LOG"' EXIT
IFS=',' read -ra ST <<< "$STEPS"
for s in "${ST[@]}"; do
  for r in $(seq "$RUNS"); do
    for which in old new; do
      bin=$OLD; [ "$which" = new ] && bin=$NEW
      line=$("$bin" bench settle --shape sphere --particles "$N" --steps "$s" --threads "$THREADS" | tail -1)
      echo "{\"build\":\"$which\",\"steps\":$s,\"result\":$line}" >> "$LOG"
    done
  done
done
python3 - "$LOG" "$N" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
n = int(sys.argv[2])
print(f"{'steps':>6} {'build':>5} {'peak MB':>8} {'B/sphere':>9} {'steps/s':>10} {'hash':>17}  breakdown [B/sphere]")
for s in sorted({r['steps'] for r in rows}):
    for b in ('old', 'new'):
        rr = [r['result'] for r in rows if r['steps'] == s and r['build'] == b]
        mb = statistics.median(x['peak_rss_mb'] for x in rr)
        rate = statistics.median(x['particle_steps_per_s'] for x in rr)
        hashes = {x['state_hash'] for x in rr}
        bd = rr[-1].get('bytes_per_particle')
        bds = ' '.join(f"{k} {v:.0f}" for k, v in bd.items()) if bd else '-'
        print(f"{s:>6} {b:>5} {mb:8.1f} {mb * 1048576 / n:9.0f} {rate:10.3g} {'/'.join(hashes):>17}  {bds}")
print("where the time went, wall seconds per phase (median of the runs; rebuilds: neighbour-list builds):")
for s in sorted({r['steps'] for r in rows}):
    for b in ('old', 'new'):
        rr = [r['result'] for r in rows if r['steps'] == s and r['build'] == b]
        ph = {k: statistics.median(x['profile_s'][k] for x in rr) for k in ('pairs', 'particles', 'integrate', 'neighbours', 'serial')}
        reb = '/'.join(sorted({str(x['neighbour_rebuilds']) for x in rr if 'neighbour_rebuilds' in x})) or '-'
        print(f"{s:>6} {b:>5} " + ' '.join(f"{k} {v:.2f}" for k, v in ph.items()) + f"  rebuilds {reb}")
PY
