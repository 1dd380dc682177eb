preset: paper
bed: {name: paper-layer1, layers: 1, depth_m: 0.0314285714, closed_loop: false}
