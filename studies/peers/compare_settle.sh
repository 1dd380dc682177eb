#!/usr/bin/env bash
# Side-by-side speed of interlock and the peer DEM codes on benchmark A (20,000 spheres settling,
# shared/peers/benchA) and, for polyhedra, interlock's benchmark-B scene against the figures the
# peers gave on this machine kind (shared/peers/RESULTS.md). Not a test: it takes minutes and
# needs the peers (apt-get install -y lammps liggghts).
#   usage: studies/peers/compare_settle.sh [STEPS] [THREADS]      (default 20000 2)
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
steps=${1:-20000}; threads=${2:-2}
peers="$here/../shared/peers"
[ -d "$peers" ] || { echo "compare_settle: $peers not found (the shared folder beside the checkout)"; exit 2; }
work=$(mktemp -d)
cp -r "$peers"/. "$work"/
cd "$work"
python3 gen_lattice.py >/dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
loop_time() { grep -a -m1 -E '^Loop time of' "$1" | awk '{print $4}'; }
declare -A rate
if command -v liggghts >/dev/null; then
  (cd benchA && mpirun -np "$threads" liggghts -in in.liggghts -var nsteps "$steps" -log none > ../lig.out 2>&1) || true
  t=$(loop_time lig.out); [ -n "$t" ] && rate[liggghts]=$(python3 -c "print(20000*$steps/$t)")
fi
if command -v lmp >/dev/null; then
  (cd benchA && mpirun -np "$threads" lmp -in in.lammps_granular -var nsteps "$steps" -log none > ../lmp.out 2>&1) || true
  t=$(loop_time lmp.out); [ -n "$t" ] && rate[lammps]=$(python3 -c "print(20000*$steps/$t)")
fi
ours=$("$here/build/studies/interlock" bench settle --shape sphere --particles 20000 --steps "$steps" --threads "$threads")
rate[interlock]=$(python3 -c "import json,sys; print(json.loads(sys.argv[1])['particle_steps_per_s'])" "$ours")
echo "benchmark A, $steps steps, $threads ranks/threads (particle-steps/s):"
for k in "${!rate[@]}"; do printf "  %-10s %.3e\n" "$k" "${rate[$k]}"; done
for k in liggghts lammps; do
  [ -n "${rate[$k]:-}" ] && python3 -c "print('  interlock / $k = %.2f' % (${rate[interlock]}/${rate[$k]}))"
done
[ -z "${rate[liggghts]:-}${rate[lammps]:-}" ] && echo "  (no peer installed: compare with shared/peers/RESULTS.md: LIGGGHTS 1.02e7, LAMMPS 1.02e7 on 2 ranks)"
cubes=$("$here/build/studies/interlock" bench settle --shape polyhedron --particles 2016 --steps 8000 --threads "$threads")
python3 - "$cubes" <<'PY'
import json, sys
r = json.loads(sys.argv[1])
print("benchmark B scene (2016 cubes of 4 mm, 8000 steps): %.3e body-steps/s, dense %.3e" % (r["particle_steps_per_s"], r["dense_particle_steps_per_s"]))
print("  vs Yade Polyhedra on this machine kind (RESULTS.md): 7.4e4 (2 threads) -> x%.1f; dense 2.6e4 -> x%.1f" %
      (r["particle_steps_per_s"] / 7.4e4, r["dense_particle_steps_per_s"] / 2.6e4))
PY
rm -rf "$work"
