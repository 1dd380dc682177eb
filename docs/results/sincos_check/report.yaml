# interlock verdict report.yaml --report: the two columns' cases, each run by its own build on the
# same beds (same specs and seeds, so the same bed folders), compared slip by slip.
base: ../../../studies/configs/wheel_quick.yaml
slips: [0, 0.1, 0.3, 0.7]
realisations: 6
columns:
  - {name: libm}
  - {name: poly}
compare: [[poly, libm]]
low_slip_max: 0.3
level: 0.95
output: {dir: ../../../out/sincos-check}
jobs: 2
threads: 1
