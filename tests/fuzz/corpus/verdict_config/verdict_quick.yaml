# interlock verdict studies/configs/verdict_quick.yaml — the shape question on the quick preset:
# the same wheel sweep on matched beds (the quick box, 2 layers, target packing 0.62 +- 0.01,
# volume-equivalent median diameter 14.9 mm, bed seeds 1, 2, 3) of spheres, tri-spheres,
# polyhedra and a broader size distribution of tri-spheres. The quick bed is coarse (grains 3x
# the cleat height) and short (0.45 s drive): this answers the question for this bed, not for the
# paper's.
base: base.yaml
slips: [0, 0.1, 0.3, 0.5, 0.7, 0.9]
realisations: 3            # bed seeds 1, 2, 3 per column (a column may say fewer)
columns:
  - {name: sphere, set: {bed: {grain: {shape: sphere}}}}
  - {name: trisphere}      # the quick preset itself (Johnson et al.'s grain)
  # polyhedra under the 70 GPa wheel need half the step (docs/studies.md); a case cost ~7 tri-sphere
  # cases in the verdict's run (docs/shape_question.md), so one realisation here: its SEs are its
  # windows' and miss the bed-to-bed scatter. (After 2026-12-20's contact speed-ups a polyhedral Ding
  # case cost ~3 tri-sphere ones: more realisations are now affordable.)
  - {name: polyhedron, set: {bed: {grain: {shape: polyhedron}}, rig: {dt_scale: 0.5}}, realisations: 1}
  # the paper's second recommendation: d uniform in [9.9, 19.9] mm about the same median. Its
  # largest grains need a layer of 2 x 19.9 mm, so this column settles the 60 mm bed as one layer
  # instead of two (the one thing besides the sizes that differs: a confound, stated as such)
  - {name: broad, set: {bed: {grain: {distribution: uniform, spread: 2}, bed: {layers: 1}}}, realisations: 2}
  # realisations the other way: three lanes of one bed three times as wide (0.66 m; each lane
  # 0.22 m, the quick box's width), at the two low slips the question is about. The outer lanes
  # have a wall 0.11 m from the wheel's mid-plane as the quick box has; the middle lane has soil
  # either side.
  - {name: trisphere-lanes, set: {bed: {bed: {width_m: 0.66}}}, lanes: [0.11, 0.33, 0.55], slips: [0.1, 0.3]}
compare: [[polyhedron, trisphere], [trisphere, sphere], [broad, trisphere], [trisphere-lanes, trisphere]]
low_slip_max: 0.3
level: 0.95
output: {dir: out}
jobs: 2                    # two cases at a time, one thread each
threads: 1
