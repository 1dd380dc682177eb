# interlock diagnose plan for the quick examples (studies/diagnose/diagnose_quick.sh): the quick preset's
# tri-sphere wheel sweep (wheel_quick.yaml) as the baseline, measured slips 0, 0.3, 0.7 (one per
# mobility regime), fitted at 0 and 0.3, 0.7 held back. The five candidate extensions of
# studies/diagnose/diagnose.hpp with short ladders (measured on the 2 shared cores, 2 jobs: a tri-sphere
# case 3-4 min, a polyhedral one 14-27 min, the polyhedral bed of seed 2 60 min): the runs folder
# is shared by both examples, so every case runs once.
replicates: 2
replicate_by: bed-seed   # realisations on beds of seeds 1 and 2. By start-x (the wheel 0 and 1
                         # grain size on, one bed) the no-effect data came out "systematic"
                         # (chi2 34.8 on 6): neighbouring starts miss the ~3 mm sinkage scatter
                         # from patch to patch of this coarse bed.
candidate_replicates: 2  # each candidate level as many times (single runs misnamed the tiny study's data)
include_unsteady: true   # the quick drive (0.45 s) leaves i = 0.3 and 0.7 unsteady (Fz 11 % over
                         # the load; sinkage still rising): scored anyway, which the report notes
candidates:
  - name: polyhedral-grains
    set: {bed: {grain: {shape: polyhedron}}}   # at the bed's step, as every other case: the
                                               # full-step failure of the shape comparison was an
                                               # EPA error, since fixed (README, Shape comparison)
  - name: size-distribution
    set: {bed: {grain: {distribution: uniform, spread: 2}, bed: {layers: 1}}}  # d_max 18.9 mm: two per 60 mm layer
  - name: rolling-resistance
    levels: [{grain_contact: {rolling_friction: 0.2}}]
    parameters: 1          # one level tried, but its value is a modelling choice
  - name: cohesion
    levels: [{grain_contact: {cohesion_Jm3: 1.3e6}}]
    parameters: 1
  - name: refit
    levels: [{grain_contact: {friction: 0.55}}, {grain_contact: {friction: 1.1}}]
triaxial: {grains: 300, max_strain: 0.2, confining_kPa: 10}
runs_dir: runs
output: {dir: out}
jobs: 1
threads: 1
