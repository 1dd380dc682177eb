#!/usr/bin/env bash
# OpenMP waits: a bounded spin (the CLI sets GOMP_SPINCOUNT for itself when neither
# OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set) against libgomp's default of 300,000 turns, on one
# binary, alone and beside two busy single-thread processes (what a CI runner with tests in
# parallel, or a second job on a workstation, does to a run).
#
#   studies/bench/omp_wait_bench.sh [BINARY] [SPIN] [SHAPES] [RUNS] [STEPS] [OUT]
#     BINARY  default build/studies/interlock
#     SPIN    the bounded spin count to time (default: none given, i.e. the CLI's own)
#     SHAPES  comma-separated wheel-bench shapes (default sphere,polyhedron)
#     RUNS    runs per setting (default 3, at least 2); STEPS timed steps (default 600)
#     OUT     cached beds and warm states (default out/bench-wheel)
#   BED_LIMIT_S (environment, default 150): a small-bed run past it is stopped and shown as inf
#
# Two parts: `bench wheel` (studies/bench/wheel_bench.sh, "old" = libgomp's default, "new" = the
# bounded spin), then a small bed (3 layers of 10 mm spheres, 2 threads), timed whole, the two
# settings alternated. The state_hash columns must agree: waiting changes the speed, never the bits.
set -euo pipefail
BIN=$(realpath "${1:-build/studies/interlock}")
SPIN=${2:-}
SHAPES=${3:-sphere,polyhedron}
RUNS=${4:-3}
STEPS=${5:-600}
OUT=${6:-out/bench-wheel}
BED_LIMIT_S=${BED_LIMIT_S:-150}  # a small-bed run past this counts as inf (environment variable)
HERE=$(cd "$(dirname "$0")" && pwd)
[ -x "$BIN" ] || { echo "omp_wait_bench.sh: $BIN is not an executable" >&2; exit 2; }
[ "$RUNS" -ge 2 ] || { echo "omp_wait_bench.sh: RUNS must be at least 2" >&2; exit 2; }
unset OMP_WAIT_POLICY GOMP_SPINCOUNT
TMP=$(mktemp -d)
hogs=()
cleanup() { [ ${#hogs[@]} -eq 0 ] || kill "${hogs[@]}" 2> /dev/null || true; rm -rf "$TMP"; }
trap cleanup EXIT
# The two settings as commands: the CLI leaves a GOMP_SPINCOUNT it finds alone.
printf '#!/bin/sh\nGOMP_SPINCOUNT=300000 exec "%s" "$@"\n' "$BIN" > "$TMP/old"
if [ -n "$SPIN" ]; then
  printf '#!/bin/sh\nGOMP_SPINCOUNT=%s exec "%s" "$@"\n' "$SPIN" "$BIN" > "$TMP/new"
else
  printf '#!/bin/sh\nexec "%s" "$@"\n' "$BIN" > "$TMP/new"
fi
chmod +x "$TMP/old" "$TMP/new"
cat > "$TMP/bed.yaml" << 'EOF'
preset: quick
bed: {name: tiny3, length_m: 0.12, width_m: 0.08, depth_m: 0.06, layers: 3, closed_loop: false, seed: 3}
grain: {shape: sphere, equivalent_diameter_m: 0.01}
EOF
small_bed() {
  local r which t h
  : > "$TMP/bed_times"
  for r in $(seq "$RUNS"); do
    for which in old new; do
      rm -rf "$TMP/bed"
      # Bounded: beside busy processes libgomp's default has taken 340-900 s for a 35 s job.
      if /usr/bin/time -o "$TMP/t" -f '%e' timeout "$BED_LIMIT_S" "$TMP/$which" bed "$TMP/bed.yaml" --threads 2 \
        --out "$TMP/bed" > /dev/null 2>&1; then
        t=$(tail -1 "$TMP/t")
      else
        t=inf
      fi
      h=$("$BIN" bed-info "$TMP/bed/bed.ilbed" 2> /dev/null | tail -1 | sed 's/.*"state_hash": "\([0-9a-f]*\)".*/\1/')
      echo "$which $t $h" >> "$TMP/bed_times"
    done
  done
  python3 - "$TMP/bed_times" "$BED_LIMIT_S" << 'PY'
import statistics, sys
by = {}
for line in open(sys.argv[1]):
    w, t, *h = line.split()
    h = h[0] if h else "-"
    by.setdefault(w, []).append((float(t), h))
med = {}
for w in ("old", "new"):
    ts = [t for t, _ in by[w]]
    med[w] = statistics.median(ts)
    print(f"small bed   {w:<5} median {med[w]:6.2f} s wall (min {min(ts):.2f}, max {max(ts):.2f}; inf: over {sys.argv[2]} s), "
          f"state_hash {','.join(sorted({h for _, h in by[w]}))}")
print(f"small bed   old/new median ratio {med['old'] / med['new']:.2f}")
PY
}
echo "old = libgomp's default (GOMP_SPINCOUNT=300000); new = $([ -n "$SPIN" ] && echo "GOMP_SPINCOUNT=$SPIN" || echo "as the CLI sets it")"
echo "== alone"
bash "$HERE/wheel_bench.sh" "$TMP/old" "$TMP/new" "$SHAPES" "$RUNS" "$STEPS" 2 "$OUT" | sed '/^old:\|^new:/d'
small_bed
echo "== beside two busy single-thread processes"
for _ in 1 2; do
  (while :; do :; done) &
  hogs+=($!)
done
bash "$HERE/wheel_bench.sh" "$TMP/old" "$TMP/new" "$SHAPES" "$RUNS" "$STEPS" 2 "$OUT" | sed -n '/^shape/,$p'
small_bed
