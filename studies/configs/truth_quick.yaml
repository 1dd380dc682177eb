# interlock sweep studies/configs/truth_quick.yaml — "measured" data for the quick diagnosis
# examples (studies/diagnose/diagnose_quick.sh), from two models on the quick preset's soil:
#  - angular: polyhedral grains (the shape comparison's polyhedron bed: same box, seed,
#    volume-equivalent size and target packing 0.62), run at the bed's step;
#  - none: the baseline's own model (tri-spheres).
# Both start the wheel two grain sizes further on than the diagnosis's runs (another run on the
# same soil, as a lab repeats a test in the same bin): a candidate that is the truth's model
# then still meets another realisation of it, never the very run that made the data.
# The diagnosis is given only the CSV; its candidates run on its own folder's beds and steps.
base: wheel_quick.yaml
slips: [0, 0.3, 0.7]
variants:
  - {name: angular, set: {bed: {grain: {shape: polyhedron}}, rig: {start_x_m: 0.2098}}}
  - {name: none, set: {rig: {start_x_m: 0.2098}}}
output: {dir: ../../out/truth-quick}
jobs: 1
threads: 1
