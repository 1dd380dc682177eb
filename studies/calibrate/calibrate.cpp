// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/calibrate/calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "bed/bedfile.hpp"
#include "bed/presets.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "studies/plots/run_plot.hpp"
#include "studies/run/bed_study.hpp"
#include "studies/table/table.hpp"

namespace interlock::studies {

using yamlcheck::relativeTo;
using nlohmann::json;
using yamlcheck::ConfigError;
using yamlcheck::Reader;
namespace fs = std::filesystem;

namespace {
bool contains(const std::vector<double>& v, double x) {
  return std::any_of(v.begin(), v.end(), [&](double y) { return std::abs(x - y) < 1e-9; });
}
std::vector<double> distinctList(const Reader& r, const std::string& key, double lo, double hi, const std::string& unit) {
  auto v = r.numbers(key, lo, hi, unit);
  auto s = v;
  std::sort(s.begin(), s.end());
  if (std::adjacent_find(s.begin(), s.end()) != s.end()) r.fail(key, "a value is listed twice");
  return s;
}
}  // namespace

std::string gridName(double packing, double friction) {
  char b[64];
  std::snprintf(b, sizeof b, "p%.3f_mu%.2f", packing, friction);
  return b;
}

CalibrationConfig loadCalibrationConfig(const std::string& path) {
  const Reader r = Reader::load(path);
  r.onlyKeys({"base", "preset", "measured", "fit_slips", "packings", "frictions", "predict", "include_unsteady", "output",
              "jobs", "threads"});
  CalibrationConfig c;
  c.source = path;
  c.base = readBase(r, path);
  c.measured_path = relativeTo(path, r.text("measured"));
  const MeasuredData m = readMeasured(c.measured_path, path, "measured");
  if (r.has("fit_slips")) {
    c.fit_slips = distinctList(r, "fit_slips", -0.999, 1, "(slip)");
    for (double s : c.fit_slips)
      if (!m.at(s)) r.fail("fit_slips", "slip " + std::to_string(s) + " is not in the measured data " + c.measured_path);
  } else {
    for (double s : m.slips())
      if (s <= 0.5) c.fit_slips.push_back(s);
    if (c.fit_slips.empty()) r.fail("fit_slips", "the measured data has no slip <= 0.5; list the slips to fit");
  }
  c.packings = distinctList(r, "packings", 0.3, 0.74, "(solid fraction)");
  c.frictions = distinctList(r, "frictions", 0, 2, "(coefficient)");
  c.predict = r.flag("predict", c.predict);
  c.include_unsteady = r.flag("include_unsteady", c.include_unsteady);
  readFarmKeys(r, path, c.out_dir, c.jobs, c.threads);
  return c;
}

void pickBest(CalibrationResult& r) {
  r.best = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < static_cast<int>(r.grid.size()); ++k)
    if (r.grid[k].complete && r.grid[k].fit.n > 0 && r.grid[k].fit.chi2 < best) best = r.grid[k].fit.chi2, r.best = k;
  if (r.best < 0) return;
  // Delta chi2 = 2.30: the 68 % joint region of two parameters (for Gaussian residuals).
  r.packing_lo = r.packing_hi = r.grid[r.best].packing;
  r.friction_lo = r.friction_hi = r.grid[r.best].friction;
  double pmin = 1e9, pmax = -1e9, fmin = 1e9, fmax = -1e9;
  for (const auto& g : r.grid) {
    pmin = std::min(pmin, g.packing), pmax = std::max(pmax, g.packing);
    fmin = std::min(fmin, g.friction), fmax = std::max(fmax, g.friction);
    if (!g.complete || g.fit.chi2 > best + 2.30) continue;
    r.packing_lo = std::min(r.packing_lo, g.packing), r.packing_hi = std::max(r.packing_hi, g.packing);
    r.friction_lo = std::min(r.friction_lo, g.friction), r.friction_hi = std::max(r.friction_hi, g.friction);
  }
  const bool several_p = pmax > pmin, several_f = fmax > fmin;
  r.at_edge = (several_p && (r.packing_lo == pmin || r.packing_hi == pmax)) ||
              (several_f && (r.friction_lo == fmin || r.friction_hi == fmax));
}

int runCalibration(CalibrationConfig c, int jobs_override, int threads_override) {
  if (jobs_override > 0) c.jobs = jobs_override;
  if (threads_override > 0) c.threads = threads_override;
  const MeasuredData meas = readMeasured(c.measured_path);
  auto farm = Farm::make(c.jobs);
  const int threads = farm->threadsPerCase(c.threads);
  const util::Stopwatch t0;
  // Stage 1: the grid at the fit slips.
  SweepPlan plan;
  plan.source = c.source;
  plan.out_dir = c.out_dir;
  plan.measured_path = c.measured_path;
  CalibrationResult R;
  for (double p : c.packings)
    for (double mu : c.frictions) {
      YAML::Node set;
      set["bed"]["bed"]["target_packing"] = p;
      set["grain_contact"]["friction"] = mu;
      set["rig"]["slips"] = c.fit_slips;
      set["rig"]["load_N"] = meas.load_N;
      const std::string name = gridName(p, mu);
      plan.variants.push_back(makeVariant(c.source, c.base, name, set));
      if (threads > 0) plan.variants.back().cfg.threads = threads;
      R.grid.push_back({p, mu, name, {}, false});
    }
  planBeds(plan);
  if (farm->root())
    std::cerr << "interlock calibrate: " << c.packings.size() << " packings x " << c.frictions.size() << " frictions at "
              << c.fit_slips.size() << " fit slips (" << plan.variants.size() * c.fit_slips.size() << " cases, "
              << c.packings.size() << " beds) on " << farm->describe() << "\n";
  const auto res = runPlan(plan, *farm);
  // Like with like: a slip is scored only where every grid point's case is steady (an unsteady
  // average is not the soil's steady response), unless asked otherwise.
  for (double s : c.fit_slips) {
    bool steady = true;
    for (const auto& v : res)
      for (const auto& k : v.cases)
        if (std::abs(k.slip - s) < 1e-9 && !k.summary.steady) steady = false;
    (steady || c.include_unsteady ? R.scored_slips : R.unsteady_slips).push_back(s);
  }
  if (R.scored_slips.empty())
    throw std::runtime_error(c.source + ": no fit slip is steady at every grid point (see each case's steady_note in "
                             "its summary.json); drive longer (rig.drive_time_s) or set include_unsteady: true");
  for (std::size_t k = 0; k < res.size(); ++k) {
    R.grid[k].complete = res[k].complete;
    R.grid[k].fit = misfitOf(res[k], meas, R.scored_slips);
  }
  pickBest(R);
  // Stage 2: the best fit at the held-out measured slips (every rank picks the same best: it
  // reads the same files).
  std::vector<double> held;
  for (double s : meas.slips())
    if (!contains(c.fit_slips, s)) held.push_back(s);
  VariantResult pred_res;
  SweepPlan pred;
  if (c.predict && R.best >= 0 && !held.empty()) {
    pred = plan;
    pred.variants = {plan.variants[R.best]};
    pred.variants[0].cfg.slips = held;
    const auto pr = runPlan(pred, *farm);
    pred_res = pr.front();
    R.prediction = misfitOf(pred_res, meas, held);
  }
  if (!farm->root()) return 0;
  const double wall = t0.seconds();
  // Outputs.
  std::ostringstream csv;
  csv.precision(10);
  csv << "# interlock calibrate " << c.source << " against " << c.measured_path << "\n"
      << "packing,friction,chi2,n,chi2_per_n,rmse_dp_N,rmse_sinkage_m,complete\n";
  json J{{"source", c.source}, {"measured", c.measured_path}, {"fit_slips", c.fit_slips}, {"held_out_slips", held},
         {"scored_fit_slips", R.scored_slips}, {"unsteady_fit_slips", R.unsteady_slips},
         {"farm", farm->describe()}, {"wall_s", wall}, {"grid", json::array()}};
  for (const auto& g : R.grid) {
    csv << g.packing << "," << g.friction << "," << g.fit.chi2 << "," << g.fit.n << ","
        << (g.fit.n ? g.fit.chi2 / g.fit.n : 0.0) << "," << g.fit.rmse_dp_N << "," << g.fit.rmse_sinkage_m << ","
        << g.complete << "\n";
    J["grid"].push_back({{"packing", g.packing}, {"friction", g.friction}, {"chi2", g.fit.chi2}, {"n", g.fit.n},
                         {"rmse_dp_N", g.fit.rmse_dp_N}, {"rmse_sinkage_m", g.fit.rmse_sinkage_m},
                         {"complete", g.complete}});
  }
  util::writeFileAtomic(c.out_dir + "/calibration.csv", csv.str());
  std::ostringstream md;
  md << "# Calibration\n\n`" << c.source << "` against `" << c.measured_path << "` (source: " << meas.meta.at("source")
     << "), on " << farm->describe() << ", " << util::timeText(wall) << ".\n\nGrid: packing "
     << c.packings.front() << "…" << c.packings.back() << " (" << c.packings.size() << ") x friction "
     << c.frictions.front() << "…" << c.frictions.back() << " (" << c.frictions.size() << "), fitted at slips";
  for (double s : c.fit_slips) md << " " << s;
  md << ".";
  if (!R.unsteady_slips.empty()) {
    md << " Left out as not steady at some grid point (include_unsteady: true scores them):";
    for (double s : R.unsteady_slips) md << " " << s;
    md << ".";
  }
  md << "\n\n";
  const bool heat = runPlot("plot_heatmap.py", {c.out_dir + "/calibration.csv", c.out_dir + "/heatmap.png"});
  if (heat) md << "![misfit chi2/n over packing x friction](heatmap.png)\n\n";
  if (R.best < 0) {
    md << "No grid point finished; see the case folders' error.txt.\n";
    J["best"] = nullptr;
  } else {
    const auto& b = R.grid[R.best];
    char line[512];
    std::snprintf(line, sizeof line,
                  "**Best fit: packing %.3f, friction %.2f** (chi2 %.2f over %d residuals; RMSE DP %.2f N, sinkage "
                  "%.2f mm).\n\nWithin delta chi2 = 2.30 (68 %% for two parameters): packing %.3f…%.3f, friction "
                  "%.2f…%.2f%s.\n\n",
                  b.packing, b.friction, b.fit.chi2, b.fit.n, b.fit.rmse_dp_N, 1e3 * b.fit.rmse_sinkage_m, R.packing_lo,
                  R.packing_hi, R.friction_lo, R.friction_hi,
                  R.at_edge ? " — the region reaches the grid's edge: widen the grid before trusting the bound" : "");
    md << line;
    J["best"] = {{"packing", b.packing}, {"friction", b.friction}, {"chi2", b.fit.chi2}, {"n", b.fit.n},
                 {"rmse_dp_N", b.fit.rmse_dp_N}, {"rmse_sinkage_m", b.fit.rmse_sinkage_m}};
    J["uncertainty"] = {{"delta_chi2", 2.30}, {"packing", {R.packing_lo, R.packing_hi}},
                        {"friction", {R.friction_lo, R.friction_hi}}, {"at_grid_edge", R.at_edge}};
    md << "| slip | role | DP sim [N] | DP measured [N] | sinkage sim [mm] | sinkage measured [mm] | steady |\n"
       << "|---|---|---|---|---|---|---|\n";
    json pts = json::array();
    auto rowsOf = [&](const Misfit& f, const char* role) {
      for (const auto& q : f.points) {
        std::snprintf(line, sizeof line, "| %.2f | %s | %.2f | %.2f ± %.2f | %.2f | %.2f ± %.2f | %s |\n", q.slip, role,
                      q.dp_sim_N, q.dp_meas_N, meas.at(q.slip)->dp_sd_N, 1e3 * q.sink_sim_m, 1e3 * q.sink_meas_m,
                      1e3 * meas.at(q.slip)->sinkage_sd_m, q.steady ? "yes" : "no");
        md << line;
        pts.push_back({{"slip", q.slip}, {"role", role}, {"dp_sim_N", q.dp_sim_N}, {"dp_meas_N", q.dp_meas_N},
                       {"sinkage_sim_m", q.sink_sim_m}, {"sinkage_meas_m", q.sink_meas_m}, {"steady", q.steady}});
      }
    };
    rowsOf(b.fit, "fit");
    rowsOf(R.prediction, "predicted");
    J["points"] = pts;
    if (!R.prediction.points.empty()) {
      std::snprintf(line, sizeof line, "\nPrediction at the held-out slips: RMSE DP %.2f N, sinkage %.2f mm.\n",
                    R.prediction.rmse_dp_N, 1e3 * R.prediction.rmse_sinkage_m);
      md << line;
      J["prediction"] = {{"rmse_dp_N", R.prediction.rmse_dp_N}, {"rmse_sinkage_m", R.prediction.rmse_sinkage_m},
                         {"chi2", R.prediction.chi2}, {"n", R.prediction.n}};
    }
    // The best fit's curve (fit + predicted slips) against the data.
    {
      VariantResult all = res[R.best];
      all.cases.insert(all.cases.end(), pred_res.cases.begin(), pred_res.cases.end());
      std::vector<TableRow> rows;
      for (const auto& k : all.cases)
        rows.push_back({k.summary.load_N, k.slip, k.summary.dp_N, k.summary.sinkage_m, k.summary.torque_Nm,
                        k.summary.dp_se_N, k.summary.sinkage_se_m, k.summary.steady});
      TableConfig tc;
      tc.source = "dem best fit " + b.variant;
      tc.wheel.radius_m = plan.variants[R.best].cfg.rig.geometry.radius_m;
      tc.wheel.width_m = plan.variants[R.best].cfg.rig.geometry.width_m;
      tc.csv_path = c.out_dir + "/best_fit.csv";
      tc.json_path = c.out_dir + "/best_fit.json";
      writeTable(tc, rows);
      if (runPlot("plot_sweep.py", {c.out_dir + "/fit.png", tc.json_path, "--measured", c.measured_path}))
        md << "\n![best fit against the measured data](fit.png)\n";
    }
  }
  // Cost of this calibration, and the same grid projected to the paper preset (Johnson et al.'s
  // 387,667-grain bed, 3 s drives) from the measured cost per grain-step: time step scales with
  // grain size (Rayleigh time), bed settling with layers; an upper estimate, since the quick
  // bed's cost is charged to all its grains for every step although early layers hold fewer.
  double case_wall = 0, grain_steps = 0, steps_sum = 0;
  int ncase = 0;
  for (const auto& v : res)
    for (const auto& k : v.cases)
      if (!k.reused || ncase == 0)
        case_wall += k.wall_s, grain_steps += static_cast<double>(k.grains) * k.steps, steps_sum += k.steps, ++ncase;
  double bed_wall = 0, bed_grain_steps = 0, bed_steps = 0;
  int nbed = 0;
  for (const auto& v : plan.variants) {
    if (v.bed_dir.empty()) continue;
    std::ifstream f(v.bed_dir + "/bed.json");
    json b;
    try {
      f >> b;
      bed_wall += b.at("report").at("wall_s").get<double>();
      bed_grain_steps += b.at("report").at("grains").get<double>() * b.at("report").at("steps").get<double>();
      bed_steps += b.at("report").at("steps").get<double>();
      ++nbed;
    } catch (const std::exception&) {
    }
    if (nbed >= static_cast<int>(c.packings.size())) break;
  }
  if (ncase > 0 && grain_steps > 0) {
    const auto& q = plan.variants.front().cfg;
    const WheelRunConfig paper = presetWheel("paper");
    const double us = 1e6 * case_wall / grain_steps;
    const double d_ratio = q.bed_spec.grain.size.d_m / paper.bed_spec.grain.size.d_m;
    const double Tq = q.rig.ramp_time_s + q.rig.spinup_time_s + q.rig.drive_time_s;
    const double Tp = paper.rig.ramp_time_s + paper.rig.spinup_time_s + paper.rig.drive_time_s;
    const double Np = static_cast<double>(paper.bed_spec.grainsPerLayer()) * paper.bed_spec.layers;
    const double t_case = 1e-6 * us * Np * (steps_sum / ncase) * (Tp / Tq) * d_ratio;
    double t_bed = 0;
    if (nbed > 0 && bed_grain_steps > 0)
      t_bed = 1e-6 * (1e6 * bed_wall / bed_grain_steps) * Np * (bed_steps / nbed) *
              (static_cast<double>(paper.bed_spec.layers) / q.bed_spec.layers) * d_ratio;
    const int n_cases = static_cast<int>(c.packings.size() * c.frictions.size() * c.fit_slips.size() + held.size());
    const int n_beds = static_cast<int>(c.packings.size());
    char line[1024];
    std::snprintf(line, sizeof line,
                  "\nMeasured cost: %d cases, %.0f s each on average (%.3f µs per grain-step); %d beds, %.0f s each.\n\n"
                  "Projected for the paper preset (%.0f grains, %.1f s per case, the same %d beds and %d cases): "
                  "%.2g s per case, %.2g s per bed; on 2 cores %.2g s (%.0f days); on K nodes of 2 cores about "
                  "ceil(%d/K) x %.2g s + ceil(%d/K) x %.2g s (K = %d: %.2g s).\n",
                  ncase, case_wall / ncase, us, nbed, nbed ? bed_wall / nbed : 0.0, Np, Tp, n_beds, n_cases, t_case, t_bed,
                  n_beds * t_bed + n_cases * t_case, (n_beds * t_bed + n_cases * t_case) / 86400, n_beds, t_bed, n_cases,
                  t_case, n_cases, t_bed + t_case);
    md << line;
    J["cost"] = {{"cases_measured", ncase}, {"case_wall_s_mean", case_wall / ncase}, {"us_per_grain_step", us},
                 {"beds_measured", nbed}, {"bed_wall_s_mean", nbed ? bed_wall / nbed : 0.0}};
    J["paper_projection"] = {{"grains", Np}, {"case_s", t_case}, {"bed_s", t_bed}, {"cases", n_cases}, {"beds", n_beds},
                             {"two_cores_s", n_beds * t_bed + n_cases * t_case},
                             {"note", "from the measured cost per grain-step; dt scales with grain size; an upper estimate"}};
  }
  md << "\nchi2 sums squared DP and sinkage residuals over (measured spread² + simulation SE²) at the fit slips.\n";
  util::writeFileAtomic(c.out_dir + "/calibration.json", J.dump(1) + "\n");
  util::writeFileAtomic(c.out_dir + "/calibration.md", md.str());
  std::cout << md.str();
  return std::all_of(R.grid.begin(), R.grid.end(), [](const GridPoint& g) { return g.complete; }) ? 0 : 6;
}

}  // namespace interlock::studies
