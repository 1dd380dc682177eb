#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The paper wheel case's cost per step while the wheel is *driven*, not only while it is lowered
# (paper_cost.sh's 100- and 1,100-step runs end before the wheel touches the bed). One run on a
# given full-size bed (BED, e.g. out/paper-tiled/bed.ilbed from `interlock bed-tile`), with the
# load ramp and spin-up shortened to RAMP_S each so that the drive begins within a few thousand
# steps instead of ~23,600; the wheel's path up to the steady rut is then not the paper's, which
# does not matter for a cost measurement. Every progress line is stamped with the wall clock, and
# the cost per step is read off per phase (falling to the bed, in contact under the ramp, driven):
# the differences between stamped lines, so reading the 1.3 GB bed at start-up is not in them.
# usage: BED=file studies/bench/paper_driven.sh [OUT=out/paper-driven] [STEPS=12000] [THREADS=2] [RAMP_S=0.02]
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-out/paper-driven}
STEPS=${2:-12000}
T=${3:-2}
RAMP_S=${4:-0.02}
CLI=${CLI:-./build/studies/interlock}
BED=${BED:-}
# The rig advances 100 steps at a time and stops at the first multiple of 100 past the asked step.
[ $((STEPS % 100)) -eq 0 ] && [ "$STEPS" -gt 0 ] || { echo "paper_driven: STEPS=$STEPS must be a positive multiple of 100" >&2; exit 2; }
[ -n "$BED" ] && [ -f "$BED" ] || { echo "paper_driven: set BED=path/bed.ilbed (a full-size bed; BED='$BED' is not a file)" >&2; exit 2; }
mkdir -p "$OUT"
cat > "$OUT/wheel.yaml" <<EOF
preset: paper
bed: {file: $(realpath "$BED")}
rig: {slips: [0.3], ramp_time_s: $RAMP_S, spinup_time_s: $RAMP_S}
output: {checkpoint_every_s: 0, vtk_snapshots: 0}
threads: $T
EOF
# A finished run (its log ends at the asked step) is kept and only analysed again.
if ! grep -q "stopped at step $STEPS as asked" "$OUT/wheel.log" 2>/dev/null; then
  rm -rf "$OUT/wheel"
  start=$(date +%s.%N)
  # Stamp each stderr line with seconds since the start (the run prints one every ~20 s).
  set +e
  /usr/bin/time -f "%e %M" -o "$OUT/wheel.time" $CLI wheel "$OUT/wheel.yaml" --out "$OUT/wheel" \
    --stop-after-steps "$STEPS" 2>&1 >/dev/null | while IFS= read -r line; do
      printf '%.2f %s\n' "$(echo "$(date +%s.%N) - $start" | bc)" "$line"; done > "$OUT/wheel.log"
  rc=${PIPESTATUS[0]}
  set -e
  [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || { tail -20 "$OUT/wheel.log"; exit "$rc"; }
fi
python3 - "$OUT" "$RAMP_S" <<'PYEOF'
import json, re, sys
out, ramp = sys.argv[1], float(sys.argv[2])
lines = open(f"{out}/wheel.log").read().splitlines()
head = next((l for l in lines if "time step" in l), None)
m = head and re.search(r"(\d+) grains, time step ([0-9.eE+-]+) s .*?; ([0-9.eE+-]+) s to simulate \((\d+) steps\)", head)
if not m:
    sys.exit(f"paper_driven: no case header in {out}/wheel.log")
grains, dt = int(m.group(1)), float(m.group(2))
pts = []  # (wall s, simulated t, Fz)
for l in lines:
    p = re.match(r"([0-9.]+) .*?% t ([0-9.]+) of [0-9.]+ s, DP (-?[0-9.]+) N, sinkage (-?[0-9.]+) mm, Fz (-?[0-9.]+) N", l)
    if p:
        pts.append((float(p.group(1)), float(p.group(2)), float(p.group(5))))
# The progress line prints t at the last output interval (5 ms, 393 steps), every ~20 s of wall
# time. A phase's cost is read between the first lines at which t changed, its first and its
# last, so each end's wall time is late by at most the gap between two lines (wall_gap_s).
def phase(name, sel):
    q = [x for x in pts if sel(x)]
    q = [x for i, x in enumerate(q) if i == 0 or x[1] != q[i - 1][1]]
    if len(q) < 2 or q[-1][1] <= q[0][1]:
        return {"phase": name, "lines": len(q)}
    steps = (q[-1][1] - q[0][1]) / dt
    s = (q[-1][0] - q[0][0]) / steps
    return {"phase": name, "t_s": [q[0][1], q[-1][1]], "steps": round(steps), "wall_s": q[-1][0] - q[0][0],
            "s_per_step": s, "us_per_grain_step": 1e6 * s / grains}
touch = next((x[1] for x in pts if x[2] > 0), None)
gaps = [b[0] - a[0] for a, b in zip(pts, pts[1:])]
drive0 = 2 * ramp  # the spin-up ends here: omega and v are at their set values from then on
r = {"grains": grains, "dt_s": dt, "ramp_and_spinup_s": ramp, "first_contact_t_s": touch,
     "wall_gap_s": max(gaps) if gaps else None,
     "phases": [phase("before contact", lambda x: touch is None or x[1] < touch),
                phase("in contact, before the full drive", lambda x: touch is not None and touch <= x[1] < max(drive0, touch)),
                phase("driven", lambda x: touch is not None and x[1] >= max(drive0, touch))],
     }
# /usr/bin/time's last line is "wall_s peak_rss_kB" (a line before it notes the exit status 3 of a stop)
wall, rss = open(f"{out}/wheel.time").read().splitlines()[-1].split()
r["wall_s"], r["peak_rss_gb"] = float(wall), float(rss) / 2**20
json.dump(r, open(f"{out}/paper_driven.json", "w"), indent=1)
print(json.dumps(r, indent=1))
PYEOF
