#!/usr/bin/env bash
# Side-by-side speed of interlock's tri-spheres and LIGGGHTS' multisphere clumps (#16 item 2):
# N tri-spheres (circumscribed radius 3.9 mm) settling in the closed box of
# `interlock bench settle --shape trisphere --spacing S`, the same box, grains, material, walls,
# time step and steps in both programs (studies/peers/trisphere/in.liggghts_trisphere says what
# differs: LIGGGHTS inserts its clumps at random, at rest, at the same number per volume).
# Not a test: it takes minutes.
#   usage: studies/peers/compare_trisphere.sh [N] [STEPS] [THREADS] [RUNS]   (default 20000 20000 2 2)
# The lattice spacing is 2.8 x the circumscribed radius (10.92 mm): at benchmark A's 2.2 x, the
# clumps' bounding spheres fill 39 % of the box, beyond what random insertion can place (about
# 38 %); at 2.8 x, 19 %. The programs run in turn, RUNS times each, on this machine (named);
# medians; interlock's ratio. THREADS is interlock's OpenMP threads and LIGGGHTS' MPI ranks.
# Installs liggghts (Debian package) when missing and this is root; INTERLOCK_NO_INSTALL=1 skips that.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
n=${1:-20000}; steps=${2:-20000}; threads=${3:-2}; runs=${4:-2}
[ "$runs" -ge 1 ] || { echo "compare_trisphere: RUNS must be at least 1" >&2; exit 2; }
if [ -z "${INTERLOCK_NO_INSTALL:-}" ] && ! command -v liggghts >/dev/null; then
  if [ "$(id -u)" -eq 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends liggghts >/dev/null ||
      echo "compare_trisphere: could not install liggghts; going on without it"
  else
    echo "compare_trisphere: liggghts missing and not root: sudo apt-get install liggghts"
  fi
fi
R=0.0039
r=$(python3 -c "import math; print($R / (1 + 1 / math.sqrt(3)))")  # sub-radius, spacing ratio 1
S=$(python3 -c "print(2.8 * $R)")
# The box of bed/scenes.cpp makeSettleBox: nx x nx x nz lattice cells of S, 20 mm headroom.
read -r lx lz <<< "$(python3 -c "
import math
n, s = $n, $S
nx = 25 if n == 20000 else max(1, round((n / 1.28) ** (1 / 3)))
nz = -(-n // (nx * nx))
print(nx * s, nz * s + 0.02)")"
ours="$here/build/studies/interlock"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$here/studies/peers/trisphere/in.liggghts_trisphere" "$work/"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u '+%F %H:%M') UTC"
echo "tri-spheres: $n grains (R 3.9 mm, sub-radius $r m), box $lx x $lx x $lz m, $steps steps of 1e-5 s, $threads threads / ranks, $runs run(s) each, in turn:"
: > "$work/rates.txt"
for k in $(seq "$runs"); do
  out=$("$ours" bench settle --shape trisphere --particles "$n" --spacing "$S" --steps "$steps" --threads "$threads" --dt 1e-5)
  python3 -c "import json,sys; d=json.loads(sys.argv[1]); print('interlock', d['particle_steps_per_s'], d['contacts_per_particle'])" "$out" >> "$work/rates.txt"
  if command -v liggghts >/dev/null; then
    (cd "$work" && mpirun -np "$threads" liggghts -in in.liggghts_trisphere -log none -var nclumps "$n" -var lx "$lx" -var lz "$lz" \
      -var r "$r" -var skin 0.0005 -var dt 1e-5 -var nsteps "$steps" > lig.out 2>&1) || { echo "liggghts failed: $(tail -3 "$work/lig.out")"; continue; }
    t=$(grep -a -E '^Loop time of' "$work/lig.out" | tail -1 | awk '{print $4}')
    atoms=$(grep -a -E '^Loop time of' "$work/lig.out" | tail -1 | sed -n 's/.* with \([0-9]*\) atoms.*/\1/p')
    [ "$atoms" = "$((3 * n))" ] || echo "  liggghts inserted $atoms spheres, not $((3 * n)): its rate is per inserted clump"
    echo "liggghts $(python3 -c "print(($atoms // 3) * $steps / $t)") -" >> "$work/rates.txt"
  fi
done
python3 - "$work/rates.txt" <<'PY'
import statistics, sys
rates, contacts = {}, []
for line in open(sys.argv[1]):
    k, v, c = line.split()
    rates.setdefault(k, []).append(float(v))
    if c != "-": contacts.append(float(c))
med = {k: statistics.median(v) for k, v in rates.items()}
for k, v in rates.items():
    print("  %-10s median %.3e grain-steps/s  (runs: %s)" % (k, med[k], ", ".join("%.3e" % x for x in v)))
if contacts:
    print("  interlock's grains end with %.2f contacts each (median): the pile has formed when this is ~2 or more" % statistics.median(contacts))
if "liggghts" in med:
    print("  interlock / liggghts = %.2f" % (med["interlock"] / med["liggghts"]))
PY
