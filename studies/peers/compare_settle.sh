#!/usr/bin/env bash
# Side-by-side speed of interlock and the peer DEM codes on benchmark A (20,000 spheres settling,
# shared/peers/benchA) and, for polyhedra, interlock's benchmark-B scene against the figures the
# peers gave on this machine kind (shared/peers/RESULTS.md). Not a test: it takes minutes.
#   usage: studies/peers/compare_settle.sh [STEPS] [THREADS] [RUNS]      (default 20000 2 2)
# The programs run in turn (interlock, LIGGGHTS, LAMMPS, then again), RUNS times, on this machine;
# medians of the runs; interlock's ratio to the fastest peer. THREADS is interlock's OpenMP
# threads and the peers' MPI ranks. Installs the peers (Debian packages lammps, liggghts) when
# missing and this is root; INTERLOCK_NO_INSTALL=1 skips that. OLD_BINARY=path adds another
# interlock build to the rotation (a before/after from the same run).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
steps=${1:-20000}; threads=${2:-2}; runs=${3:-2}
[ "$runs" -ge 1 ] || { echo "compare_settle: RUNS must be at least 1" >&2; exit 2; }
peers="$here/../shared/peers"
[ -d "$peers" ] || { echo "compare_settle: $peers not found (the shared folder beside the checkout)"; exit 2; }
if [ -z "${INTERLOCK_NO_INSTALL:-}" ] && { ! command -v liggghts >/dev/null || ! command -v lmp >/dev/null; }; then
  if [ "$(id -u)" -eq 0 ]; then
    echo "compare_settle: installing the peers (lammps, liggghts)"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends lammps liggghts >/dev/null ||
      echo "compare_settle: could not install the peers; going on without them"
  else
    echo "compare_settle: lammps/liggghts missing and not root: sudo apt-get install lammps liggghts"
  fi
fi
work=$(mktemp -d)
cp -r "$peers"/. "$work"/
cd "$work"
python3 gen_lattice.py >/dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
loop_time() { grep -a -m1 -E '^Loop time of' "$1" | awk '{print $4}'; }
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u '+%F %H:%M') UTC"
echo "benchmark A, $steps steps, $threads threads (interlock) / ranks (peers), $runs run(s) each, in turn:"
: > rates.txt
ours_bin="$here/build/studies/interlock"
for r in $(seq "$runs"); do
  out=$("$ours_bin" bench settle --shape sphere --particles 20000 --steps "$steps" --threads "$threads")
  echo "interlock $(python3 -c "import json,sys; print(json.loads(sys.argv[1])['particle_steps_per_s'])" "$out")" >> rates.txt
  if [ -n "${OLD_BINARY:-}" ]; then
    out=$("$OLD_BINARY" bench settle --shape sphere --particles 20000 --steps "$steps" --threads "$threads")
    echo "interlock-old $(python3 -c "import json,sys; print(json.loads(sys.argv[1])['particle_steps_per_s'])" "$out")" >> rates.txt
  fi
  if command -v liggghts >/dev/null; then
    (cd benchA && mpirun -np "$threads" liggghts -in in.liggghts -var nsteps "$steps" -log none > ../lig.out 2>&1) || true
    t=$(loop_time lig.out); [ -n "$t" ] && echo "liggghts $(python3 -c "print(20000*$steps/$t)")" >> rates.txt
  fi
  if command -v lmp >/dev/null; then
    (cd benchA && mpirun -np "$threads" lmp -in in.lammps_granular -var nsteps "$steps" -log none > ../lmp.out 2>&1) || true
    t=$(loop_time lmp.out); [ -n "$t" ] && echo "lammps $(python3 -c "print(20000*$steps/$t)")" >> rates.txt
  fi
done
python3 - rates.txt <<'PY'
import statistics, sys
rates = {}
for line in open(sys.argv[1]):
    k, v = line.split()
    rates.setdefault(k, []).append(float(v))
med = {k: statistics.median(v) for k, v in rates.items()}
for k, v in rates.items():
    print("  %-14s median %.3e particle-steps/s  (runs: %s)" % (k, med[k], ", ".join("%.3e" % x for x in v)))
peers = {k: m for k, m in med.items() if k in ("liggghts", "lammps")}
if peers:
    best = max(peers, key=peers.get)
    print("  interlock / fastest peer (%s) = %.2f" % (best, med["interlock"] / peers[best]))
    for k in peers:
        print("  interlock / %s = %.2f" % (k, med["interlock"] / peers[k]))
else:
    print("  (no peer ran: compare with shared/peers/RESULTS.md: LIGGGHTS 1.02e7, LAMMPS 1.02e7 on 2 ranks, another day)")
if "interlock-old" in med:
    print("  interlock / interlock-old = %.2f" % (med["interlock"] / med["interlock-old"]))
PY
cubes=$("$here/build/studies/interlock" bench settle --shape polyhedron --particles 2016 --steps 8000 --threads "$threads")
python3 - "$cubes" <<'PY'
import json, sys
r = json.loads(sys.argv[1])
print("benchmark B scene (2016 cubes of 4 mm, 8000 steps): %.3e body-steps/s, dense %.3e" % (r["particle_steps_per_s"], r["dense_particle_steps_per_s"]))
print("  vs Yade Polyhedra on this machine kind (RESULTS.md): 7.4e4 (2 threads) -> x%.1f; dense 2.6e4 -> x%.1f" %
      (r["particle_steps_per_s"] / 7.4e4, r["dense_particle_steps_per_s"] / 2.6e4))
PY
rm -rf "$work"
