#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# ctest label `kill`: runs killed with SIGKILL at chosen points resume with --resume (or, for a
# sweep, by running it again) and end byte-identical to an uninterrupted run, the measured-cost
# fields (wall time, CPU time, peak memory) aside. Kill points:
#   - injected (bed/bedfile.cpp, INTERLOCK_TEST_KILL_WRITE=NAME#N): in the middle of the N-th
#     write of a file, after half its bytes reached the temporary file: a bed layer checkpoint,
#     a wheel checkpoint, series.csv, summary.json, sweep.csv, a sweep's bed state;
#   - timed: SIGKILL after a random delay, repeated until the run finishes;
#   - one rank of `mpirun -n 2` killed while the sweep runs.
# Then damaged checkpoints (truncated, foreign bytes, flipped byte) must be refused with a message
# naming the file, and a full disk (INTERLOCK_TEST_FAIL_WRITE) must stop the run cleanly with the
# earlier outputs intact.
# usage: tests/kill_resume.sh INTERLOCK_CLI WORK [MPIEXEC]
set -uo pipefail
# ctest runs this beside the science tier on 2 cores: its 2-thread runs then share the cores with
# other busy processes. There, spinning OpenMP waits, even the CLI's bounded 1,000 turns, made a
# tiny bed about 3x slower than sleeping waits (docs/engine.md, "OpenMP waits"). Sleeping waits keep it well inside
# its time limit; what it checks (resumes byte for byte) does not depend on how threads wait.
export OMP_WAIT_POLICY=passive
CLI=$1
WORK=$2
MPIEXEC=${3:-}
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
fails=0
tried=0
log() { echo "kill_resume: $*"; }
fail() {
  log "FAIL: $*"
  fails=$((fails + 1))
}

# A 2-layer tiny sphere bed prepared inside the wheel run (so bed layer checkpoints are on the
# path), one slip, a checkpoint every 100 steps (checkpoint_every_s below any step's wall time).
cat > wheel.yaml <<'EOF'
preset: quick
bed:
  preset: quick
  bed: {name: tiny2, length_m: 0.24, width_m: 0.1, depth_m: 0.045, layers: 2, closed_loop: false, seed: 3}
  grain: {shape: sphere, equivalent_diameter_m: 0.01}
wheel: {radius_m: 0.05, width_m: 0.06, cleats: 12, cleat_height_m: 0.003, segments: 48}
rig: {slips: [0.3], load_N: 20, ramp_time_s: 0.02, spinup_time_s: 0.01, drive_time_s: 0.04, margin_m: 0.06,
      start_x_m: 0.06, output_interval_s: 0.002, vertical_damping_Ns_m: 100}
output: {checkpoint_every_s: 1.0e-9, vtk_snapshots: 0}
threads: 2
EOF
CASE=slip_+0.300_w2.00

# Same physics: byte-identical series/contacts/sweep tables, and summary.json and bed.json equal
# once their measured-cost lines (wall time, CPU time, peak memory, and the most threads a case
# ran on: a farm gives a case more once other workers run out) are dropped.
COST='wall_s|cpu_s|peak_rss_mb|threads_max'
strip() { grep -v -E "\"($COST)\"" "$1"; }
# A CSV without those columns (found by name in the header row).
strip_csv() {
  awk -F, -v cost="^($COST)\$" 'BEGIN { OFS = "," } /^#/ { print; next }
    !h { for (i = 1; i <= NF; i++) drop[i] = ($i ~ cost); h = 1 }
    { line = ""; for (i = 1; i <= NF; i++) if (!drop[i]) line = line (line == "" ? "" : ",") $i; print line }' "$1"
}
same_table() {  # REF RUN FILE
  diff -q <(strip_csv "$1/$3") <(strip_csv "$2/$3") > /dev/null || fail "$2/$3 differs from $1 (beyond its measured cost)"
}
same_case() {  # REF RUN CASEDIR
  local ok=1
  for f in series.csv contacts.csv; do
    cmp -s "$1/$3/$f" "$2/$3/$f" || { fail "$2/$3/$f differs from $1"; ok=0; }
  done
  [ -f "$2/$3/summary.json" ] && diff -q <(strip "$1/$3/summary.json") <(strip "$2/$3/summary.json") > /dev/null ||
    { fail "$2/$3/summary.json differs from $1 (beyond its measured cost)"; ok=0; }
  [ ! -e "$2/$3/checkpoint.ilck" ] || { fail "$2/$3/checkpoint.ilck left behind"; ok=0; }
  return $((1 - ok))
}
same_bed() {  # REF RUN (folders holding bed.ilbed)
  local h1 h2
  h1=$("$CLI" bed-info "$1/bed.ilbed" 2>/dev/null | tail -1 | sed 's/.*"state_hash": "\([0-9a-f]*\)".*/\1/')
  h2=$("$CLI" bed-info "$2/bed.ilbed" 2>/dev/null | tail -1 | sed 's/.*"state_hash": "\([0-9a-f]*\)".*/\1/')
  [ -n "$h1" ] && [ "$h1" = "$h2" ] || fail "bed of $2 (state_hash '$h2') differs from $1 ('$h1')"
  diff -q <(strip "$1/bed.json") <(strip "$2/bed.json") > /dev/null || fail "$2/bed.json differs from $1"
  [ ! -e "$2/bed.ilck" ] || fail "$2/bed.ilck left behind"
}

# Runs CMD... with the kill hook set to POINT. The process writing POINT must die of SIGKILL:
# the run itself (exit 137), or, for `sweep --jobs 2` (MODE worker), one worker, which the farm
# must report and fail on (exit non-zero), not hang or claim success. Every run is bounded
# (timeout 300 s): a farm that hangs on a dead worker is a failure, not a stuck CI job.
kill_at() {  # MODE(self|worker) POINT CMD...
  local mode=$1 point=$2 rc
  shift 2
  tried=$((tried + 1))
  INTERLOCK_TEST_KILL_WRITE=$point timeout 300 "$@" > /dev/null 2> last.err
  rc=$?
  if [ "$mode" = self ] && [ "$rc" -ne 137 ]; then
    fail "expected a SIGKILL at $point, got exit $rc: $(tail -3 last.err)"
    return 1
  fi
  if [ "$mode" = worker ] && { [ "$rc" -eq 0 ] || ! grep -q "ended abnormally (signal 9)" last.err; }; then
    fail "expected a worker killed at $point to fail the sweep, got exit $rc: $(tail -3 last.err)"
    return 1
  fi
  log "killed ($mode) in the middle of writing $point; exit $rc"
}
killed_at() { kill_at self "$@"; }
killed_worker_at() { kill_at worker "$@"; }
resumed() {  # WHAT-TO-EXPECT-ON-STDERR CMD...
  local want=$1 rc
  shift
  timeout 300 "$@" > /dev/null 2> last.err
  rc=$?
  [ "$rc" -eq 0 ] || { fail "resume '$*' failed ($rc): $(tail -3 last.err)"; return 1; }
  [ -z "$want" ] || grep -q -- "$want" last.err || fail "resume '$*' did not say '$want': $(head -5 last.err)"
}

log "reference: uninterrupted wheel run"
"$CLI" wheel wheel.yaml --out ref > /dev/null 2> ref.err || { fail "reference wheel run failed: $(tail -3 ref.err)"; exit 1; }

# 1. Wheel run killed at five points in turn, each resume going on to the next kill.
W=("$CLI" wheel wheel.yaml --out k)
killed_at bed.ilck#1 "${W[@]}"                     # first bed layer checkpoint half written
[ ! -e k/bed.ilck ] || fail "a half-written layer checkpoint was renamed into place"
killed_at bed.ilbed#1 "${W[@]}" --resume           # the bed file itself half written
killed_at checkpoint.ilck#3 "${W[@]}" --resume     # a wheel checkpoint half written
killed_at series.csv#1 "${W[@]}" --resume          # the result series half written
killed_at summary.json#1 "${W[@]}" --resume        # the case summary half written
killed_at sweep.csv#1 "${W[@]}" --resume           # the run's table half written
resumed "finished earlier" "${W[@]}" --resume
same_case ref k $CASE && log "wheel: 6 injected kills, resumed byte-identical"
same_bed ref k
same_table ref k sweep.csv

# 2. Bed preparation alone: killed during its layer checkpoint and at a random time.
cat > bed.yaml <<'EOF'
preset: quick
bed: {name: tiny3, length_m: 0.12, width_m: 0.08, depth_m: 0.06, layers: 3, closed_loop: false, seed: 3}
grain: {shape: sphere, equivalent_diameter_m: 0.01}
EOF
"$CLI" bed bed.yaml --out bedref > /dev/null 2>&1 || fail "reference bed failed"
killed_at bed.ilck#2 "$CLI" bed bed.yaml --out bedk
resumed "resuming from bedk/bed.ilck after layer 1/3" "$CLI" bed bed.yaml --out bedk --resume
same_bed bedref bedk
cmp -s bedref/profile.csv bedk/profile.csv && cmp -s bedref/heightmap.csv bedk/heightmap.csv ||
  fail "bed profile or height map differs after the resume"

# 3. Timed kills at random points of a wheel run (seeded: the same delays every time).
# The bed is the reference's (same spec: reused), so the kills fall in the wheel case itself.
RANDOM=20261218
mkdir -p t && cp ref/bed.ilbed ref/bed.json t/
# Four kills at seeded random delays (0.3-1.8 s; the case takes ~2 s after ~0.3 s of start-up),
# then one run left to finish.
timed=0
for round in 1 2 3 4 5; do
  "$CLI" wheel wheel.yaml --out t --resume > /dev/null 2> t.err &
  pid=$!
  if [ "$round" -le 4 ]; then
    delay=$(printf '%d.%03d' $((RANDOM % 2)) $((RANDOM % 1000)))
    [ "${delay%%.*}" -ge 1 ] || delay=0.$(printf '%03d' $((300 + RANDOM % 700)))
    sleep "$delay"
    if kill -9 "$pid" 2> /dev/null; then
      wait "$pid" 2> /dev/null
      timed=$((timed + 1))
      tried=$((tried + 1))
      log "timed kill after $delay s ($(grep -c . t.err) progress lines; $(ls t/$CASE 2> /dev/null | tr '\n' ' '))"
      continue
    fi
  fi
  wait "$pid"
  rc=$?
  [ "$rc" -eq 0 ] || fail "timed-kill run exited $rc: $(tail -3 t.err)"
  break
done
same_case ref t $CASE && log "wheel: $timed timed kills, resumed byte-identical"

# 4. A sweep (2 slips, 2 jobs, its own bed): killed in its bed, in a case and in its report.
cat > sweep.yaml <<'EOF'
base: wheel.yaml
slips: [0.1, 0.5]
variants:
  - {name: a, set: {grain_contact: {friction: 0.5}}}
EOF
"$CLI" sweep sweep.yaml --out sref --jobs 2 > /dev/null 2> sref.err || fail "reference sweep failed: $(tail -3 sref.err)"
S=("$CLI" sweep sweep.yaml --out sk --jobs 2)
killed_worker_at bed.ilck#1 "${S[@]}"
killed_worker_at checkpoint.ilck#4 "${S[@]}"
killed_at sweep.json#1 "${S[@]}"                   # the report is written by the farm's own process
resumed "" "${S[@]}"
for c in a/slip_+0.100_w2.00 a/slip_+0.500_w2.00; do same_case sref sk $c; done
same_table sref sk sweep.csv
log "sweep: 3 injected kills, resumed byte-identical"

# 5. mpirun -n 2: one rank killed while cases run; the sweep rerun (serially) finishes them.
if [ -n "$MPIEXEC" ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  mkdir -p smpi && cp -r sref/beds smpi/
  "$MPIEXEC" -n 2 --oversubscribe "$CLI" sweep sweep.yaml --out smpi > /dev/null 2> smpi.err &
  mp=$!
  victim=""
  for _ in $(seq 1 400); do
    if ls smpi/a/*/checkpoint.ilck > /dev/null 2>&1; then
      victim=$(pgrep -f "$CLI sweep sweep.yaml --out smpi" | grep -v "^$mp\$" | head -1)
      [ -n "$victim" ] && break
    fi
    sleep 0.05
  done
  if [ -n "$victim" ]; then
    kill -9 "$victim"
    tried=$((tried + 1))
    log "killed MPI rank process $victim"
  else
    fail "no MPI rank with a checkpoint found to kill"
  fi
  wait "$mp"
  resumed "" "$CLI" sweep sweep.yaml --out smpi --jobs 2
  for c in a/slip_+0.100_w2.00 a/slip_+0.500_w2.00; do same_case sref smpi $c; done
  same_table sref smpi sweep.csv
fi

# 6. Damaged checkpoints are refused, naming the file and what is wrong.
mkdir -p dmg/$CASE
cp -r ref/bed.ilbed ref/bed.json dmg/
refuse() {  # LABEL PATTERN
  "$CLI" wheel wheel.yaml --out dmg --resume > /dev/null 2> dmg.err
  local rc=$?
  if [ "$rc" -eq 0 ] || ! grep -q -E -- "$2" dmg.err; then
    fail "$1 checkpoint: exit $rc, message not matching '$2': $(tail -2 dmg.err)"
  else
    log "$1 checkpoint refused: $(grep -o -E -- "$2.*" dmg.err | head -1 | cut -c1-110)"
  fi
}
mkdir -p good && cp ref/bed.ilbed ref/bed.json good/
INTERLOCK_TEST_KILL_WRITE=checkpoint.ilck#2 "$CLI" wheel wheel.yaml --out good > /dev/null 2>&1
ck=good/$CASE/checkpoint.ilck
if [ -f "$ck" ]; then
  size=$(stat -c %s "$ck")
  head -c $((size / 2)) "$ck" > dmg/$CASE/checkpoint.ilck
  refuse truncated "checkpoint.ilck: truncated"
  head -c 4096 /dev/urandom > dmg/$CASE/checkpoint.ilck
  refuse foreign "checkpoint.ilck: not an interlock bed file"
  cp "$ck" dmg/$CASE/checkpoint.ilck
  python3 -c "import sys; p=sys.argv[1]; b=bytearray(open(p,'rb').read()); b[-100]^=0xFF; open(p,'wb').write(b)" \
    dmg/$CASE/checkpoint.ilck
  refuse corrupt "checkpoint.ilck: checksum mismatch"
else
  fail "no checkpoint to damage ($ck)"
fi

# 7. A full disk while writing the result series: the run stops with a message naming the file,
#    and the files written before (the bed, the last checkpoint) are whole; freeing the disk and
#    resuming finishes byte-identical.
rm -rf full && mkdir -p full && cp ref/bed.ilbed ref/bed.json full/
INTERLOCK_TEST_FAIL_WRITE=series.csv#1 "$CLI" wheel wheel.yaml --out full > /dev/null 2> full.err
rc=$?
if [ "$rc" -eq 0 ] || ! grep -q "series.csv: write failed (No space left on device; the disk is full" full.err; then
  fail "full disk: exit $rc, message: $(tail -2 full.err)"
fi
[ ! -e full/$CASE/series.csv ] && [ ! -e full/$CASE/series.csv.tmp ] || fail "full disk: a partial series.csv was left"
"$CLI" bed-info full/bed.ilbed > /dev/null 2>&1 || fail "full disk: the bed written before is damaged"
resumed "resuming from" "$CLI" wheel wheel.yaml --out full --resume
same_case ref full $CASE && log "full disk at series.csv: stopped cleanly, resumed byte-identical"

log "$tried kills, $fails failures"
[ "$fails" -eq 0 ]
