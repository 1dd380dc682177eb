# Run by the build named in README.md beside this file: the libm column alone (see report.yaml).
base: ../../../studies/configs/wheel_quick.yaml
slips: [0, 0.1, 0.3, 0.7]
realisations: 6
columns:
  - {name: libm}
  # verdict wants two columns: one case of the same soil, not in the report
  - {name: libm-extra, realisations: 1, slips: [0.7]}
low_slip_max: 0.3
level: 0.95
output: {dir: ../../../out/sincos-check}
jobs: 2
threads: 1
