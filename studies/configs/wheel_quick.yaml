# interlock wheel studies/configs/wheel_quick.yaml — the quick preset's slip sweep, written out.
preset: quick
bed: {preset: quick}      # or {file: out/bed/bed.ilbed} for a prepared bed
wheel:
  radius_m: 0.13          # rim radius (slip and the torque lever use it)
  width_m: 0.16
  cleats: 31
  cleat_height_m: 0.005
  cleat_thickness_m: 0.003
  segments: 144
  tie_down_patch: false
  # stl: my_wheel.stl     # any wheel: centred, axle along y, metres (stl_scale: 1e-3 for mm)
rig:
  slips: [0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99]   # braking: -1 < i < 0
  omegas_rad_s: [2.0]     # Johnson et al.'s DEM rate; [1.0, 2.0] is their Fig. 4 rate check
  load_N: 110
  ramp_time_s: 0.08
  spinup_time_s: 0.04
  drive_time_s: 0.45      # cut short if the wheel reaches the end of the bed
  margin_m: 0.12          # the wheel centre stops this far from the far wall
  start_x_m: 0.18         # and starts here (room behind for the soil high slip pushes back)
  output_interval_s: 0.005
  vertical_damping_Ns_m: 1000   # on the bounce only (v_z less its running mean)
  damping_window_s: 0.05
  steady_fraction: 0.5    # average over the last half of the drive
  dt_scale: 1.0           # time step = this x the bed's (0.5 if a stiff wheel crushes angular grains)
  fz_tolerance: 0.03      # steady only if Fz averages the load within 3 %
  min_independent_samples: 4   # ... and the window holds >= 4 independent samples (n / tau)
contact: {wheel_friction: 0.8, wheel_E_Pa: 7.0e10, wheel_poisson: 0.33, wheel_restitution: 0.5}
output: {dir: ../../out/wheel-quick, checkpoint_every_s: 60, vtk_snapshots: 4}   # relative to this file
threads: 1      # per case
jobs: 2         # cases at once, as processes (the bed uses jobs x threads)
