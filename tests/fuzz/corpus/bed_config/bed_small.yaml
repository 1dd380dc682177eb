preset: quick
bed: {name: seed, length_m: 0.07, width_m: 0.045, depth_m: 0.02, layers: 1, closed_loop: false, seed: 1}
grain: {shape: sphere, equivalent_diameter_m: 0.01}
