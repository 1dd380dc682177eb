preset: paper
bed: {file: out/paper-tiled/bed.ilbed}
rig: {slips: [0.3], ramp_time_s: 0.02, spinup_time_s: 0.02}
output: {checkpoint_every_s: 0, vtk_snapshots: 0}
threads: 2
