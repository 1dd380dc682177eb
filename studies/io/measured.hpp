// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Measured single-wheel data (lab or synthetic): the CSV interlock compares a simulation with.
///
///   # interlock measured wheel data v1
///   # wheel: MER wheel, r 0.13 m, w 0.16 m, 31 cleats of 5 mm      (required, free text)
///   # load_N: 110                                                   (required, N > 0)
///   # soil: Mojave Mars simulant, 1.6 g/cm^3                        (required, free text)
///   # source: Johnson et al. 2015 Fig. 5, lab                       (required, free text)
///   # runs: 3                                                       (optional: each row is the mean
///                                                                    of this many repeated runs)
///   # any_other_key: value                                          (kept, not interpreted)
///   slip,dp_N,dp_sd_N,sinkage_mm,sinkage_sd_mm,torque_Nm,torque_sd_Nm
///   0.0,12.1,2.0,9.5,1.1,2.3,0.3
///
/// Columns in any order; each quantity names its unit in its header: drawbar pull dp_N | dp_kN,
/// sinkage sinkage_m | sinkage_mm, torque torque_Nm, and each its spread (_sd_: the standard
/// deviation of repeated runs, > 0, same unit choices). Any subset of the three quantities (at
/// least one, each with its spread): a DP-only or a sinkage-only data set is scored on what it
/// has. Slip in -1..1 (braking < 0),
/// each slip once (average repeats into one row and give their spread). Values are stored in SI.
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace interlock::studies {

struct MeasuredPoint {
  double slip = 0;
  double dp_N = 0, dp_sd_N = 0;            ///< when MeasuredData::has_dp
  double sinkage_m = 0, sinkage_sd_m = 0;  ///< when MeasuredData::has_sinkage
  double torque_Nm = 0, torque_sd_Nm = 0;  ///< when MeasuredData::has_torque
};

struct MeasuredData {
  std::string path;
  std::map<std::string, std::string> meta;  ///< header keys (wheel, load_N, soil, source, ...)
  double load_N = 0;
  int runs = 1;  ///< repeated runs behind each row: its mean's uncertainty is the spread / sqrt(runs)
  bool has_dp = true, has_sinkage = true, has_torque = false;
  std::vector<MeasuredPoint> points;  ///< sorted by slip
  std::vector<double> slips() const;
  const MeasuredPoint* at(double slip) const;  ///< the point at this slip (within 1e-9), or null
  /// Standard error of a row's value from its spread (sd of the repeated runs): sd / sqrt(runs).
  double se(double sd) const { return sd / std::sqrt(static_cast<double>(runs)); }
};

/// Reads and validates; every error names the file, the line or column and the fix
/// (std::runtime_error subclass yamlcheck::ConfigError).
MeasuredData readMeasured(const std::string& path);
/// The same for a file a config names: its errors also name the config and the field, so the
/// user sees which config pointed at the bad file.
MeasuredData readMeasured(const std::string& path, const std::string& config, const std::string& field);

/// The CSV text of `d` (round-trips through readMeasured; SI columns).
std::string measuredCsv(const MeasuredData& d);

}  // namespace interlock::studies
