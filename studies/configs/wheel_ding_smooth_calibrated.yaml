# interlock wheel studies/configs/wheel_ding_smooth_calibrated.yaml — wheel_ding_smooth.yaml at its
# calibrated grain friction: 0.30, the minimum of calibrate_ding_smooth.yaml's grid (0.1-0.8 at
# packing 0.62, fitted at i <= 0.2; docs/shape_question.md, "Against lab data"). The baseline of
# diagnose_ding_smooth.yaml: what a user would diagnose after fitting the model the usual way.
preset: quick
bed: {preset: quick, bed: {target_packing: 0.62}}
wheel: {radius_m: 0.15735, width_m: 0.165, cleats: 0}   # 27.5 mm from each side wall of the 0.22 m box
rig:
  slips: [0, 0.1, 0.2, 0.3, 0.4, 0.6]
  load_N: 80
grain_contact: {friction: 0.3}
output: {dir: ../../out/wheel-ding-smooth-calibrated}
