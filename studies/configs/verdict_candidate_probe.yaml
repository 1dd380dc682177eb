# interlock verdict studies/configs/verdict_candidate_probe.yaml — the candidate study scale
# (wheel_candidate.yaml) measured rather than projected: one realisation (bed seed 1) of the
# tri-sphere and polyhedron columns of verdict_candidate.yaml at one low slip, i = 0.1. It is the
# largest case of the two shapes that fits a 2-core session: it measures what a bed and a case
# cost at that scale (core-hours, us per grain-step), not a verdict (one realisation has no
# spread between beds; its SE is the run's own window SE). docs/shape_question.md reports it.
base: wheel_candidate.yaml
slips: [0.1]
realisations: 1
columns:
  - {name: trisphere}
  - {name: polyhedron, set: {bed: {grain: {shape: polyhedron}}, rig: {dt_scale: 0.5}}}   # as in verdict_candidate.yaml
compare: [[polyhedron, trisphere]]
low_slip_max: 0.3
level: 0.95
output: {dir: ../../out/verdict-candidate-probe}
jobs: 2                    # the two beds at once, then the two cases, one thread each
threads: 1
