# interlock verdict studies/configs/verdict_candidate.yaml — the shape question at the candidate
# study scale (wheel_candidate.yaml; not shown converged: run converge_candidate.yaml beside it).
# Matched beds of the four columns, 8 realisations (bed seeds 1..8) each, the full slip sweep.
# Projected cost (docs/shape_question.md): ~94 core-h, ~52 of them the polyhedra (re-projected
# 2026-12-24 from one measured tri-sphere and one polyhedral bed and case at this scale,
# verdict_candidate_probe.yaml; ~90 and ~330 before). Meant for a farm:
# `mpirun -n 128 interlock verdict studies/configs/verdict_candidate.yaml` (64 nodes of 2 cores:
# ~1.8 h, bounded by one polyhedral bed plus one polyhedral case); finished cases are kept,
# a killed run resumes, `--report` analyses what has finished.
base: wheel_candidate.yaml
slips: [0, 0.1, 0.3, 0.5, 0.7, 0.9]
realisations: 8            # n = (sd / 3 N)^2 at the quick scale's spread: 2, 1, 21 at i = 0, 0.1, 0.3
columns:
  - {name: sphere, set: {bed: {grain: {shape: sphere}}}}
  - {name: trisphere}      # Johnson et al.'s grain
  - {name: polyhedron, set: {bed: {grain: {shape: polyhedron}}, rig: {dt_scale: 0.5}}}   # half the step under the 70 GPa wheel
  # d uniform in [6.7, 13.3] mm about the same median: its largest grains fit the 45 mm layers,
  # so unlike the quick verdict this column keeps the 2 layers (no layer confound)
  - {name: broad, set: {bed: {grain: {distribution: uniform, spread: 2}}}}
compare: [[polyhedron, trisphere], [trisphere, sphere], [broad, trisphere]]
low_slip_max: 0.3
level: 0.95
output: {dir: ../../out/verdict-candidate}
jobs: 2
threads: 1
