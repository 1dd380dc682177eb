#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The `paper` bed's preparation, measured on a full-depth column of it and projected to the full
# 1.0 x 0.4 m box. The column is the paper preset (tri-spheres of circumscribed radius 3.9 mm,
# 7 layers over 0.22 m, target 0.62 +- 0.005, the closed loop) on a SIDE_M x SIDE_M floor, so a
# layer holds SIDE^2 / 0.4 m^2 of the paper bed's 55,381 grains. It is prepared twice in turn,
# RUNS times each: with every grain below settling with each new layer (the procedure as it was),
# and with the grains more than FREEZE_D grain sizes below the new layer held
# (bed.run.freeze_depth_d). It prints, per variant, the wall times (median), the grain-steps
# settled (free grains only, and all), the layers' packings and the bulk packing, surface and
# coordination, and the projection of the full bed:
#   grain-steps of the column x (paper grains / column grains) x the paper scale's cost per
#   grain-step while settling, measured here on the paper bed's first layer over the full floor
#   (55,381 grains deposited and settled once at the settling friction, COST_THREADS threads:
#   wall time over grains x steps, so deposit and writing are inside it);
# for the held variant, its free grains' steps plus its held grains' steps weighted by what a held
# grain costs relative to a free one, measured on the column: the held run's wall time less its
# free grain-steps at the full run's cost per grain-step, over its held grain-steps at that cost.
# The settled-bed cost of a wheel run at full size is studies/bench/paper_cost.sh's; PAPER_COST
# names its JSON so that the summary carries both.
# usage: studies/bench/paper_bed_column.sh [OUT=out/paper-column] [SIDE_M=0.1] [THREADS=2] [FREEZE_D=5]
#        [RUNS=1] [PAPER_COST=out/paper-cost/paper_cost.json] [COST_THREADS=2]
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-out/paper-column}
SIDE=${2:-0.1}
T=${3:-2}
F=${4:-5}
RUNS=${5:-1}
COST=${6:-out/paper-cost/paper_cost.json}
CT=${7:-2}
CLI=${CLI:-./build/studies/interlock}
mkdir -p "$OUT"
cat /proc/cpuinfo | grep -m1 "model name" | sed 's/^.*: /machine: /' > "$OUT/machine.txt"
echo "cores: $(nproc); $(date -u +%Y-%m-%dT%H:%MZ); $(git rev-parse --short HEAD 2>/dev/null || echo no-git)" >> "$OUT/machine.txt"
for v in full held; do
  fd=0; [ $v = held ] && fd=$F
  cat > "$OUT/$v.yaml" <<EOF
preset: paper
bed: {name: paper-column-$v, length_m: $SIDE, width_m: $SIDE}
run: {freeze_depth_d: $fd}
EOF
done
# One preparation: NAME (its folder under OUT), CONFIG, THREADS. A finished one (its report and its
# time written, from the same config) is kept: a stopped script picks up where it was.
prepare() {
  local name=$1 cfg=$2 threads=$3 rc=0
  if [ -f "$OUT/$name/bed.json" ] && [ -f "$OUT/$name.time" ] && cmp -s "$cfg" "$OUT/$name/config.yaml"; then
    echo "$name: kept from an earlier run of this script"; return
  fi
  rm -rf "$OUT/$name"
  /usr/bin/time -f "%e %M" -o "$OUT/$name.time" $CLI bed "$cfg" --out "$OUT/$name" --threads "$threads" \
    2> "$OUT/$name.log" || rc=$?
  # exit 5: a layer missed the target; the bed is still written and reported (see its log)
  [ $rc -eq 0 ] || [ $rc -eq 5 ] || { tail -20 "$OUT/$name.log"; exit $rc; }
  cp "$cfg" "$OUT/$name/config.yaml"
  echo "$name: $(cat "$OUT/$name.time") (wall s, peak kB)"
}
for r in $(seq 1 "$RUNS"); do
  # Alternated: full first on odd runs, held first on even ones.
  order="full held"; [ $((r % 2)) -eq 0 ] && order="held full"
  for v in $order; do prepare "$v-$r" "$OUT/$v.yaml" "$T"; done
done
# The paper scale's settling cost: its first layer over the whole floor, deposited and settled once.
cat > "$OUT/layer1.yaml" <<EOF
preset: paper
bed: {name: paper-layer1, layers: 1, depth_m: 0.0314285714, closed_loop: false}
EOF
prepare layer1 "$OUT/layer1.yaml" "$CT"
python3 - "$OUT" "$RUNS" "$COST" "$CT" <<'EOF'
import json, os, re, statistics, sys
out, runs, cost_path, cost_threads = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
PAPER_GRAINS_PER_LAYER = 55381  # bed/presets.cpp's paper box: BedSpec::grainsPerLayer
def parse(v, r):
    log = open(f"{out}/{v}-{r}.log").read()
    wall, rss = map(float, open(f"{out}/{v}-{r}.time").read().split()[-2:])
    gs_all = gs_free = 0
    for m in re.finditer(r"settled (\d+) grains(?: \((\d+) held\))? in (\d+) steps", log):
        n, h, s = int(m.group(1)), int(m.group(2) or 0), int(m.group(3))
        gs_all += n * s
        gs_free += (n - h) * s
    rep = json.load(open(f"{out}/{v}-{r}/bed.json"))
    return {"wall_s": wall, "peak_rss_mb": rss / 1024, "grain_steps_all": gs_all, "grain_steps_free": gs_free,
            "grains_per_layer": rep["spec"]["grains_per_layer"], "packing": rep["report"]["packing"],
            "surface_mean_m": rep["report"]["surface_mean_m"], "coordination": rep["report"]["coordination"],
            "layers": [{k: L[k] for k in ("layer", "packing", "friction", "trials", "reached")} for L in rep["report"]["layers"]]}
res = {v: [parse(v, r) for r in range(1, runs + 1)] for v in ("full", "held")}
med = lambda v, k: statistics.median(x[k] for x in res[v])
scale = PAPER_GRAINS_PER_LAYER / res["full"][0]["grains_per_layer"]
summary = {"machine": open(f"{out}/machine.txt").read().strip(), "runs": res, "paper_over_column": scale}
f, h = {k: med("full", k) for k in ("wall_s", "grain_steps_all")}, {k: med("held", k) for k in ("wall_s", "grain_steps_all", "grain_steps_free")}
summary["column"] = {
    "full_wall_s": f["wall_s"], "held_wall_s": h["wall_s"], "held_speedup": f["wall_s"] / h["wall_s"],
    # Cost of a grain-step at the column's size, from the full procedure (every grain free).
    "us_per_grain_step_full": 1e6 * f["wall_s"] / f["grain_steps_all"],
    # A held grain's step, from the held run: its wall less its free grain-steps at the full run's cost.
    "held_grain_cost_relative": max(0.0, (h["wall_s"] - f["wall_s"] / f["grain_steps_all"] * h["grain_steps_free"]) /
                                    (f["wall_s"] / f["grain_steps_all"] * (h["grain_steps_all"] - h["grain_steps_free"])))
                                if h["grain_steps_all"] > h["grain_steps_free"] else None,
}
l1_log = open(f"{out}/layer1.log").read()
m = re.search(r"settled (\d+) grains in (\d+) steps", l1_log)
l1_wall, l1_rss = map(float, open(f"{out}/layer1.time").read().split()[-2:])
c = 1e6 * l1_wall / (int(m.group(1)) * int(m.group(2)))
rho = summary["column"]["held_grain_cost_relative"] or 0.0
full_gs = f["grain_steps_all"] * scale
held_gs = (h["grain_steps_free"] + rho * (h["grain_steps_all"] - h["grain_steps_free"])) * scale
summary["paper_layer1"] = {"grains": int(m.group(1)), "steps": int(m.group(2)), "wall_s": l1_wall,
                           "peak_rss_mb": l1_rss / 1024, "threads": cost_threads, "us_per_grain_step": c}
summary["projection"] = {
    "us_per_grain_step_settling": c, "threads": cost_threads,
    "full_procedure_h": full_gs * c * 1e-6 / 3600, "held_h": held_gs * c * 1e-6 / 3600,
    "held_if_held_grains_cost_as_much_as_free_h": h["grain_steps_all"] * scale * c * 1e-6 / 3600,
    "note": "column grain-steps x paper/column grains x the paper layer 1 settling cost per grain-step; "
            "held grains weighted by their relative cost measured on the column"}
if os.path.exists(cost_path):
    pc = json.load(open(cost_path))
    summary["wheel_run"] = {k: pc.get(k) for k in ("bed_file", "grains", "s_per_step", "us_per_grain_step",
                                                   "projected_run_h", "peak_rss_mb")}
json.dump(summary, open(f"{out}/paper_bed_column.json", "w"), indent=1)
print(json.dumps({k: summary.get(k) for k in ("machine", "paper_over_column", "column", "paper_layer1", "projection", "wheel_run")}, indent=1))
for v in ("full", "held"):
    for i, x in enumerate(res[v], 1):
        print(f"{v} run {i}: wall {x['wall_s']:.0f} s, bed packing {x['packing']:.4f}, surface {1e3*x['surface_mean_m']:.2f} mm, "
              f"coordination {x['coordination']:.2f}, layers " + " ".join(f"{L['packing']:.4f}{'' if L['reached'] else '!'}" for L in x['layers']))
EOF
