#!/usr/bin/env bash
# interlock vs LIGGGHTS single-wheel cross-check (issue #5). From the repository root:
#   bash studies/peers/wheel/run_crosscheck.sh
# Environment: BUILD (default build: setup.sh builds interlock and interlock-peer-export there),
#   SLIP (0.3), OUT (out/peer-wheel), NP (LIGGGHTS MPI ranks, 1 = no mpirun; 1 rank was 3.7x faster than 2 on the shared VM),
#   THREADS (interlock threads, default 1: the figures in README.md were measured so), FRESH_BED=1,
#   SKINS ("0.0014 0.0016": extra LIGGGHTS realisations with another neighbour skin, i.e. another
#   summation order; "" for none) for the run-to-run scatter.
# Steps (one heavy process at a time): 1) sphere bed with interlock (bed_spheres.yaml), 2) export
# it, the wheel STL and the matched parameters for LIGGGHTS, 3) interlock wheel at SLIP,
# 4) LIGGGHTS on the exported case, 5) compare.py: the side-by-side table.
set -euo pipefail
cd "$(dirname "$0")/../../.."
HERE=studies/peers/wheel
BUILD=${BUILD:-build}
SLIP=${SLIP:-0.3}
OUT=${OUT:-out/peer-wheel}
NP=${NP:-1}
THREADS=${THREADS:-1}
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

# 4b) further LIGGGHTS realisations (same physics, another neighbour skin -> another summation order)
REAL=()
for sk in ${SKINS-0.0014 0.0016}; do
  d="${LIG}_skin$sk"
  mkdir -p "$d"
  cp "$LIG"/{bed.data,params.json,surface.csv,wheel_mesh.stl,wheel_placed.stl,in.wheel_crosscheck} "$d/"
  sed "s/^variable skin equal .*/variable skin equal $sk/" "$LIG/params.in" > "$d/params.in"
  (cd "$d" && t=$(date +%s.%N) && liggghts -in in.wheel_crosscheck > liggghts.out 2>&1 &&
   echo "$(echo "$(date +%s.%N) - $t" | bc) s, 1 MPI rank, skin $sk" > wall_s.txt)
  REAL+=("$d")
done

# 5) table
python3 $HERE/compare.py --interlock "$ICASE" --liggghts "$LIG" "${REAL[@]}" --out "$OUT/compare_slip_$SLIP" --label "slip $SLIP"
