# interlock sweep studies/configs/sweep_shapes.yaml — the shape comparison: the quick preset's
# slip sweep on matched beds of spheres, tri-spheres and polyhedra. Matched: the same box,
# layers, seed and volume-equivalent grain size (14.9 mm, the quick tri-sphere's), each bed
# brought to the same target packing (0.62 +- 0.01) by the closed loop; then the same wheel,
# load and run friction. One table and one plot: out/sweep-shapes/report.md.
base: base.yaml
variants:
  - {name: sphere, set: {bed: {grain: {shape: sphere}}}}
  - {name: trisphere, set: {bed: {grain: {shape: trisphere}}}}
  # polyhedra under the 70 GPa wheel need half the bed's step (at 1.0 a grain overlapped 0.54 d at i = 0.1)
  - {name: polyhedron, set: {bed: {grain: {shape: polyhedron}}, rig: {dt_scale: 0.5, slips: [0, 0.3, 0.7, 0.1, 0.5, 0.9, 0.99]}}}
output: {dir: ../../out/sweep-shapes}
jobs: 2        # two cases at a time on 2 cores, one thread each
threads: 1
