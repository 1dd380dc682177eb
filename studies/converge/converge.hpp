// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// `interlock converge CONV.yaml`: one factor at a time. Every level of every factor is a
/// variant of the base wheel config with that one factor changed; all run at the same slips, as
/// realisations on beds of seeds seed, seed+1, ...; each is compared with the base's realisations.
/// A factor is converged where no level moves DP or sinkage by more than
/// max(relative x |base value|, se_factor x SE of the change) at any slip.
///
///   base: wheel_quick.yaml        # or preset: quick
///   slips: [0.1, 0.3, 0.7]
///   realisations: 2               # bed seeds per variant (1: within-run SE only, flagged)
///   factors:                      # levels per factor (any subset, any order)
///     bed_length: [1.5]           # x the bed's length; the wheel starts where it did
///     bed_width: [1.5]            # x the bed's width
///     bed_depth: [1.5]            # x the bed's depth (same number of layers, each thicker)
///     grain_size: [0.67]          # x the grain size (volume-equivalent; same target packing)
///     time_step: [0.5]            # x the wheel run's time step
///     drive_time: [2]             # x the drive time; the bed lengthened by the extra travel
///     start_x: [0.05]             # + metres to the wheel's start; the bed lengthened as much
///   tolerance: {relative: 0.05, se: 2}
///   output: {dir: ../../out/converge}
///   jobs: 2
///   threads: 1
///
/// The cases run on the sweep's farm (`--jobs K` or `mpirun -n K`), resumable like a sweep
/// (finished cases are kept). Writes converge.csv, converge.json, converge.md in the output folder.
#include <string>
#include <vector>

#include "studies/stats/realisations.hpp"
#include "studies/sweep/sweep.hpp"

namespace interlock::studies {

/// What a factor level changes in the base wheel config (applied to its resolved values).
enum class ConvergeFactor { BedLength, BedWidth, BedDepth, GrainSize, TimeStep, DriveTime, StartX };
ConvergeFactor convergeFactorFromName(const std::string& name);  ///< throws std::invalid_argument
const char* convergeFactorName(ConvergeFactor f);
bool convergeFactorIsOffset(ConvergeFactor f);  ///< start_x adds metres; the rest multiply

struct ConvergeLevel {
  ConvergeFactor factor;
  double value;
  std::string name() const;  ///< a folder name, e.g. "bed_length-x1.5", "start_x+0.05"
};

struct ConvergeConfig {
  std::string source;
  BaseConfig base;
  std::vector<double> slips{0.1, 0.3, 0.7};
  int realisations = 2;
  std::vector<ConvergeLevel> levels;
  double relative = 0.05, se_factor = 2;
  std::string out_dir = "out/converge";
  int jobs = 1, threads = 0;
  bool report_only = false;  ///< run nothing: analyse the cases finished so far
};

ConvergeConfig loadConvergeConfig(const std::string& path);

/// The base's override that makes one level (over the base's resolved config `b`): the YAML
/// `set` to merge. `base_node` is edited where a key must go (a grain sized by circumscribed
/// radius is re-sized by equivalent diameter).
YAML::Node convergeSet(const ConvergeLevel& l, const WheelRunConfig& b, YAML::Node& base_node);

/// One quantity's change at one slip.
struct ConvergeCheck {
  double base = 0, level = 0;
  stats::Difference diff;
  double allowed = 0;  ///< max(relative x |base|, se_factor x SE)
  bool pass = false;
};
struct ConvergeRow {
  std::string level;  ///< "baseline" or a level's name
  double slip = 0;
  stats::Estimate dp, sinkage, torque;
  ConvergeCheck ddp, dsinkage;
  bool steady = true;  ///< every realisation steady
  int complete = 0;    ///< realisations finished
  double wall_s = 0, grains = 0;
};
struct ConvergeResult {
  std::vector<ConvergeRow> rows;
  struct Factor {
    std::string name;
    bool complete = true;  ///< every level's realisations finished at every slip
    bool pass = true;      ///< every finished level within the allowance at every slip
    bool converged() const { return complete && pass; }
  };
  std::vector<Factor> factors;
};

/// Pools, per slip, every variant's realisations (the realisation variance taken equal across
/// levels at a slip) and checks every level against the baseline.
ConvergeResult analyseConvergence(const ConvergeConfig& c, const std::vector<std::string>& variant_level,
                                  const std::vector<VariantResult>& res);

int runConverge(ConvergeConfig c, int jobs_override, int threads_override);

}  // namespace interlock::studies
