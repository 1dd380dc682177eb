# interlock diagnose plan for Ding et al. (2011)'s smooth wheel (studies/data/ding2011_smooth.csv)
# against the calibrated tri-sphere model (wheel_ding_smooth_calibrated.yaml, friction 0.30):
#   interlock diagnose studies/data/ding2011_smooth.csv \
#     --baseline studies/configs/wheel_ding_smooth_calibrated.yaml --plan studies/configs/diagnose_ding_smooth.yaml
# The calibration leaves DP 15-16 N under the lab at i = 0.1-0.2 with the sinkage matched. This asks
# whether a contact-law extension explains that, with the tri-sphere candidates only:
#  - rolling resistance and cohesion, at the levels the default plan derives for this baseline
#    (mu_r 0.1 / 0.3; cohesion 0.004 / 0.016 of the grains' E = 1.3e8 Pa);
#  - no refit: the calibration already scanned friction 0.1-0.8, and 0.3 is its minimum;
#  - no polyhedral-grains or size-distribution candidate here: each needs new beds (a polyhedral
#    bed took 24 min, its cases 6-7 CPU min each), and the shape calibrations beside this one
#    already answer the shape question for this wheel (docs/shape_question.md).
# The lab data have no stated spread; the file assumes DP 2 N, sinkage 1 mm, torque 0.3 N m.
fit_slips: [0, 0.1, 0.2]
replicates: 2            # bed seeds 1 and 2
replicate_by: bed-seed
candidate_replicates: 2
include_unsteady: true   # the quick drive leaves the Ding cases unsteady (calibration tables)
candidates:
  - name: rolling-resistance
    levels: [{grain_contact: {rolling_friction: 0.1}}, {grain_contact: {rolling_friction: 0.3}}]
  - name: cohesion
    levels: [{grain_contact: {cohesion_Jm3: 5.2e5}}, {grain_contact: {cohesion_Jm3: 2.08e6}}]
triaxial: false
runs_dir: ../../out/diagnose-ding-smooth-runs
output: {dir: ../../out/diagnose-ding-smooth}
jobs: 2
threads: 1
