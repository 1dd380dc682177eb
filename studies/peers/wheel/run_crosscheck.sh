#!/usr/bin/env bash
# interlock vs LIGGGHTS single-wheel cross-check (issue #5). From the repository root:
#   bash studies/peers/wheel/run_crosscheck.sh
# Environment: BUILD (default build-peer: the build folder with interlock and interlock-peer-export),
#   SLIP (0.3), OUT (out/peer-wheel), NP (LIGGGHTS MPI ranks, 2; 1 runs without mpirun),
#   THREADS (interlock threads, 2), FRESH_BED=1 to prepare the bed again.
# Steps (one heavy process at a time): 1) sphere bed with interlock (bed_spheres.yaml), 2) export
# it, the wheel STL and the matched parameters for LIGGGHTS, 3) interlock wheel at SLIP,
# 4) LIGGGHTS on the exported case, 5) compare.py: the side-by-side table.
set -euo pipefail
cd "$(dirname "$0")/../../.."
HERE=studies/peers/wheel
BUILD=${BUILD:-build-peer}
SLIP=${SLIP:-0.3}
OUT=${OUT:-out/peer-wheel}
NP=${NP:-2}
THREADS=${THREADS:-2}
IL=$BUILD/studies/interlock
EX=$BUILD/studies/interlock-peer-export
command -v liggghts >/dev/null || { echo "run_crosscheck: liggghts not found (apt-get install -y liggghts)"; exit 2; }
[ -x "$IL" ] && [ -x "$EX" ] || { echo "run_crosscheck: build first: ninja -C $BUILD interlock interlock-peer-export"; exit 2; }
mkdir -p "$OUT"

# 1) bed (cached; the wheel config names out/peer-wheel/bed/bed.ilbed)
if [ "${FRESH_BED:-0}" = 1 ] || [ ! -f "$OUT/bed/bed.ilbed" ]; then
  t=$(date +%s.%N)
  rc=0; "$IL" bed $HERE/bed_spheres.yaml --out "$OUT/bed" --threads "$THREADS" || rc=$?
  # exit 5: a layer missed its packing target; the bed is still written and usable for a cross-check
  [ $rc = 0 ] || [ $rc = 5 ] || exit $rc
  echo "$(echo "$(date +%s.%N) - $t" | bc) s" > "$OUT/bed/wall_s.txt"
fi
[ "$OUT" = out/peer-wheel ] || echo "run_crosscheck: note: wheel_crosscheck.yaml names out/peer-wheel/bed/bed.ilbed"

# 2) export (the same Rig set-up as interlock wheel: wheel start, time step, duration, materials)
LIG="$OUT/liggghts_slip_$SLIP"
mkdir -p "$LIG"
"$EX" $HERE/wheel_crosscheck.yaml --slip "$SLIP" --out "$LIG"
cp $HERE/in.wheel_crosscheck "$LIG/"

# 3) interlock
"$IL" wheel $HERE/wheel_crosscheck.yaml --slip "$SLIP" --threads "$THREADS" 2>&1 | tee "$OUT/interlock_slip_$SLIP.log" | grep -v "%" || true
ICASE=$(printf "%s/interlock/slip_%+.3f_w%.2f" "$OUT" "$SLIP" 2.0)
[ -f "$ICASE/summary.json" ] || { echo "run_crosscheck: interlock gave no $ICASE/summary.json"; exit 1; }

# 4) LIGGGHTS
(
  cd "$LIG"
  rm -f liggghts_series.txt wheel_dump_*.stl
  t=$(date +%s.%N)
  if [ "$NP" -gt 1 ]; then
    mpirun --allow-run-as-root --oversubscribe -np "$NP" liggghts -in in.wheel_crosscheck > liggghts.out 2>&1
  else
    liggghts -in in.wheel_crosscheck > liggghts.out 2>&1
  fi
  echo "$(echo "$(date +%s.%N) - $t" | bc) s, $NP MPI ranks" > wall_s.txt
  grep -i -m5 "warn" liggghts.out || true
)

# 5) table
python3 $HERE/compare.py --interlock "$ICASE" --liggghts "$LIG" --out "$OUT/compare_slip_$SLIP" --label "slip $SLIP"
