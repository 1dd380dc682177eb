// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/io/measured.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "studies/config/yaml_check.hpp"

namespace interlock::studies {

using yamlcheck::ConfigError;

std::vector<double> MeasuredData::slips() const {
  std::vector<double> s;
  for (const auto& p : points) s.push_back(p.slip);
  return s;
}

const MeasuredPoint* MeasuredData::at(double slip) const {
  for (const auto& p : points)
    if (std::abs(p.slip - slip) < 1e-9) return &p;
  return nullptr;
}

namespace {
std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

/// A quantity's columns: the accepted header names with their factor to SI.
struct Quantity {
  std::string stem;  ///< "dp", "dp_sd", ...
  std::vector<std::pair<std::string, double>> units;
  bool required;
};
const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> q = {
      {"slip", {{"slip", 1.0}}, true},
      {"dp", {{"dp_N", 1.0}, {"dp_kN", 1e3}}, false},
      {"dp_sd", {{"dp_sd_N", 1.0}, {"dp_sd_kN", 1e3}}, false},
      {"sinkage", {{"sinkage_m", 1.0}, {"sinkage_mm", 1e-3}}, false},
      {"sinkage_sd", {{"sinkage_sd_m", 1.0}, {"sinkage_sd_mm", 1e-3}}, false},
      {"torque", {{"torque_Nm", 1.0}}, false},
      {"torque_sd", {{"torque_sd_Nm", 1.0}}, false},
  };
  return q;
}
std::string accepted(const Quantity& q) {
  std::string s;
  for (const auto& u : q.units) s += (s.empty() ? "" : " or ") + u.first;
  return s;
}
}  // namespace

MeasuredData readMeasured(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path + ": is a folder, not a measured data file (check the path)");
  std::ifstream f(path);
  if (!f) throw ConfigError(path + ": cannot open the measured data file (check the path)");
  MeasuredData d;
  d.path = path;
  std::string line;
  int ln = 0;
  std::vector<std::string> header;
  int header_line = 0;
  auto fail = [&](int at, const std::string& what) -> void {
    throw ConfigError(path + ": line " + std::to_string(at) + ": " + what);
  };
  // Column index and SI factor of each quantity (-1: absent).
  std::map<std::string, std::pair<int, double>> col;
  std::map<double, int> seen;  // slip -> line
  while (std::getline(f, line)) {
    ++ln;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      if (!header.empty()) continue;  // comments among the rows
      const std::string body = trim(t.substr(1));
      const auto c = body.find(':');
      if (c != std::string::npos && body.find(' ') > c) {
        const std::string k = trim(body.substr(0, c)), v = trim(body.substr(c + 1));
        if (!k.empty()) d.meta[k] = v;
      }
      continue;
    }
    if (header.empty()) {
      header = split(t);
      header_line = ln;
      for (size_t i = 0; i < header.size(); ++i) {
        bool known = false;
        for (const auto& q : quantities())
          for (const auto& u : q.units)
            if (header[i] == u.first) {
              if (col.count(q.stem))
                fail(ln, "columns '" + header[col[q.stem].first] + "' and '" + header[i] + "' are the same quantity; keep one");
              col[q.stem] = {static_cast<int>(i), u.second};
              known = true;
            }
        if (!known) {
          std::string hint;
          for (const auto& q : quantities())
            if (header[i] == q.stem || header[i].rfind(q.stem + "_", 0) == 0) hint = " (name it " + accepted(q) + ")";
          std::string all;
          for (const auto& q : quantities()) all += (all.empty() ? "" : ", ") + accepted(q);
          fail(ln, "column '" + header[i] + "' is not known or has no unit" +
                       (hint.empty() ? "; the columns are " + all : hint));
        }
      }
      for (const auto& q : quantities())
        if (q.required && !col.count(q.stem)) fail(ln, "column " + accepted(q) + " is missing from the header");
      const char* names[3][3] = {{"dp", "dp_N (or dp_kN)", "dp_sd_N"},
                                 {"sinkage", "sinkage_m (or sinkage_mm)", "sinkage_sd_m (or sinkage_sd_mm)"},
                                 {"torque", "torque_Nm", "torque_sd_Nm"}};
      for (const auto& q : names)
        if (col.count(q[0]) != col.count(std::string(q[0]) + "_sd"))
          fail(ln, std::string(q[0]) + " needs both its value column " + q[1] + " and its spread " + q[2] + " (or neither)");
      d.has_dp = col.count("dp") > 0, d.has_sinkage = col.count("sinkage") > 0, d.has_torque = col.count("torque") > 0;
      if (!d.has_dp && !d.has_sinkage && !d.has_torque)
        fail(ln, "no measured quantity: give at least one of dp_N, sinkage_m (or sinkage_mm), torque_Nm, each with "
                 "its spread column (dp_sd_N, sinkage_sd_m, torque_sd_Nm)");
      continue;
    }
    const auto cells = split(t);
    if (cells.size() != header.size())
      fail(ln, std::to_string(cells.size()) + " values for " + std::to_string(header.size()) + " columns (line " +
                   std::to_string(header_line) + "); give one value per column");
    auto get = [&](const std::string& stem) {
      const auto [i, k] = col.at(stem);
      const std::string& s = cells[i];
      std::size_t used = 0;
      double v = NAN;
      try {
        v = std::stod(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != s.size() || s.empty() || !std::isfinite(v))
        fail(ln, "column '" + header[i] + "': '" + s + "' is not a number");
      return v * k;
    };
    MeasuredPoint p;
    p.slip = get("slip");
    if (p.slip < -1 || p.slip > 1)
      fail(ln, "slip " + cells[col["slip"].first] + " is outside -1..1 (driving 0..1, braking -1..0)");
    if (seen.count(p.slip))
      fail(ln, "slip " + cells[col["slip"].first] + " is listed twice (also line " + std::to_string(seen[p.slip]) +
                   "); average repeats into one row and give their spread");
    seen[p.slip] = ln;
    if (d.has_dp) p.dp_N = get("dp"), p.dp_sd_N = get("dp_sd");
    if (d.has_sinkage) p.sinkage_m = get("sinkage"), p.sinkage_sd_m = get("sinkage_sd");
    if (d.has_torque) p.torque_Nm = get("torque"), p.torque_sd_Nm = get("torque_sd");
    for (const char* s : {"dp_sd", "sinkage_sd", "torque_sd"})
      if (col.count(s) && !(get(s) > 0))
        fail(ln, "column '" + header[col[s].first] +
                     "': a spread must be > 0 (the standard deviation of repeated runs; estimate it if unknown)");
    d.points.push_back(p);
  }
  if (header.empty())
    throw ConfigError(path + ": no header row (slip and any of dp_N,dp_sd_N / sinkage_m,sinkage_sd_m / torque_Nm,torque_sd_Nm)");
  if (d.points.empty()) throw ConfigError(path + ": no data rows after the header (line " + std::to_string(header_line) + ")");
  for (const char* k : {"wheel", "load_N", "soil", "source"})
    if (!d.meta.count(k) || d.meta[k].empty())
      throw ConfigError(path + ": metadata '" + k + "' is missing; add a header line '# " + k + ": ...' above the columns");
  {
    std::size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(d.meta["load_N"], &used);
    } catch (const std::exception&) {
    }
    if (used != d.meta["load_N"].size() || !(v > 0 && v < 1e6))
      throw ConfigError(path + ": metadata 'load_N': '" + d.meta["load_N"] + "' is not a load in N (a number > 0)");
    d.load_N = v;
  }
  if (d.meta.count("runs")) {
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(d.meta["runs"], &used);
    } catch (const std::exception&) {
    }
    if (used != d.meta["runs"].size() || v < 1 || v > 100000)
      throw ConfigError(path + ": metadata 'runs': '" + d.meta["runs"] +
                        "' is not a count of repeated runs (an integer >= 1); drop the line if each row is one run");
    d.runs = static_cast<int>(v);
  }
  // Units the header names but the values contradict (a sinkage column in metres holding
  // millimetres, DP in N holding kN): refused, naming the column and the likely unit.
  const int sink_col = d.has_sinkage ? col["sinkage"].first : -1;
  const bool sink_mm = d.has_sinkage && header[sink_col] == "sinkage_mm";
  double max_sink = 0;
  for (const auto& p : d.points) max_sink = std::max(max_sink, std::abs(p.sinkage_m));
  for (const auto& p : d.points) {
    const int at = seen[p.slip];
    if (d.has_sinkage && std::abs(p.sinkage_m) > 0.5)
      fail(at, "column '" + header[sink_col] + "': sinkage " + std::to_string(p.sinkage_m) +
                   " m is more than half a metre: the values look like millimetres; name the column sinkage_mm");
    if (d.has_dp && std::abs(p.dp_N) > 10 * d.load_N)
      fail(at, "column '" + header[col["dp"].first] + "': |DP| " + std::to_string(p.dp_N) + " N is over 10x the load " +
                   std::to_string(d.load_N) + " N: check the unit (dp_N or dp_kN) and the metadata load_N");
  }
  if (sink_mm && max_sink > 0 && max_sink < 1e-4)
    throw ConfigError(path + ": column 'sinkage_mm': every sinkage is below 0.1 mm (largest " +
                      std::to_string(max_sink * 1e3) + " mm): the values look like metres; name the column sinkage_m");
  // Rows in any order are accepted; they are used sorted by slip.
  std::sort(d.points.begin(), d.points.end(), [](auto& a, auto& b) { return a.slip < b.slip; });
  return d;
}

MeasuredData readMeasured(const std::string& path, const std::string& config, const std::string& field) {
  try {
    return readMeasured(path);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(e.what()) + " (measured data named in " + config + ", field '" + field + "')");
  }
}

std::string measuredCsv(const MeasuredData& d) {
  std::ostringstream os;
  os.precision(10);
  os << "# interlock measured wheel data v1\n";
  auto meta = d.meta;
  if (!meta.count("load_N")) {
    std::ostringstream l;
    l << d.load_N;
    meta["load_N"] = l.str();
  }
  for (const char* k : {"wheel", "load_N", "soil", "source"})
    if (meta.count(k)) os << "# " << k << ": " << meta[k] << "\n";
  for (const auto& [k, v] : meta)
    if (k != "wheel" && k != "load_N" && k != "soil" && k != "source") os << "# " << k << ": " << v << "\n";
  os << "slip" << (d.has_dp ? ",dp_N,dp_sd_N" : "") << (d.has_sinkage ? ",sinkage_m,sinkage_sd_m" : "")
     << (d.has_torque ? ",torque_Nm,torque_sd_Nm" : "") << "\n";
  for (const auto& p : d.points) {
    os << p.slip;
    if (d.has_dp) os << "," << p.dp_N << "," << p.dp_sd_N;
    if (d.has_sinkage) os << "," << p.sinkage_m << "," << p.sinkage_sd_m;
    if (d.has_torque) os << "," << p.torque_Nm << "," << p.torque_sd_Nm;
    os << "\n";
  }
  return os.str();
}

}  // namespace interlock::studies
