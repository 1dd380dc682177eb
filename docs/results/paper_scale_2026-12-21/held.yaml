preset: paper
bed: {name: paper-column-held, length_m: 0.1, width_m: 0.1}
run: {freeze_depth_d: 5}
