# interlock verdict studies/configs/verdict_quick_polyhedra.yaml — the polyhedron column of
# verdict_quick.yaml with three realisations (bed seeds 1, 2, 3) instead of one, beside the
# tri-sphere column it is compared with. Everything else as there: the quick box, 2 layers,
# target packing 0.62 +- 0.01, volume-equivalent median diameter 14.9 mm, polyhedra at half the
# step. After the polyhedron contact speed-ups of 2026-12-22 (docs/engine.md) a polyhedral quick
# case costs about what a tri-sphere case did when verdict_quick.yaml was run, so the column no
# longer needs to stop at one realisation. Seed 1 of each column is verdict_quick.yaml's own case.
base: wheel_quick.yaml
slips: [0, 0.1, 0.3, 0.5, 0.7, 0.9]
realisations: 3
columns:
  - {name: trisphere}
  - {name: polyhedron, set: {bed: {grain: {shape: polyhedron}}, rig: {dt_scale: 0.5}}}
compare: [[polyhedron, trisphere]]
low_slip_max: 0.3
level: 0.95
output: {dir: ../../out/verdict-quick-polyhedra}
jobs: 2                    # two cases at a time, one thread each
threads: 1
