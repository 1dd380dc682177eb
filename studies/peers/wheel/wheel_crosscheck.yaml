# interlock side of the LIGGGHTS cross-check: the quick rig on the sphere bed (run_crosscheck.sh
# prepares it with bed_spheres.yaml), one slip. The exporter reads this same file.
preset: quick
bed: {file: ../../../out/peer-wheel/bed/bed.ilbed}
wheel: {radius_m: 0.13, width_m: 0.16, cleats: 31, cleat_height_m: 0.005, cleat_thickness_m: 0.003,
        segments: 144, tie_down_patch: false}
rig:
  slips: [0.3]
  omegas_rad_s: [2.0]
  load_N: 110
  ramp_time_s: 0.08
  spinup_time_s: 0.04
  drive_time_s: 0.45
  margin_m: 0.12
  start_x_m: 0.18
  output_interval_s: 0.005
  vertical_damping_Ns_m: 1000
  damping_window_s: 0.05
  steady_fraction: 0.5
contact: {wheel_friction: 0.8, wheel_E_Pa: 7.0e10, wheel_poisson: 0.33, wheel_restitution: 0.5}
output: {dir: ../../../out/peer-wheel/interlock, checkpoint_every_s: 0, vtk_snapshots: 0}
threads: 2
