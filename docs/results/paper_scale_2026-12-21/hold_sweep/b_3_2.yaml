preset: quick
bed: {name: hold, length_m: 0.08, width_m: 0.08, depth_m: 0.075, layers: 3, target_packing: 0.60, tolerance: 0.012, max_trials: 5, seed: 2}
grain: {shape: sphere, equivalent_diameter_m: 0.008}
run: {max_settle_time_s: 0.6, freeze_depth_d: 3}
