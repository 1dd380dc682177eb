#!/usr/bin/env bash
# The README's first command (`interlock wheel --preset quick`), timed for two builds side by
# side: each run from an empty output folder (the bed is prepared, as on a fresh clone), the
# builds alternated (A B A B ...), medians of RUNS runs, on this machine, named. Checks that the
# two builds' sweep tables are the same bytes.
#
#   studies/bench/quick_job.sh OLD_BINARY NEW_BINARY [RUNS] [OUT]    (RUNS >= 2, default 2)
set -euo pipefail
OLD=${1:?usage: quick_job.sh OLD_BINARY NEW_BINARY [RUNS] [OUT]}
NEW=${2:?usage: quick_job.sh OLD_BINARY NEW_BINARY [RUNS] [OUT]}
RUNS=${3:-2}
OUT=${4:-out/quick-job}
[ "$RUNS" -ge 2 ] || { echo "quick_job.sh: RUNS must be at least 2" >&2; exit 2; }
mkdir -p "$OUT"
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u +%F)"
: > "$OUT/times.csv"
for r in $(seq "$RUNS"); do
  for which in old new; do
    bin=$OLD; [ "$which" = new ] && bin=$NEW
    dir="$OUT/$which-$r"
    rm -rf "$dir"
    t0=$(date +%s.%N)
    "$bin" wheel --preset quick --out "$dir" > "$dir.log" 2>&1 || { echo "quick_job.sh: $which run $r failed: $(tail -3 "$dir.log")" >&2; exit 1; }
    t1=$(date +%s.%N)
    bed=$(sed -n 's/.*bed ready: .* in \(.*\)$/\1/p' "$dir.log" | head -1)
    echo "$which,$r,$(echo "$t1 - $t0" | bc),$bed" | tee -a "$OUT/times.csv"
  done
done
python3 - "$OUT/times.csv" <<'PY'
import csv, statistics, sys
rows = list(csv.reader(open(sys.argv[1])))
med = {}
for b in ("old", "new"):
    t = [float(r[2]) for r in rows if r[0] == b]
    med[b] = statistics.median(t)
    print(f"{b}: median {med[b]:.0f} s over {len(t)} runs ({', '.join(f'{x:.0f}' for x in t)})")
print(f"old/new: {med['old'] / med['new']:.2f}")
PY
if cmp -s "$OUT/old-1/sweep.csv" "$OUT/new-1/sweep.csv"; then echo "sweep.csv: the same bytes"; else echo "sweep.csv: DIFFERS"; fi
