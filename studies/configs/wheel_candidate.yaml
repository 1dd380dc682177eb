# interlock wheel studies/configs/wheel_candidate.yaml — the CANDIDATE study scale of
# docs/shape_question.md: every factor the quick convergence checks flagged moved one step. It is
# NOT a converged preset: whether it is converged is what converge_candidate.yaml measures. Each
# field not given here is the quick preset's (wheel_quick.yaml, bed_quick.yaml).
#   ~24,400 tri-spheres, ~52,000 steps a case: ~17 min of one core per tri-sphere case, ~4.5 h per
#   polyhedral one (projected from `interlock bench wheel`, 2026-12-18, docs/shape_question.md).
preset: quick
bed:
  preset: quick
  bed:
    name: candidate
    # The quick box x 1.5 in each direction. Its length leaves the fastest case (i = 0, r w =
    # 0.26 m/s) 0.69 - 0.18 (start) - 0.12 (margin) = 0.39 m of travel: 1.5 s, room for the
    # 0.9 s drive (a shorter bed would cut the drive short, rig.cpp).
    length_m: 0.69
    width_m: 0.33           # 85 mm from the wheel's side to each wall (30 mm in the quick box)
    depth_m: 0.09           # 2 layers of 45 mm: 4.5 grain sizes each
  grain:
    equivalent_diameter_m: 0.010   # 2 cleat heights (the quick bed's 14.9 mm is 3)
rig:
  drive_time_s: 0.9         # twice the quick drive: the quick sinkage was still moving at 0.45 s
output: {dir: ../../out/wheel-candidate}
