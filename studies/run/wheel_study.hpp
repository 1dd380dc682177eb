// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// interlock wheel: one run or a sweep of wheel runs on one bed, with outputs per run
/// (series.csv, summary.json, VTK snapshots, timeseries.png, contacts.csv, fig8.png) and per
/// sweep (sweep.csv, sweep.json in the `interlock table` format, sweep.png, a printed table).
#include <memory>
#include <string>
#include <vector>

#include "studies/config/wheel_config.hpp"
#include "wheel/rig.hpp"

namespace interlock::studies {

struct CaseResult {
  double slip, omega_rad_s;
  wheel::Summary summary;
  double wall_s = 0, peak_rss_mb = 0;
  double cpu_s = 0;  ///< CPU seconds of its process over this run of the case, all threads (0: not measured)
  long steps = 0;
  int grains = 0;
  int threads_max = 0;  ///< the most threads it ran on (more than configured: given by the farm)
  std::string dir;
  bool reused = false;  ///< finished earlier (summary.json found) and skipped
};

/// Loads the bed file, or prepares the bed spec once and caches it as <out>/bed.ilbed (reused
/// when its stored spec equals this one). Returns the bed path.
std::string ensureBed(const WheelRunConfig& c, bool resume = false);
/// Where ensureBed puts (or finds) the bed: the config's bed file, else OUT/bed.ilbed.
std::string bedPath(const WheelRunConfig& c);
/// A rig for `p` on the bed file: the bed's box and grain size (for the sinkage band) from its
/// metadata; slip and omega as set in `p`.
std::unique_ptr<wheel::Rig> rigOnBed(const std::string& bed_path, wheel::RigParams p, int threads);

/// Runs one case into `dir` (resuming from dir/checkpoint.ilck when resume is set).
CaseResult runWheelCase(const WheelRunConfig& c, const std::string& bed_path, double slip, double omega,
                        const std::string& dir, bool resume, const std::string& label);

/// All slips x omegas of the config; writes the sweep outputs; returns 0.
int runWheelSweep(const WheelRunConfig& c, bool resume);
/// The cases of a wheel sweep (omegas x slips, in that order), their folders and labels.
struct WheelCaseSpec {
  double slip = 0, omega = 0;
  std::string dir, label;
};
std::vector<WheelCaseSpec> wheelCases(const WheelRunConfig& c);
/// A case counts as finished when it has a summary and no checkpoint.
bool caseFinished(const std::string& dir);
/// The sweep's table, plots and rate check from its case results (in wheelCases order).
int writeWheelSweep(const WheelRunConfig& c, const std::vector<CaseResult>& res, const std::string& bed_path,
                    double wall_s);

/// Convergence checks at one slip: the baseline, then bed length, width and depth x1.5 (each a
/// new bed of the same spec otherwise) and the time step x0.5, each varied once; writes
/// convergence.csv and convergence.md with the change in DP and sinkage and its standard error.
int runWheelConvergence(const WheelRunConfig& c, double slip);

/// summary.json of a finished case back into a CaseResult.
CaseResult readCaseSummary(const std::string& dir);
/// A case's folder name under its sweep or variant folder.
std::string caseFolder(double slip, double omega);

/// summary.json text of a case.
std::string caseJson(const CaseResult& r, const WheelRunConfig& c);

}  // namespace interlock::studies
