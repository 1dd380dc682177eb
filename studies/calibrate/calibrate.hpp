// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// `interlock calibrate CALIB.yaml`: a grid over bed packing density x inter-particle friction
/// (Johnson et al. searched 0.58-0.62 x 0.3-0.8) scored against measured data at the fit slips
/// (they used i <= 0.5), then the best fit run at the remaining measured slips as a prediction.
///
///   base: wheel_quick.yaml        # or preset: quick
///   measured: data.csv            # studies/io/measured.hpp format
///   fit_slips: [0, 0.1, 0.3]      # default: the measured slips <= 0.5
///   packings: [0.58, 0.60, 0.62]  # bed target packing (a bed per packing, shared by frictions)
///   frictions: [0.3, 0.55, 0.8]   # grain-grain friction during the wheel run
///   predict: true                 # run the best fit at the other measured slips
///   include_unsteady: false       # true: fit unsteady cases too (by default a fit slip counts
///                                 # only where every grid point's case is steady, so that every
///                                 # grid point is scored on the same slips)
///   output: {dir: ../../out/calibrate}
///   jobs: 2
///   threads: 1
///
/// Misfit chi2 = sum over fit slips of squared DP and sinkage residuals over (measured spread^2 +
/// simulation SE^2). Uncertainty of the best fit: the grid points within delta chi2 = 2.30 of the
/// minimum (the 68 % region for two parameters), reported as ranges; a range at the grid's edge
/// says the grid should be widened. Outputs: calibration.csv/json, heatmap.png, fit.png,
/// calibration.md; cases under <dir>/<variant>/ as for `interlock sweep` (resumable).
#include <string>
#include <vector>

#include "studies/sweep/sweep.hpp"

namespace interlock::studies {

struct CalibrationConfig {
  std::string source;
  BaseConfig base;
  std::string measured_path;
  std::vector<double> fit_slips, packings, frictions;
  bool predict = true;
  bool include_unsteady = false;
  std::string out_dir = "out/calibrate";
  int jobs = 1, threads = 0;
};

struct GridPoint {
  double packing, friction;
  std::string variant;
  Misfit fit;
  bool complete = false;
};

struct CalibrationResult {
  std::vector<GridPoint> grid;
  int best = -1;
  double packing_lo = 0, packing_hi = 0, friction_lo = 0, friction_hi = 0;  ///< delta chi2 <= 2.30
  bool at_edge = false;
  Misfit prediction;  ///< the best fit at the held-out slips (empty when predict is off or none are left)
  std::vector<double> scored_slips, unsteady_slips;  ///< fit slips scored / left out as not steady somewhere
};

CalibrationConfig loadCalibrationConfig(const std::string& path);
/// Grid variant name of (packing, friction): "p0.600_mu0.55".
std::string gridName(double packing, double friction);
/// The best point and its delta-chi2 region from scored grid points (pure; tested directly).
void pickBest(CalibrationResult& r);
int runCalibration(CalibrationConfig c, int jobs_override, int threads_override);

}  // namespace interlock::studies
