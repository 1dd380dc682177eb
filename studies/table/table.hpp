// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// `interlock table CONFIG.yaml`: a wheel performance table (DP, sinkage, torque versus slip and
/// load) as CSV and JSON, the form a traverse planner consumes; from the classical Wong-Reece
/// model or from DEM sweep summaries.
#include <string>
#include <vector>

#include "wheel/wong_reece.hpp"

namespace interlock::studies {

struct TableRow {
  double load_N = 0, slip = 0, dp_N = 0, sinkage_m = 0, torque_Nm = 0;
  double dp_se_N = 0, sinkage_se_m = 0;  ///< DEM: standard errors; model: 0
  bool valid = true;                     ///< model converged / DEM reached steady state
};

struct TableConfig {
  std::string source;  ///< "wong-reece" or "dem"
  terra::WheelParams wheel;
  terra::SoilParams soil;
  std::string soil_file;
  std::vector<double> loads_N, slips;
  std::vector<std::string> dem_results;
  std::string csv_path, json_path;
};

/// Reads and validates the config (paths in it are relative to the config file).
TableConfig loadTableConfig(const std::string& path);
std::vector<TableRow> buildTable(const TableConfig& cfg);
/// Writes CSV and JSON through temporary files, so a failed run leaves earlier output intact.
void writeTable(const TableConfig& cfg, const std::vector<TableRow>& rows);
/// For a Wong-Reece table: one warning per load whose DP falls by more than 1 % of its peak as
/// driving slip rises (the literature's curves rise and level off), naming the soil and the
/// cause when the shear is already mobilised at zero slip; empty when none.
std::vector<std::string> slipResponseWarnings(const TableConfig& cfg);

}  // namespace interlock::studies
