#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Two builds timed on the same large wheel state: each run resumes a copy of one stopped case
# (a checkpoint left by `interlock wheel ... --stop-after-steps`, e.g. the driven paper case of
# studies/bench/paper_driven.sh) and runs MORE steps past it, the builds alternated (A B A B ...),
# RUNS runs each, on this machine, named. What is timed is the wall time from the case's header
# line (printed once the checkpoint is read and the wheel is in place) to its stop line, both
# stamped as they arrive: the MORE steps and the checkpoint written at the stop, not the reading
# of the 1.3 GB state, which varies by up to 15 s between runs. The two builds' checkpoints at
# the stop are compared byte for byte (equal: the same bits).
#
#   studies/bench/resume_bench.sh OLD NEW CASE_OUT CONFIG [MORE=1000] [RUNS=2] [OUT=out/resume-bench]
#     CASE_OUT  the --out folder of the stopped run (holds slip_*/checkpoint.ilck)
#     CONFIG    the wheel config that run used
set -euo pipefail
OLD=${1:?usage: resume_bench.sh OLD NEW CASE_OUT CONFIG [MORE] [RUNS] [OUT]}
NEW=${2:?usage: resume_bench.sh OLD NEW CASE_OUT CONFIG [MORE] [RUNS] [OUT]}
CASE=${3:?usage: resume_bench.sh OLD NEW CASE_OUT CONFIG [MORE] [RUNS] [OUT]}
CFG=${4:?usage: resume_bench.sh OLD NEW CASE_OUT CONFIG [MORE] [RUNS] [OUT]}
MORE=${5:-1000}
RUNS=${6:-2}
OUT=${7:-out/resume-bench}
[ "$RUNS" -ge 2 ] || { echo "resume_bench.sh: RUNS must be at least 2" >&2; exit 2; }
# The rig advances 100 steps at a time and stops at the first multiple of 100 past the asked step.
[ $((MORE % 100)) -eq 0 ] && [ "$MORE" -gt 0 ] || { echo "resume_bench.sh: MORE=$MORE must be a positive multiple of 100" >&2; exit 2; }
for b in "$OLD" "$NEW"; do [ -x "$b" ] || { echo "resume_bench.sh: $b is not an executable" >&2; exit 2; }; done
ck=$(ls "$CASE"/*/checkpoint.ilck 2>/dev/null | head -1)
[ -n "$ck" ] || { echo "resume_bench.sh: no */checkpoint.ilck under $CASE (stop a run with --stop-after-steps first)" >&2; exit 2; }
# The step the case stopped at: from its stop line if the log is there, else asked for.
at=$(grep -ho "stopped at step [0-9]*" "$CASE"/../*.log "$CASE"/*.log 2>/dev/null | tail -1 | grep -o "[0-9]*$" || true)
[ -n "$at" ] || { echo "resume_bench.sh: cannot find the step $CASE stopped at (its log's 'stopped at step N')" >&2; exit 2; }
stop=$((at + MORE))
mkdir -p "$OUT"
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u +%F)"
echo "old: $OLD"
echo "new: $NEW"
echo "case: $ck (step $at), $MORE more steps to $stop"
: > "$OUT/times.csv"
for r in $(seq "$RUNS"); do
  for which in old new; do
    bin=$OLD; [ "$which" = new ] && bin=$NEW
    dir="$OUT/$which"
    rm -rf "$dir"
    mkdir -p "$dir"
    cp -r "$(dirname "$ck")" "$dir/"
    start=$(date +%s.%N)
    set +e
    "$bin" wheel "$CFG" --out "$dir" --resume --stop-after-steps "$stop" 2>&1 >/dev/null | while IFS= read -r line; do
      printf '%s %s\n' "$(echo "$(date +%s.%N) - $start" | bc)" "$line"; done > "$dir.log"
    rc=${PIPESTATUS[0]}
    set -e
    [ "$rc" -eq 3 ] || { echo "resume_bench.sh: $which run $r ended with $rc, not the stop:" >&2; tail -5 "$dir.log" >&2; exit 1; }
    t_head=$(grep -m1 " grains, time step " "$dir.log" | cut -d' ' -f1)
    t_stop=$(grep -m1 "stopped at step $stop" "$dir.log" | cut -d' ' -f1)
    [ -n "$t_head" ] && [ -n "$t_stop" ] || { echo "resume_bench.sh: no header or stop line in $dir.log" >&2; exit 1; }
    echo "$which,$r,$(echo "$t_stop - $t_head" | bc),$t_head" | tee -a "$OUT/times.csv"
    mv "$dir/$(basename "$(dirname "$ck")")/checkpoint.ilck" "$OUT/$which-last.ilck"
  done
done
python3 - "$OUT/times.csv" "$MORE" <<'PY'
import csv, statistics, sys
rows = list(csv.reader(open(sys.argv[1])))
more = int(sys.argv[2])
med = {}
for b in ("old", "new"):
    t = [float(r[2]) for r in rows if r[0] == b]
    med[b] = statistics.median(t)
    print(f"{b}: median {med[b]:.1f} s for {more} steps and the stop's checkpoint ({med[b] / more:.4f} s a step at most), "
          f"runs {', '.join(f'{x:.1f}' for x in t)}; start-up {', '.join(r[3] for r in rows if r[0] == b)} s")
print(f"old/new: {med['old'] / med['new']:.3f}")
PY
if cmp -s "$OUT/old-last.ilck" "$OUT/new-last.ilck"; then echo "checkpoints at step $stop: the same bytes"; else echo "checkpoints at step $stop: DIFFER"; fi
