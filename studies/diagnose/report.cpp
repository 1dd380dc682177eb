// SPDX-License-Identifier: GPL-3.0-or-later
// Step 5 of `interlock diagnose`, report: the evidence (systematic or noise, the simulation's own
// noise, where the misfit is, the sinkage pattern, the material's triaxial curves, the ranking of
// the candidates, ambiguity, power), diagnosis.json, triaxial.csv, the plots and diagnosis.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "studies/diagnose/detail.hpp"
#include "studies/plots/run_plot.hpp"

namespace interlock::studies::diag {

using nlohmann::json;
namespace fs = std::filesystem;

void report(const DiagnoseConfig& c, const Simulation& s, const Decision& D, const Verification& V,
            const util::Stopwatch& t0) {
  const MeasuredData& meas = s.meas;
  const std::vector<double>&fit = s.fit, &held = s.held;
  const SweepPlan& plan = s.plan;
  const std::vector<CandidateRun>& cands = s.cands;
  const std::vector<VariantResult>& res = s.res;
  const std::vector<std::string>& notes = s.notes;
  const Farm* farm = s.farm.get();
  const double runs_wall = s.runs_wall_s;
  const int reps = s.replicates;
  const bool by_x = s.by_start_x;
  const Prediction& base = s.baseline.base;
  const double v_dp = s.baseline.v_dp, v_sk = s.baseline.v_sk;
  const int dof = s.baseline.dof;
  const std::vector<bed::TriaxialResult>& tri = V.results;
  const std::vector<std::string>& tri_label = V.labels;
  const double tri_wall = V.wall_s;
  const Score &b_all = D.b_all, &b_fit = D.b_fit, &b_held = D.b_held;
  const double p_base = D.p_base;
  const bool fits = D.fits;
  const double* rchi = D.regime_chi2;
  const std::vector<double>* rs = D.regime_slips;
  const int worst = D.worst, cause = D.cause;
  const PairMetrics &base_metric = D.base_metric, &base_sd = D.base_sd;
  const std::vector<CandidateScore>& scores = D.scores;
  const std::string& verdict = D.verdict;

  // Evidence.
  json ev = json::array();
  {
    char t[512];
    std::snprintf(t, sizeof t,
                  "%s: chi2 = %.1f over %d residuals (chi2/n = %.2f), p = %.3g by parametric bootstrap with the "
                  "estimated variances redrawn (%.3g if they were known), with the data's uncertainty and the baseline's "
                  "realisation covariance over %d realisations",
                  fits ? "within noise" : "systematic", b_all.chi2, b_all.n, b_all.n ? b_all.chi2 / b_all.n : 0.0,
                  p_base, D.p_chi2, reps);
    ev.push_back({{"what", "systematic or noise"}, {"chi2", b_all.chi2}, {"n", b_all.n}, {"p_value", p_base},
                  {"p_value_chi2", D.p_chi2}, {"systematic", !fits}, {"finding", t}});
  }
  {
    char t[512];
    std::snprintf(t, sizeof t,
                  "one run scatters by %.2f N in DP and %.2f mm in sinkage (pooled over %d degrees of freedom from %d "
                  "realisations by %s; floor: the within-run SE; per slip when there are 3 or more)",
                  std::sqrt(v_dp), 1e3 * std::sqrt(v_sk), dof, reps, by_x ? "wheel start position" : "bed seed");
    ev.push_back({{"what", "simulation noise"}, {"sd_dp_N", std::sqrt(v_dp)}, {"sd_sinkage_m", std::sqrt(v_sk)},
                  {"dof", dof}, {"finding", t}});
  }
  if (worst >= 0) {
    const Score w = scoreOf(base, meas, rs[worst]);
    json share = json::object();
    for (int r = 0; r < 3; ++r)
      if (!rs[r].empty()) share[kRegimes[r]] = b_all.chi2 > 0 ? rchi[r] / b_all.chi2 : 0.0;
    char t[512];
    std::snprintf(t, sizeof t,
                  "the misfit is largest at %s slip (%.0f %% of chi2): there the simulated DP is %.1f N %s the "
                  "measured and the sinkage %.1f mm %s on average",
                  kRegimes[worst], b_all.chi2 > 0 ? 100 * rchi[worst] / b_all.chi2 : 0.0, std::abs(w.mean_dp_resid_N),
                  w.mean_dp_resid_N < 0 ? "below" : "above", 1e3 * std::abs(w.mean_sink_resid_m),
                  w.mean_sink_resid_m < 0 ? "shallower" : "deeper");
    ev.push_back({{"what", "where"}, {"regime", kRegimes[worst]}, {"chi2_share", share},
                  {"mean_dp_residual_N", w.mean_dp_resid_N}, {"mean_sinkage_residual_m", w.mean_sink_resid_m},
                  {"finding", t}});
  }
  if (base.slip.size() >= 2 && meas.has_sinkage) {
    // Sinkage pattern: least-squares slope of sinkage with slip, simulated and measured.
    auto slope = [](const std::vector<double>& x, const std::vector<double>& y) {
      double mx = 0, my = 0;
      for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / x.size(), my += y[i] / x.size();
      double sxy = 0, sxx = 0;
      for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
      return sxx > 0 ? sxy / sxx : 0.0;
    };
    std::vector<double> ms;
    for (double s : base.slip) ms.push_back(at(meas, s).sinkage_m);
    const double ks = slope(base.slip, base.sink_m), km = slope(base.slip, ms);
    char t[512];
    std::snprintf(t, sizeof t,
                  "sinkage rises %.1f mm per unit slip in the simulation and %.1f mm in the data; the simulation sits "
                  "%.1f mm %s on average (a %s offset)",
                  1e3 * ks, 1e3 * km, 1e3 * std::abs(b_all.mean_sink_resid_m),
                  b_all.mean_sink_resid_m < 0 ? "shallower" : "deeper",
                  std::abs(ks - km) * (base.slip.back() - base.slip.front()) > std::abs(b_all.mean_sink_resid_m)
                      ? "slip-dependent"
                      : "mostly uniform");
    ev.push_back({{"what", "sinkage pattern"}, {"slope_sim_m", ks}, {"slope_measured_m", km},
                  {"mean_residual_m", b_all.mean_sink_resid_m}, {"finding", t}});
  }
  for (std::size_t k = 0; k < tri.size(); ++k) {
    const auto& r = tri[k];
    char t[512];
    std::snprintf(t, sizeof t,
                  "%s material (triaxial, %d grains, sigma3 %.0f kPa): peak %.1f deg at %.1f %% axial strain, "
                  "residual %.1f deg (softening %.1f deg), max dilatancy %.1f deg",
                  tri_label[k].c_str(), r.grains, 1e-3 * r.confining_Pa, r.peak_phi_deg, 100 * r.peak_strain,
                  r.residual_phi_deg, r.peak_phi_deg - r.residual_phi_deg, r.max_dilatancy_deg);
    ev.push_back({{"what", "triaxial " + tri_label[k]}, {"peak_phi_deg", r.peak_phi_deg},
                  {"strain_at_peak", r.peak_strain}, {"residual_phi_deg", r.residual_phi_deg},
                  {"max_dilatancy_deg", r.max_dilatancy_deg}, {"grains", r.grains}, {"wall_s", r.wall_s},
                  {"finding", t}});
  }
  {
    std::vector<int> order;
    for (std::size_t k = 0; k < cands.size(); ++k)
      if (scores[k].complete) order.push_back(static_cast<int>(k));
    std::sort(order.begin(), order.end(), [&](int a, int b) { return scores[a].aic_gain > scores[b].aic_gain; });
    std::string t = "candidates by AIC gain:";
    for (int k : order) t += " " + cands[k].name + " " + fmt("%+.1f", scores[k].aic_gain) + ";";
    if (order.empty()) t += " none scored (not run, or a run failed: see the candidates table)";
    if (order.size() >= 2 && cause >= 0 && order[0] == cause &&
        scores[order[0]].aic_gain - scores[order[1]].aic_gain < 2)
      t += " the runner-up " + cands[order[1]].name + " is within 2 of the cause: the data barely tell them apart";
    if (!order.empty())
      t += fmt(" with no effect the best of them would reach %.1f on average, ", D.null_gain_mean) +
           fmt("%.1f in 95 %% of cases (selection bias of the best of k)", D.null_gain_q95);
    ev.push_back({{"what", "ranking"}, {"finding", t}, {"null_best_gain_mean", D.null_gain_mean},
                  {"null_best_gain_sd", D.null_gain_sd}, {"null_best_gain_q95", D.null_gain_q95}});
  }
  if (D.runner_up >= 0)
    ev.push_back({{"what", "ambiguity"}, {"cause", cands[cause].name}, {"runner_up", cands[D.runner_up].name},
                  {"gain_difference", D.gain_difference}, {"gain_difference_sd", D.gain_difference_sd},
                  {"ambiguous", D.ambiguous}, {"finding", (D.ambiguous ? "cannot tell " : "tells ") + cands[cause].name +
                                                             " from " + cands[D.runner_up].name + "; separating measurement: " + D.separate}});
  if (fits) {
    json dj = json::object();
    if (meas.has_dp) dj["dp_N"] = D.detectable[0];
    if (meas.has_sinkage) dj["sinkage_m"] = D.detectable[1];
    if (meas.has_torque) dj["torque_Nm"] = D.detectable[2];
    ev.push_back({{"what", "power"}, {"detectable_uniform_shift", dj},
                  {"finding", "a uniform shift of this size would on average lift chi2 to the p-value threshold; smaller effects "
                              "these data cannot show"}});
  }

  // diagnosis.json
  fs::create_directories(c.out_dir);
  auto regimeJson = [&](const PairMetrics& m, const PairMetrics& sd, bool cand) {
    json j = json::object();
    for (int r = 0; r < 3; ++r) {
      if (rs[r].empty()) continue;
      const ModelFit& f = cand ? m.regime[r].candidate : m.regime[r].baseline;
      const ModelFit& e = cand ? sd.regime[r].candidate : sd.regime[r].baseline;
      j[kRegimes[r]] = {{"slips", rs[r]}, {"rmse_dp_N", f.rmse_dp_N}, {"rmse_dp_sd_N", e.rmse_dp_N},
                        {"rmse_sinkage_m", f.rmse_sinkage_m}, {"rmse_sinkage_sd_m", e.rmse_sinkage_m}, {"chi2", f.chi2}};
    }
    return j;
  };
  json pts = json::array();
  for (std::size_t i = 0; i < base.slip.size(); ++i) {
    const double s = base.slip[i];
    const MeasuredPoint& q = at(meas, s);
    pts.push_back({{"slip", s}, {"regime", regimeOf(s)}, {"role", contains(fit, s) ? "fit" : "held-back"},
                   {"dp_meas_N", q.dp_N}, {"dp_sd_N", q.dp_sd_N}, {"dp_sim_N", base.dp_N[i]},
                   {"dp_sim_sd_N", std::sqrt(base.var_dp[i])}, {"sinkage_meas_m", q.sinkage_m},
                   {"sinkage_sd_m", q.sinkage_sd_m}, {"sinkage_sim_m", base.sink_m[i]},
                   {"sinkage_sim_sd_m", std::sqrt(base.var_sink[i])}, {"torque_meas_Nm", q.torque_Nm},
                   {"torque_sd_Nm", q.torque_sd_Nm}, {"torque_sim_Nm", entry(base.tq_Nm, i)},
                   {"torque_sim_sd_Nm", std::sqrt(entry(base.var_tq, i))}, {"steady", static_cast<bool>(base.steady[i])}});
  }
  json J;
  J["measured"] = c.measured_path;
  J["baseline_config"] = c.baseline_path;
  J["fit_slips"] = fit;
  J["held_back_slips"] = held;
  J["measured_quantities"] = {{"dp", meas.has_dp}, {"sinkage", meas.has_sinkage}, {"torque", meas.has_torque}};
  J["baseline"] = {{"rmse_dp_N", b_all.rmse_dp_N}, {"rmse_dp_sd_N", base_sd.baseline.rmse_dp_N}, {"rmse_torque_Nm", b_all.rmse_torque_Nm},
                   {"rmse_sinkage_m", b_all.rmse_sinkage_m}, {"rmse_sinkage_sd_m", base_sd.baseline.rmse_sinkage_m},
                   {"chi2", b_all.chi2}, {"n", b_all.n}, {"p_value", p_base}, {"chi2_fit", b_fit.chi2},
                   {"chi2_held_back", b_held.chi2}, {"realisations", reps},
                   {"by_regime", regimeJson(base_metric, base_sd, false)}, {"points", pts}};
  J["candidates"] = json::array();
  for (std::size_t k = 0; k < cands.size(); ++k) {
    const auto& S = scores[k];
    json jc = {{"name", cands[k].name}, {"levels", cands[k].level_text}, {"chi2_fit_levels", json::array()},
               {"parameters", cands[k].parameters}, {"complete", S.complete}, {"warranted", S.warranted}, {"why", S.why}};
    for (double x : S.chi2_fit_levels) jc["chi2_fit_levels"].push_back(std::isfinite(x) ? json(x) : json(nullptr));
    if (S.complete) {
      jc["level"] = cands[k].level_text[S.best_level];
      jc["variant"] = plan.variants[cands[k].variants[S.best_level]].name;
      jc["rmse_dp_N"] = S.all.rmse_dp_N, jc["rmse_dp_sd_N"] = S.metric_sd.candidate.rmse_dp_N;
      jc["rmse_sinkage_m"] = S.all.rmse_sinkage_m, jc["rmse_sinkage_sd_m"] = S.metric_sd.candidate.rmse_sinkage_m;
      jc["chi2"] = S.all.chi2, jc["chi2_fit"] = S.fit.chi2, jc["chi2_held_back"] = S.held.chi2;
      jc["aic_gain"] = S.aic_gain, jc["beats_selection_null"] = S.beats_null;
      if (S.magnitude.ok)
        jc["magnitude"] = {{"parameter", cands[k].def.magnitude_name}, {"value", S.magnitude.value},
                           {"lo_68", S.magnitude.lo}, {"hi_68", S.magnitude.hi}, {"at_edge", S.magnitude.at_edge},
                           {"baseline_value", std::isfinite(cands[k].def.base_magnitude) ? json(cands[k].def.base_magnitude)
                                                                                         : json(nullptr)}};
      jc["rmse_torque_Nm"] = S.all.rmse_torque_Nm;
      jc["gain"] = S.metric.gain, jc["gain_sd"] = S.metric_sd.gain;
      jc["gain_dp_N"] = S.metric.gain_dp_N, jc["gain_dp_sd_N"] = S.metric_sd.gain_dp_N;
      jc["gain_sinkage_m"] = S.metric.gain_sinkage_m, jc["gain_sinkage_sd_m"] = S.metric_sd.gain_sinkage_m;
      jc["by_regime"] = regimeJson(S.metric, S.metric_sd, true);
      json cp = json::array();
      for (std::size_t i = 0; i < S.pred.slip.size(); ++i)
        cp.push_back({{"slip", S.pred.slip[i]}, {"dp_sim_N", S.pred.dp_N[i]}, {"sinkage_sim_m", S.pred.sink_m[i]},
                      {"torque_sim_Nm", entry(S.pred.tq_Nm, i)}, {"steady", static_cast<bool>(S.pred.steady[i])}});
      jc["points"] = cp;
    }
    J["candidates"].push_back(jc);
  }
  J["cause"] = cause < 0 ? "none" : D.ambiguous ? "ambiguous" : cands[cause].name;
  if (D.ambiguous) J["causes"] = {cands[cause].name, cands[D.runner_up].name};
  J["verdict"] = verdict;
  J["evidence"] = ev;
  J["notes"] = notes;
  J["thresholds"] = {{"p_value", c.p_value}, {"min_aic_gain", c.min_aic_gain}, {"null_best_gain_q95", D.null_gain_q95},
                     {"seed", c.seed}};
  J["runs_dir"] = plan.out_dir;
  double case_wall = 0;
  int fresh = 0, ncase = 0;
  for (const auto& v : res)
    for (const auto& k : v.cases) case_wall += k.wall_s, ++ncase, fresh += k.reused ? 0 : 1;
  const double wall = t0.seconds();
  J["cost"] = {{"wall_s", wall}, {"runs_wall_s", runs_wall}, {"triaxial_wall_s", tri_wall}, {"cases", ncase},
               {"cases_run_now", fresh}, {"case_wall_s_sum", case_wall}, {"farm", farm->describe()}};
  util::writeFileAtomic(c.out_dir + "/diagnosis.json", J.dump(1) + "\n");

  // Triaxial curves for the plot (the label in the shape column).
  bool tri_plot = false;
  if (!tri.empty()) {
    std::ostringstream tc;
    tc.precision(8);
    tc << "# interlock diagnose: triaxial curves of the baseline material and the named cause's\n"
       << "shape,axial_strain,volumetric_strain,stress_ratio,phi_deg\n";
    for (std::size_t k = 0; k < tri.size(); ++k)
      for (const auto& q : tri[k].curve)
        tc << tri_label[k] << "," << q.axial_strain << "," << q.volumetric_strain << "," << q.stress_ratio << ","
           << q.phi_deg << "\n";
    util::writeFileAtomic(c.out_dir + "/triaxial.csv", tc.str());
    tri_plot = runPlot("plot_triaxial.py", {c.out_dir + "/triaxial.csv", c.out_dir + "/triaxial.png", "--title",
                                            "triaxial: baseline material" + std::string(tri.size() > 1 ? " and the cause's" : "")});
  }
  const bool plotted = runPlot("plot_diagnosis.py", {c.out_dir + "/diagnosis.json", c.out_dir + "/diagnosis.png"});

  // diagnosis.md
  std::ostringstream md;
  char line[1024];
  md << "# Diagnosis\n\nMeasured: `" << c.measured_path << "` (" << meas.meta.at("source") << "; soil: " << meas.meta.at("soil")
     << "). Baseline: `" << c.baseline_path << "`" << (c.plan_path.empty() ? "" : ", plan `" + c.plan_path + "`")
     << ". " << util::timeText(wall) << " in all (" << fresh << " of " << ncase << " cases run now, " << util::timeText(case_wall)
     << " of case time, triaxial " << util::timeText(tri_wall) << ") on " << farm->describe() << ".\n\n";
  md << "**" << verdict << "**";
  if (cause >= 0) {
    const auto& S = scores[cause];
    std::snprintf(line, sizeof line,
                  " (%s): RMSE DP %.2f ± %.2f → %.2f ± %.2f N, sinkage %.2f ± %.2f → %.2f ± %.2f mm; gain %.0f ± %.0f %% "
                  "of the normalised misfit, AIC gain %.1f.",
                  cands[cause].level_text[S.best_level].c_str(), b_all.rmse_dp_N, base_sd.baseline.rmse_dp_N, S.all.rmse_dp_N,
                  S.metric_sd.candidate.rmse_dp_N, 1e3 * b_all.rmse_sinkage_m, 1e3 * base_sd.baseline.rmse_sinkage_m,
                  1e3 * S.all.rmse_sinkage_m, 1e3 * S.metric_sd.candidate.rmse_sinkage_m, 100 * S.metric.gain, 100 * S.metric_sd.gain,
                  S.aic_gain);
    md << line;
  }
  md << "\n\n";
  if (plotted) md << "![measured, baseline and candidates](diagnosis.png)\n\n";
  md << "## Evidence\n\n";
  for (const auto& e : ev) md << "- **" << e["what"].get<std::string>() << "**: " << e["finding"].get<std::string>() << "\n";
  if (tri_plot) md << "\n![triaxial curves](triaxial.png)\n";
  md << "\n## Baseline residuals\n\n| slip | regime | role | DP measured [N] | DP baseline [N] | sinkage measured [mm] | sinkage baseline [mm] |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& p : pts) {
    std::snprintf(line, sizeof line, "| %.2f | %s | %s | %.2f ± %.2f | %.2f ± %.2f | %.2f ± %.2f | %.2f ± %.2f |\n",
                  p["slip"].get<double>(), p["regime"].get<std::string>().c_str(), p["role"].get<std::string>().c_str(),
                  p["dp_meas_N"].get<double>(), p["dp_sd_N"].get<double>(), p["dp_sim_N"].get<double>(),
                  p["dp_sim_sd_N"].get<double>(), 1e3 * p["sinkage_meas_m"].get<double>(),
                  1e3 * p["sinkage_sd_m"].get<double>(), 1e3 * p["sinkage_sim_m"].get<double>(),
                  1e3 * p["sinkage_sim_sd_m"].get<double>());
    md << line;
  }
  md << "\n## Candidates\n\nEach candidate's magnitude is fitted on the fit slips (continuously between the baseline "
        "and its levels where it sets one parameter, with the 68 % interval; else the best level); chi2 over all slips; "
        "AIC gain = (chi2 + ln det S) of the baseline − (chi2 + ln det S + 2 × fitted parameters) of the candidate.\n\n"
     << "| candidate | level | chi2 fit | chi2 held back | AIC gain | RMSE DP [N] | RMSE sinkage [mm] | gain | verdict |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  std::snprintf(line, sizeof line, "| baseline | – | %.1f | %.1f | – | %.2f ± %.2f | %.2f ± %.2f | – | – |\n", b_fit.chi2,
                b_held.chi2, b_all.rmse_dp_N, base_sd.baseline.rmse_dp_N, 1e3 * b_all.rmse_sinkage_m, 1e3 * base_sd.baseline.rmse_sinkage_m);
  md << line;
  for (std::size_t k = 0; k < cands.size(); ++k) {
    const auto& S = scores[k];
    if (!S.complete) {
      md << "| " << cands[k].name << " | – | – | – | – | – | – | – | " << S.why << " |\n";
      continue;
    }
    std::string lvl = "`" + cands[k].level_text[S.best_level] + "`";
    if (S.magnitude.ok)
      lvl = cands[k].def.magnitude_name + " = " + fmt("%.3g", S.magnitude.value) + " [" + fmt("%.3g", S.magnitude.lo) + ", " +
            fmt("%.3g", S.magnitude.hi) + "]" + (S.magnitude.at_edge ? " (interval at the ladder's end)" : "");
    std::snprintf(line, sizeof line, "| %s | %s | %.1f | %.1f | %.1f | %.2f ± %.2f | %.2f ± %.2f | %.0f ± %.0f %% | %s |\n",
                  cands[k].name.c_str(), lvl.c_str(), S.fit.chi2, S.held.chi2, S.aic_gain,
                  S.all.rmse_dp_N, S.metric_sd.candidate.rmse_dp_N, 1e3 * S.all.rmse_sinkage_m, 1e3 * S.metric_sd.candidate.rmse_sinkage_m,
                  100 * S.metric.gain, 100 * S.metric_sd.gain, S.why.c_str());
    md << line;
  }
  md << "\nRMSE per regime, baseline → each candidate:\n\n| candidate |";
  for (int r = 0; r < 3; ++r)
    if (!rs[r].empty()) md << " DP " << kRegimes[r] << " [N] | sinkage " << kRegimes[r] << " [mm] |";
  md << "\n|---|";
  for (int r = 0; r < 3; ++r)
    if (!rs[r].empty()) md << "---|---|";
  md << "\n";
  for (std::size_t k = 0; k < cands.size(); ++k) {
    if (!scores[k].complete) continue;
    md << "| " << cands[k].name << " |";
    for (int r = 0; r < 3; ++r) {
      if (rs[r].empty()) continue;
      const auto& m = scores[k].metric.regime[r];
      std::snprintf(line, sizeof line, " %.2f → %.2f | %.2f → %.2f |", m.baseline.rmse_dp_N, m.candidate.rmse_dp_N,
                    1e3 * m.baseline.rmse_sinkage_m, 1e3 * m.candidate.rmse_sinkage_m);
      md << line;
    }
    md << "\n";
  }
  if (!notes.empty()) {
    md << "\n## Notes\n\n";
    for (const auto& n : notes) md << "- " << n << "\n";
  }
  md << "\nchi2 of a slip = r' S^-1 r over the quantities the data have (DP, sinkage, torque), S = the measured mean's "
        "uncertainty² + the prediction's realisation covariance (each model's own: its runs' pooled scatter and "
        "correlations, over the runs averaged). The p-value is a parametric bootstrap that redraws the estimated "
        "variances; a cause must beat the best-of-k gain that candidates with no effect reach (95 %). ± values are "
        "parametric-bootstrap standard deviations (2000 draws, seed " + std::to_string(c.seed) + "). Runs: `"
     << plan.out_dir << "` (kept; a rerun reuses finished cases).\n";
  util::writeFileAtomic(c.out_dir + "/diagnosis.md", md.str());
  std::cout << md.str();
}

}  // namespace interlock::studies::diag
