#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Shows that a change left the physics bit for bit. The same cases run with two interlock
# binaries (built from the commits before and after), and the final states are compared:
#   - benchmark A: 20,000 spheres, 20,000 steps;
#   - a tri-sphere box and a polyhedral box (bench settle);
#   - a prepared polyhedral bed (bed-info state_hash);
#   - the quick preset's sweep: its tri-sphere bed's state_hash, and sweep.json less wall time
#     and peak memory.
# Any difference fails the script. About 25 min on 2 cores for both binaries.
# usage: studies/bench/bit_identity.sh OLD_INTERLOCK NEW_INTERLOCK [OUT_DIR] [PARTS]
#   PARTS: any of "bench bed sweep" (default: all three)
set -euo pipefail
old=$(realpath "$1"); new=$(realpath "$2"); out=${3:-out/bit_identity}; parts=${4:-bench bed sweep}
mkdir -p "$out"
out=$(realpath "$out")
here=$(cd "$(dirname "$0")/../.." && pwd)
fail=0
hash_of() { python3 -c "import json,sys; print(json.loads(sys.stdin.read().strip().splitlines()[-1])['state_hash'])"; }
compare() {  # label old new
  if [ "$2" == "$3" ]; then echo "same      $1: $2"; else echo "DIFFERENT $1: $2 vs $3"; fail=1; fi
}
bench() {  # label args...
  local label=$1; shift
  local a b
  a=$("$old" bench settle "$@" | hash_of); b=$("$new" bench settle "$@" | hash_of)
  compare "$label" "$a" "$b"
}
if [[ " $parts " == *" bench "* ]]; then
bench "benchmark A (20k spheres, 20k steps, dt 1e-5)" --shape sphere --particles 20000 --steps 20000 --threads 2 --dt 1e-5
bench "tri-spheres (2k, 2k steps)" --shape trisphere --particles 2000 --steps 2000 --threads 2
bench "polyhedra (benchmark B: 2016 cubes, 8k steps)" --shape polyhedron --particles 2016 --steps 8000 --threads 2
fi

if [[ " $parts " == *" bed "* ]]; then
# A small polyhedral bed, prepared layer by layer (closed-loop friction schedule).
sed -e 's/shape: trisphere /shape: polyhedron /' -e 's/circumscribed_radius_m: 0.009 /equivalent_diameter_m: 0.012 /' -e 's/length_m: 0.46 /length_m: 0.20 /' \
    -e 's/width_m: 0.22 /width_m: 0.10 /' -e 's/depth_m: 0.06 /depth_m: 0.05 /' \
    "$here/studies/configs/bed_quick.yaml" > "$out/bed_poly.yaml"
grep -q "shape: polyhedron" "$out/bed_poly.yaml" && grep -q "equivalent_diameter_m: 0.012" "$out/bed_poly.yaml" || { echo "bit_identity.sh: bed_quick.yaml changed; update the sed"; exit 2; }
for v in old new; do
  bin=$old; [ $v == new ] && bin=$new
  rc=0; "$bin" bed "$out/bed_poly.yaml" --out "$out/bed_poly_$v" --threads 2 > "$out/bed_poly_$v.log" 2>&1 || rc=$?
  # 5: a layer missed its packing target (the bed is still written); anything else is a failure.
  [ $rc -eq 0 ] || [ $rc -eq 5 ] || { echo "bit_identity.sh: bed preparation failed ($v, exit $rc): $out/bed_poly_$v.log"; exit 2; }
  "$bin" bed-info "$out/bed_poly_$v/bed.ilbed" | hash_of > "$out/bed_poly_$v.hash"
done
compare "polyhedral bed (bed_quick at 0.20 x 0.10 x 0.05 m)" "$(cat "$out/bed_poly_old.hash")" "$(cat "$out/bed_poly_new.hash")"
fi

if [[ " $parts " == *" sweep "* ]]; then
  for v in old new; do
    bin=$old; [ $v == new ] && bin=$new
    "$bin" wheel --preset quick --out "$out/quick_$v" --threads 2 > "$out/quick_$v.log" 2>&1
  done
  compare "quick sweep's tri-sphere bed" "$("$old" bed-info "$out/quick_old/bed.ilbed" | hash_of)" \
    "$("$new" bed-info "$out/quick_new/bed.ilbed" | hash_of)"
  strip='import json,sys
def clean(o):
    if isinstance(o, dict): return {k: clean(v) for k, v in o.items() if k not in ("wall_s", "peak_rss_mb", "config", "source")}
    if isinstance(o, list): return [clean(v) for v in o]
    return o
print(json.dumps(clean(json.load(open(sys.argv[1]))), sort_keys=True))'
  compare "quick sweep.json (less wall_s, peak_rss_mb, paths)" \
    "$(python3 -c "$strip" "$out/quick_old/sweep.json" | sha256sum | cut -c1-16)" \
    "$(python3 -c "$strip" "$out/quick_new/sweep.json" | sha256sum | cut -c1-16)"
fi
exit $fail
