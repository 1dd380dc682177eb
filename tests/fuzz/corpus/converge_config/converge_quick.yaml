# interlock converge studies/configs/converge_quick.yaml — is the quick preset converged? One
# factor at a time, each level two realisations (bed seeds 1 and 2), at the slips of the three
# mobility regimes. A change passes when it moves DP and sinkage by less than max(5 %, 2 SE).
base: base.yaml
slips: [0.1, 0.3, 0.7]
realisations: 2          # bed seeds per variant; 1 misses the bed-to-bed scatter (its SEs too small)
factors:
  bed_length: [1.5]      # x 0.46 m; the wheel starts where it did, the far end moves
  bed_width: [1.5]       # x 0.22 m (the wheel is 0.16 m wide: 30 mm to each wall)
  bed_depth: [1.5]       # x 0.06 m, the same 2 layers each 1.5x thicker
  grain_size: [0.67]     # x 14.9 mm volume-equivalent diameter (10 mm: 2 cleat heights; 3.3x the grains)
  time_step: [0.5]       # x the wheel run's step
  drive_time: [2]        # x 0.45 s; the bed lengthened by the fastest case's extra travel
  start_x: [0.05]        # + 50 mm from the back wall; the bed lengthened as much
  # (all seven ran on the 2 cores in the two 2026-12-20 sessions, docs/shape_question.md;
  # finished cases are kept, so a rerun only reports. The grain_size beds of 7,236 grains took
  # 19 min each at 1 thread, its cases ~14 min, two at a time.)
tolerance: {relative: 0.05, se: 2}
output: {dir: out}
jobs: 2                  # two cases at a time, one thread each
threads: 1
