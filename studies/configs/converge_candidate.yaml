# interlock converge studies/configs/converge_candidate.yaml — is the candidate study scale
# (wheel_candidate.yaml) converged? One factor at a time beyond it, 4 realisations per level (the
# quick run's 2 left allowances of 12-16 N on DP), tri-spheres, the three mobility regimes. A
# change passes when it moves DP and sinkage by less than max(5 %, 2 SE); a `study` preset is
# the candidate once every factor passes. Projected: ~17 min of a core per baseline case, so the
# baseline's 12 cases ~3.4 core-h and the 7 factor levels ~60 core-h more (grain_size alone ~30).
base: wheel_candidate.yaml
slips: [0.1, 0.3, 0.7]
realisations: 4
factors:
  bed_length: [1.5]
  bed_width: [1.5]
  bed_depth: [1.5]
  grain_size: [0.7]        # 7 mm: 1.4 cleat heights, ~2.9x the grains
  time_step: [0.5]
  drive_time: [1.5]        # 1.35 s; the bed lengthened by the fastest case's extra travel
  start_x: [0.1]
tolerance: {relative: 0.05, se: 2}
output: {dir: ../../out/converge-candidate}
jobs: 2
threads: 1
