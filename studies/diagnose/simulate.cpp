// SPDX-License-Identifier: GPL-3.0-or-later
// Step 1 of `interlock diagnose`, simulate: the baseline's realisations, then (unless the
// baseline fits within noise) every candidate level's, as one sweep plan on the farm; and each
// model's prediction from its realisations (step 2's input).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <thread>

#include "studies/diagnose/detail.hpp"

namespace interlock::studies {
namespace diag {

using yamlcheck::ConfigError;

namespace {
const CaseResult* caseOf(const VariantResult& v, double s, double omega) {
  for (const auto& k : v.cases)
    if (near(k.slip, s) && near(k.omega_rad_s, omega)) return &k;
  return nullptr;
}
}  // namespace

RealisationRuns realisationsOf(const std::vector<VariantResult>& res, const std::vector<int>& vars,
                               const std::vector<double>& slips, double omega) {
  RealisationRuns R;
  Prediction& P = R.base;
  M3 ss = M3::Zero();  // pooled sums of squares and cross-products about each slip's mean (DP, sinkage, torque)
  V3 se2 = V3::Zero();
  int& dof = R.dof;
  int nse = 0;
  std::vector<M3> slip_ss;
  std::vector<int> slip_n;
  for (double s : slips) {
    std::vector<const CaseResult*> ks;
    for (int v : vars)
      if (const auto* k = caseOf(res[v], s, omega)) ks.push_back(k);
    if (ks.empty()) continue;
    V3 mean = V3::Zero();
    bool steady = true;
    for (const auto* k : ks) {
      const auto& S = k->summary;
      mean += V3(S.dp_N, S.sinkage_m, S.torque_Nm) / static_cast<double>(ks.size());
      steady = steady && S.steady;
      se2 += V3(S.dp_se_N * S.dp_se_N, S.sinkage_se_m * S.sinkage_se_m, S.torque_se_Nm * S.torque_se_Nm), ++nse;
    }
    M3 a = M3::Zero();
    for (const auto* k : ks) {
      const V3 d = V3(k->summary.dp_N, k->summary.sinkage_m, k->summary.torque_Nm) - mean;
      a += d * d.transpose();
    }
    ss += a, slip_ss.push_back(a), slip_n.push_back(static_cast<int>(ks.size()));
    dof += static_cast<int>(ks.size()) - 1;
    P.slip.push_back(s), P.dp_N.push_back(mean(0)), P.sink_m.push_back(mean(1)), P.tq_Nm.push_back(mean(2));
    P.steady.push_back(steady);
  }
  // Realisation variance of one run: pooled between realisations, never below the mean
  // within-run SE^2 (the rig's autocorrelation-aware SE). With 3 or more realisations a slip gets
  // its own (run-to-run scatter grows with slip: the wheel passes fewer grains), floored at a
  // quarter of the pooled. The correlations between DP, sinkage and torque are the pooled ones
  // (a wheel that sinks deeper also pulls and needs torque differently), shrunk to |rho| <= 0.9
  // so that a few realisations cannot make the covariance singular.
  const V3 floor_var = nse ? V3(se2 / nse) : V3::Zero();
  V3 pooled = V3::Zero();
  for (int q = 0; q < 3; ++q) pooled(q) = std::max(dof > 0 ? ss(q, q) / dof : 0.0, floor_var(q));
  R.v_dp = pooled(0), R.v_sk = pooled(1), R.v_tq = pooled(2);
  M3 rho = M3::Identity();
  if (dof > 0)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b && ss(a, a) > 0 && ss(b, b) > 0)
          rho(a, b) = std::clamp(ss(a, b) / std::sqrt(ss(a, a) * ss(b, b)), -0.9, 0.9);
  for (std::size_t i = 0; i < P.slip.size(); ++i) {
    V3 v = pooled;
    if (slip_n[i] >= 3)
      for (int q = 0; q < 3; ++q) v(q) = std::max(slip_ss[i](q, q) / (slip_n[i] - 1), 0.25 * pooled(q));
    const double n = slip_n[i];
    P.run_var_dp.push_back(v(0)), P.run_var_sink.push_back(v(1)), P.run_var_tq.push_back(v(2));
    P.var_dp.push_back(v(0) / n), P.var_sink.push_back(v(1) / n), P.var_tq.push_back(v(2) / n);
    P.cov_dp_sink.push_back(rho(0, 1) * std::sqrt(v(0) * v(1)) / n);
    P.cov_dp_tq.push_back(rho(0, 2) * std::sqrt(v(0) * v(2)) / n);
    P.cov_sink_tq.push_back(rho(1, 2) * std::sqrt(v(1) * v(2)) / n);
    P.runs.push_back(slip_n[i]);
  }
  P.dof = dof;
  R.complete = P.slip.size() == slips.size();
  R.realisations = static_cast<int>(vars.size());
  return R;
}

Simulation simulate(const DiagnoseConfig& c, const util::Stopwatch& t0) {
  Simulation S;
  S.meas = readMeasured(c.measured_path);
  const MeasuredData& meas = S.meas;
  S.base_cfg = loadWheelConfig(c.baseline_path);
  const WheelRunConfig& base_cfg = S.base_cfg;
  BaseConfig B;
  B.path = c.baseline_path, B.text = c.baseline_path;
  B.node = YAML::LoadFile(c.baseline_path);
  const std::string source = c.plan_path.empty() ? c.baseline_path : c.plan_path;

  // Slips: all measured; the fit slips choose each candidate's level, the rest are held back.
  S.slips = meas.slips();
  const std::vector<double>& slips = S.slips;
  S.fit = c.fit_slips;
  std::vector<double>& fit = S.fit;
  if (fit.empty()) {
    for (double s : slips)
      if (s <= 0.5 + 1e-9) fit.push_back(s);
    if (fit.size() == slips.size() && slips.size() > 1) fit.pop_back();
  }
  std::sort(fit.begin(), fit.end());
  std::vector<double>& held = S.held;
  for (double s : slips)
    if (!contains(fit, s)) held.push_back(s);

  S.farm = Farm::make(c.jobs);
  const auto& farm = S.farm;
  const int threads = farm->threadsPerCase(c.threads);

  // The runs: baseline realisations, then every candidate level, all at the measured slips and load.
  SweepPlan& plan = S.plan;
  plan.source = source;
  plan.out_dir = c.runs_dir.empty() ? c.out_dir + "/runs" : c.runs_dir;
  plan.measured_path = c.measured_path;
  const double omega = S.omega = base_cfg.omegas.front();
  auto variant = [&](const std::string& name, const YAML::Node& level) {
    YAML::Node set = YAML::Clone(level);  // a copy: the level itself is reported as given
    set["rig"]["slips"] = slips;
    set["rig"]["omegas_rad_s"] = std::vector<double>{omega};
    set["rig"]["load_N"] = meas.load_N;
    plan.variants.push_back(makeVariant(source, B, name, set));
    if (threads > 0) plan.variants.back().cfg.threads = threads;
    return static_cast<int>(plan.variants.size()) - 1;
  };
  std::vector<std::string>& notes = S.notes;
  const int reps = S.replicates = c.replicates;
  const bool by_x = S.by_start_x = c.replicate_by_start_x || !base_cfg.bed_file.empty();
  if (!base_cfg.bed_file.empty() && !c.replicate_by_start_x && reps > 1)
    notes.push_back("the baseline names a bed file: its realisations start the wheel at other places on it (no bed-to-bed scatter)");
  std::vector<int>& base_vars = S.base_vars;
  for (int k = 0; k < reps; ++k) {
    YAML::Node set(YAML::NodeType::Map);
    if (k > 0 && by_x)  // one grain size further on per realisation (a fresh patch of the same bed)
      set["rig"]["start_x_m"] = num(base_cfg.rig.startX() + k * base_cfg.bed_spec.grain.size.d_m);
    else if (k > 0)
      set["bed"]["bed"]["seed"] = static_cast<unsigned long long>(base_cfg.bed_spec.seed + k);
    base_vars.push_back(variant(k == 0 ? "baseline" : "baseline-r" + std::to_string(k + 1), set));
  }
  const auto cands_in = c.candidates_given ? c.candidates : defaultCandidates(base_cfg);
  std::vector<CandidateRun>& cands = S.cands;
  for (const auto& d : cands_in) {
    CandidateRun cr{d.name, {}, {}, {}, d.parameters, d};
    for (std::size_t j = 0; j < d.levels.size(); ++j) {
      const std::string name = d.levels.size() == 1 ? d.name : d.name + "-" + std::to_string(j + 1);
      std::vector<int> rv;
      for (int k = 0; k < c.candidate_replicates; ++k) {
        YAML::Node set = YAML::Clone(d.levels[j]);
        if (k > 0 && by_x)  // the baseline's realisations: the same wheel start positions or bed seeds
          set["rig"]["start_x_m"] = num(base_cfg.rig.startX() + k * base_cfg.bed_spec.grain.size.d_m);
        else if (k > 0)
          set["bed"]["bed"]["seed"] = static_cast<unsigned long long>(base_cfg.bed_spec.seed + k);
        rv.push_back(variant(k == 0 ? name : name + "-r" + std::to_string(k + 1), set));
      }
      cr.variants.push_back(rv.front());
      cr.realisations.push_back(rv);
      cr.level_text.push_back(flowText(d.levels[j]));
    }
    cands.push_back(cr);
  }
  planBeds(plan);
  if (farm->root()) {
    std::cerr << "interlock diagnose: " << meas.points.size() << " measured slips (fit";
    for (double s : fit) std::cerr << " " << s;
    std::cerr << "; held back";
    for (double s : held) std::cerr << " " << s;
    std::cerr << "), baseline x " << reps << " realisations + " << cands.size() << " candidates x "
              << c.candidate_replicates << " = " << plan.variants.size()
              << " variants, " << plan.variants.size() * slips.size() << " cases on " << farm->describe() << "; runs in "
              << plan.out_dir << (c.candidates_if_fits ? "" : " (the candidates only if the baseline does not fit)") << "\n";
  }
  // The baseline first: when it fits within noise no candidate can be warranted, so the
  // candidates run only if it does not (or the plan asks for them anyway).
  SweepPlan stage1 = plan;
  stage1.variants.resize(base_vars.size());
  S.res = runPlan(stage1, *farm);
  std::vector<VariantResult>& res = S.res;
  // The baseline's results are final after this stage (the second keeps them): summarised once.
  S.baseline = realisationsOf(res, base_vars, slips, omega);
  const RealisationRuns& BR = S.baseline;
  // Slips where the baseline is not steady (a trend, Fz off the load, too few independent
  // samples) are left out of the scoring for every model, unless the plan asks for them: an
  // unsteady average is not the soil's steady response, and every model must be scored on the
  // same slips.
  std::vector<double> unsteady;
  for (std::size_t i = 0; i < BR.base.slip.size(); ++i)
    if (!BR.base.steady[i] && !c.include_unsteady) unsteady.push_back(BR.base.slip[i]);
  S.meas_scored = meas;
  MeasuredData& meas_s = S.meas_scored;
  meas_s.points.erase(std::remove_if(meas_s.points.begin(), meas_s.points.end(),
                                     [&](const MeasuredPoint& q) { return contains(unsteady, q.slip); }),
                      meas_s.points.end());
  auto keep = [&](std::vector<double> v) {
    v.erase(std::remove_if(v.begin(), v.end(), [&](double s) { return contains(unsteady, s); }), v.end());
    return v;
  };
  S.slips_scored = keep(slips), S.fit_scored = keep(fit), S.held_scored = keep(held);
  const auto &slips_s = S.slips_scored, &fit_s = S.fit_scored, &held_s = S.held_scored;
  if (!unsteady.empty()) {
    std::string t = "left out of the scoring as not steady in the baseline (include_unsteady: true scores them):";
    for (double s : unsteady) t += " " + num(s);
    notes.push_back(t);
  }
  if (fit_s.empty())
    throw ConfigError(c.measured_path + ": no fit slip has a steady baseline (see the baseline cases' steady_note in " +
                      plan.out_dir + "); drive longer (rig.drive_time_s in " + c.baseline_path +
                      ") or set include_unsteady: true in the plan");
  const bool run_cands = S.candidates_run =
      c.candidates_if_fits ||
      !decide(meas_s, BR.base, BR.complete, slips_s, fit_s, held_s, {}, c.p_value, c.min_aic_gain, c.seed).fits;
  if (run_cands) {
    // The baseline's cases are finished and kept; their results (and which of them ran now) are
    // the first stage's.
    std::vector<VariantResult> all = runPlan(plan, *farm);
    std::copy(res.begin(), res.end(), all.begin());
    res = std::move(all);
  } else {
    res.resize(plan.variants.size());
    for (std::size_t v = base_vars.size(); v < res.size(); ++v) res[v].complete = false;  // no cases: not scored
    if (farm->root())
      std::cerr << "interlock diagnose: the baseline fits within noise; the candidates are not run "
                   "(candidates_if_fits: true runs them)\n";
  }
  // Every run that was asked for finished (candidates not run on purpose are not missing).
  S.all_done = std::all_of(res.begin(), res.begin() + (run_cands ? res.size() : base_vars.size()),
                           [](const VariantResult& v) { return v.complete; });
  S.runs_wall_s = t0.seconds();
  return S;
}

std::vector<CandidateInput> candidateInputs(const Simulation& s) {
  const auto& cands = s.cands;
  const auto& res = s.res;
  const auto& plan = s.plan;
  const auto& slips = s.slips;
  const double omega = s.omega;
  const bool run_cands = s.candidates_run;
  const Prediction& base = s.baseline.base;
  std::vector<CandidateInput> cin;
  for (const auto& cr : cands) {
    CandidateInput ci;
    ci.name = cr.name, ci.parameters = cr.parameters;
    ci.magnitudes = cr.def.magnitudes, ci.base_magnitude = cr.def.base_magnitude, ci.magnitude_name = cr.def.magnitude_name;
    ci.incomplete_note = " (see error.txt in " + plan.out_dir + ")";
    if (!run_cands) ci.not_run = "not run: the baseline fits within noise (candidates_if_fits: true runs it)";
    for (const auto& rv : cr.realisations) {
      // Each level is scored with its own realisations' mean and its own scatter (like with like:
      // a model scored with another's, smaller, variance would gain chi2 for nothing); a single
      // realisation borrows the baseline's per-run variance.
      bool done = true;
      for (int v : rv) done = done && res[v].complete;
      ci.levels.push_back(realisationPrediction(res, rv, slips, omega, &base)), ci.complete.push_back(done);
    }
    cin.push_back(ci);
  }
  return cin;
}

}  // namespace diag

using namespace diag;

Prediction realisationPrediction(const std::vector<VariantResult>& res, const std::vector<int>& vars,
                                 const std::vector<double>& slips, double omega, const Prediction* borrow) {
  const RealisationRuns R = realisationsOf(res, vars, slips, omega);
  if (R.dof > 0 || !borrow) return R.base;
  // One realisation: it cannot show its own scatter, so it takes the reference model's per-run
  // variance at each slip (never below its own within-run SE^2).
  Prediction p = R.base;
  p.dof = borrow->dof;  // the borrowed variance was estimated with the reference's degrees of freedom
  for (std::size_t i = 0; i < p.slip.size(); ++i) {
    const auto it = std::find_if(borrow->slip.begin(), borrow->slip.end(), [&](double x) { return near(x, p.slip[i]); });
    if (it == borrow->slip.end()) continue;
    const std::size_t j = it - borrow->slip.begin();
    p.var_dp[i] = std::max(p.var_dp[i], borrow->run_var_dp[j]);
    p.var_sink[i] = std::max(p.var_sink[i], borrow->run_var_sink[j]);
    if (j < borrow->run_var_tq.size()) p.var_tq[i] = std::max(p.var_tq[i], borrow->run_var_tq[j]);
    // The baseline's correlations at this slip, applied to the borrowed variances.
    auto rho = [&](const std::vector<double>& c, double va, double vb) {
      return j < c.size() && va > 0 && vb > 0 ? c[j] / std::sqrt(va * vb) : 0.0;
    };
    const double r01 = rho(borrow->cov_dp_sink, borrow->var_dp[j], borrow->var_sink[j]);
    const double r02 = rho(borrow->cov_dp_tq, borrow->var_dp[j], entry(borrow->var_tq, j));
    const double r12 = rho(borrow->cov_sink_tq, borrow->var_sink[j], entry(borrow->var_tq, j));
    p.cov_dp_sink[i] = r01 * std::sqrt(p.var_dp[i] * p.var_sink[i]);
    p.cov_dp_tq[i] = r02 * std::sqrt(p.var_dp[i] * p.var_tq[i]);
    p.cov_sink_tq[i] = r12 * std::sqrt(p.var_sink[i] * p.var_tq[i]);
  }
  return p;
}

}  // namespace interlock::studies
