// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Wheel-run configs (YAML), validated field by field:
///
///   preset: quick                 # quick | paper: bed preset and rig defaults (optional)
///   bed:    {file: BED.ilbed}     # a prepared bed, or a bed config (as for `interlock bed`):
///           {preset: quick, bed: {...}, grain: {...}, material: {...}, run: {...}}
///   wheel:  {radius_m, width_m, cleats, cleat_height_m, cleat_thickness_m, segments,
///            tie_down_patch, tie_down_span_deg, tie_down_depth_m, stl, stl_scale}
///   rig:    {slips: [..], omegas_rad_s: [..], load_N, ramp_time_s, spinup_time_s, drive_time_s,
///            margin_m, start_x_m, lane_y_m (the wheel's mid-plane across the bed; 0: the middle), output_interval_s, vertical_damping_Ns_m, steady_fraction, dt_scale,
///            fz_tolerance, min_independent_samples}   # the last two: what counts as steady
///   contact: {wheel_friction, wheel_E_Pa, wheel_poisson, wheel_restitution, wheel_cohesion_Jm3}
///   grain_contact: {friction, rolling_friction, rolling_damping, cohesion_Jm3}   # for the run;
///           the bed keeps the parameters it was prepared with until the wheel is placed
///   output: {dir, checkpoint_every_s, vtk_snapshots}
///   threads: 2                    # per case
///   jobs: 1                       # cases at once (processes; the bed uses jobs x threads)
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bed/prepare.hpp"
#include "studies/config/yaml_check.hpp"
#include "wheel/rig.hpp"

namespace interlock::studies {

struct WheelRunConfig {
  std::string source = "preset";  ///< the config file, or "preset NAME"
  std::string preset = "quick";
  std::string bed_file;           ///< set: use this bed; else bed_spec is prepared (and cached)
  bed::BedSpec bed_spec;
  wheel::RigParams rig;           ///< template: slip and omega are set per case
  std::string stl_path;
  double stl_scale = 1;
  std::vector<double> slips;
  std::vector<double> omegas;
  std::string out_dir = "out/wheel";
  double checkpoint_every_s = 60;  ///< wall-clock seconds between checkpoints (0: off)
  int vtk_snapshots = 4;           ///< VTK snapshots per run (0: only the final state)
  int threads = 2;
  int jobs = 1;                    ///< cases run at once as processes (each with `threads`); the bed uses all
  long stop_after_steps = 0;       ///< > 0: checkpoint and stop after this many wheel steps (split long runs; tests)
  /// Not read from a file: when set, a running case asks it every 100 steps how many threads it
  /// may use now, given `threads` (a farm hands the cores of workers that ran out of cases to the
  /// cases still running). The results are the same bits at any thread count.
  std::function<int(int)> threads_now;
};

/// Thrown when a run stops early on purpose (stop_after_steps): not an error, exit code 3.
struct StoppedEarly : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Defaults of a preset (quick | paper).
WheelRunConfig presetWheel(const std::string& name);
/// Reads and validates a config; relative paths are relative to the config's folder.
WheelRunConfig loadWheelConfig(const std::string& path);
/// The same from a parsed node (a sweep's base config with a variant's overrides merged in);
/// `path` resolves relative paths, `r.file()` names the source in messages.
WheelRunConfig loadWheelConfig(const yamlcheck::Reader& r, const std::string& path);

}  // namespace interlock::studies
