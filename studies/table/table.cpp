// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/table/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bed/bedfile.hpp"
#include "shapes/util/files.hpp"
#include "studies/config/soil_file.hpp"
#include "studies/config/yaml_check.hpp"

namespace interlock::studies {

namespace fs = std::filesystem;
using yamlcheck::ConfigError;
using yamlcheck::Reader;

namespace {
std::string relativeTo(const std::string& config, const std::string& p) {
  const fs::path q(p);
  return q.is_absolute() ? p : (fs::path(config).parent_path() / q).string();
}
}  // namespace

TableConfig loadTableConfig(const std::string& path) {
  const Reader r = Reader::load(path);
  r.onlyKeys({"wheel", "source", "soil", "loads_N", "slips", "dem_results", "output"});
  TableConfig c;
  const Reader w = r.child("wheel");
  w.onlyKeys({"radius_m", "width_m", "cleat_height_m", "cleat_radius_factor", "shear_displacement"});
  c.wheel.radius_m = w.number("radius_m", 1e-3, 10, "m");
  c.wheel.width_m = w.number("width_m", 1e-3, 10, "m");
  c.wheel.cleat_height_m = w.number("cleat_height_m", 0, 1, "m", 0.0);
  c.wheel.cleat_radius_factor = w.number("cleat_radius_factor", 0, 1, "(fraction of the cleat height)", 0.0);
  const std::string jm = w.text("shear_displacement", "kinematic");
  if (jm != "kinematic" && jm != "linear")
    w.fail("shear_displacement", "'" + jm + "': use 'kinematic' (Wong-Reece) or 'linear' (j = r i (th1 - th))");
  c.wheel.linear_shear_displacement = jm == "linear";
  c.source = r.text("source");
  c.slips = r.numbers("slips", -1, 1, "(slip, -1..1)");
  {
    auto s = c.slips;
    std::sort(s.begin(), s.end());
    if (std::adjacent_find(s.begin(), s.end()) != s.end()) r.fail("slips", "a slip is listed twice");
  }
  if (c.source == "wong-reece") {
    c.soil_file = relativeTo(path, r.text("soil"));
    try {
      c.soil = terra::loadSoil(c.soil_file);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string(e.what()) + " (soil file named in " + path + ")");
    }
    c.loads_N = r.numbers("loads_N", 1e-3, 1e6, "N");
  } else if (c.source == "dem") {
    if (!r.has("dem_results") || !r.node()["dem_results"].IsSequence())
      r.fail("dem_results", "give a list of DEM run summary files (JSON with slip, dp_N, sinkage_m, torque_Nm)");
    const YAML::Node& ds = r.node()["dem_results"];
    for (std::size_t k = 0; k < ds.size(); ++k) {
      if (!ds[k].IsScalar()) r.fail("dem_results[" + std::to_string(k) + "]", "expected a file name (a run's summary.json)");
      c.dem_results.push_back(relativeTo(path, ds[k].Scalar()));
    }
  } else {
    r.fail("source", "'" + c.source + "' is not a source; use 'wong-reece' or 'dem'");
  }
  const Reader o = r.child("output");
  o.onlyKeys({"csv", "json"});
  c.csv_path = relativeTo(path, o.text("csv"));
  c.json_path = relativeTo(path, o.text("json"));
  return c;
}

std::vector<TableRow> buildTable(const TableConfig& c) {
  std::vector<TableRow> rows;
  if (c.source == "wong-reece") {
    for (double load : c.loads_N)
      for (double i : c.slips) {
        const auto res = terra::wongReece(c.wheel, c.soil, i, load);
        rows.push_back({load, i, res.drawbar_pull_N, res.sinkage_m, res.torque_Nm, 0, 0, res.converged});
      }
    return rows;
  }
  for (const auto& f : c.dem_results) {
    std::ifstream in(f);
    if (!in) throw ConfigError(f + ": cannot open the DEM summary (listed under dem_results)");
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(f + ": not valid JSON (" + std::string(e.what()) + ")");
    }
    auto num = [&](const char* k, bool required) {
      if (!j.contains(k)) {
        if (required) throw ConfigError(f + ": field '" + k + "' missing from the DEM summary");
        return 0.0;
      }
      if (!j[k].is_number()) throw ConfigError(f + ": field '" + k + "' must be a number");
      return j[k].get<double>();
    };
    TableRow t;
    t.slip = num("slip", true);
    if (t.slip < -1 || t.slip > 1) throw ConfigError(f + ": field 'slip' outside -1..1");
    t.dp_N = num("dp_N", true);
    t.sinkage_m = num("sinkage_m", true);
    t.torque_Nm = num("torque_Nm", true);
    t.load_N = num("load_N", false);
    t.dp_se_N = num("dp_se_N", false);
    t.sinkage_se_m = num("sinkage_se_m", false);
    t.valid = j.value("steady", true);
    rows.push_back(t);
  }
  std::sort(rows.begin(), rows.end(), [](const TableRow& a, const TableRow& b) {
    return a.load_N != b.load_N ? a.load_N < b.load_N : a.slip < b.slip;
  });
  return rows;
}

std::vector<std::string> slipResponseWarnings(const TableConfig& c) {
  std::vector<std::string> out;
  if (c.source != "wong-reece") return out;
  for (double load : c.loads_N) {
    const terra::SlipResponse r = terra::drivingSlipResponse(c.wheel, c.soil, load);
    if (!(r.dp_drop_N > 0.01 * std::abs(r.dp_max_N))) continue;
    char buf[640];
    std::snprintf(buf, sizeof buf,
                  "warning: %s, load %g N: DP peaks at i = %.2f (%.1f N) and then falls by %.1f N "
                  "as slip rises to 0.99; measured DP rises with slip and levels off. At zero slip "
                  "the rim has already slid j0 = %.2f mm = %.1f K, mobilising %.0f %% of the shear "
                  "strength, so thrust cannot grow while theta_m's c2 term deepens the sinkage. "
                  "Check shear_deformation_modulus_m and theta_m.c2 (wheel/soils/README.md)",
                  c.soil_file.c_str(), load, r.slip_at_max, r.dp_max_N, r.dp_drop_N, 1e3 * r.j0_m,
                  r.j0_over_K, 100 * (1 - std::exp(-r.j0_over_K)));
    out.emplace_back(buf);
  }
  return out;
}

void writeTable(const TableConfig& c, const std::vector<TableRow>& rows) {
  std::ostringstream csv;
  csv << std::setprecision(10);
  csv << "# interlock wheel performance table; source " << c.source;
  if (c.source == "wong-reece") csv << "; soil " << c.soil.name << " (" << c.soil_file << ")";
  csv << "\n# wheel radius_m " << c.wheel.radius_m << " width_m " << c.wheel.width_m
      << "; DP > 0 pulls forward; sinkage below the undisturbed surface; slip: driving 1-v/(r w), braking r w/v-1\n";
  csv << "load_N,slip,dp_N,dp_se_N,sinkage_m,sinkage_se_m,torque_Nm,valid\n";
  nlohmann::json j;
  j["source"] = c.source;
  j["wheel"] = {{"radius_m", c.wheel.radius_m}, {"width_m", c.wheel.width_m},
                {"cleat_height_m", c.wheel.cleat_height_m},
                {"effective_radius_m", c.wheel.effectiveRadius()}};
  if (c.source == "wong-reece")
    j["soil"] = {{"name", c.soil.name}, {"file", c.soil_file}, {"provenance", c.soil.provenance},
                 {"caveats", c.soil.caveats}};
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows) {
    csv << r.load_N << "," << r.slip << "," << r.dp_N << "," << r.dp_se_N << "," << r.sinkage_m
        << "," << r.sinkage_se_m << "," << r.torque_Nm << "," << (r.valid ? 1 : 0) << "\n";
    j["rows"].push_back({{"load_N", r.load_N}, {"slip", r.slip}, {"dp_N", r.dp_N},
                         {"dp_se_N", r.dp_se_N}, {"sinkage_m", r.sinkage_m},
                         {"sinkage_se_m", r.sinkage_se_m}, {"torque_Nm", r.torque_Nm},
                         {"valid", r.valid}});
  }
  util::writeFileAtomicMakingFolders(c.csv_path, csv.str());
  util::writeFileAtomicMakingFolders(c.json_path, j.dump(1) + "\n");
}

}  // namespace interlock::studies
