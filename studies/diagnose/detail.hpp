// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Shared by the steps of `interlock diagnose` (diagnose.hpp): the residual algebra, the paired
/// metrics and their bootstrap, the realisations of a model, and what each step hands the next.
/// Internal to studies/diagnose/.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "bed/triaxial.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/text.hpp"
#include "studies/diagnose/diagnose.hpp"
#include "studies/sweep/farm.hpp"

namespace interlock::studies::diag {

inline bool near(double a, double b) { return std::abs(a - b) < 1e-9; }
inline bool contains(const std::vector<double>& v, double x) {
  return std::any_of(v.begin(), v.end(), [&](double y) { return near(x, y); });
}
inline std::string flowText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}
/// A number as a short YAML scalar ("0.48", not 0.47999999999999998).
inline std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
using util::fmt;
inline constexpr const char* kRegimes[3] = {"low", "intermediate", "high"};

/// The measured value and spread at a slip (the caller checked it exists).
inline const MeasuredPoint& at(const MeasuredData& m, double s) { return *m.at(s); }

/// Grain friction of a config during the wheel run (the override, else the bed's run value).
inline double runFriction(const WheelRunConfig& c) {
  return std::isfinite(c.rig.grain_contact.friction) ? c.rig.grain_contact.friction : c.bed_spec.run_friction;
}

/// The quantities a residual can have, in this order: DP [N], sinkage [m], torque [N m].
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
struct Use {
  bool q[3] = {true, true, false};
  int n() const { return q[0] + q[1] + q[2]; }
};
inline Use useOf(const MeasuredData& m) { return Use{{m.has_dp, m.has_sinkage, m.has_torque}}; }
/// How each quantity is named in reports, with the unit and the factor from SI to it.
struct Quantity {
  const char* name;
  const char* unit;
  double scale;
};
inline constexpr Quantity kQuantity[3] = {{"DP", "N", 1}, {"sinkage", "mm", 1e3}, {"torque", "N m", 1}};
inline V3 measOf(const MeasuredPoint& q) { return V3(q.dp_N, q.sinkage_m, q.torque_Nm); }
/// The measured mean's uncertainty (spread / sqrt(runs)) per quantity.
inline V3 measSeOf(const MeasuredData& m, const MeasuredPoint& q) {
  return V3(m.se(q.dp_sd_N), m.se(q.sinkage_sd_m), m.se(q.torque_sd_Nm));
}
inline double entry(const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : 0.0; }
inline V3 predOf(const Prediction& p, std::size_t i) { return V3(p.dp_N[i], p.sink_m[i], entry(p.tq_Nm, i)); }
/// Covariance of the prediction's mean at point i (its realisation noise): variances and, where the
/// realisations measured them, the correlations between the quantities.
inline M3 covOf(const Prediction& p, std::size_t i) {
  M3 c = M3::Zero();
  c(0, 0) = p.var_dp[i], c(1, 1) = p.var_sink[i], c(2, 2) = entry(p.var_tq, i);
  c(0, 1) = c(1, 0) = entry(p.cov_dp_sink, i);
  c(0, 2) = c(2, 0) = entry(p.cov_dp_tq, i);
  c(1, 2) = c(2, 1) = entry(p.cov_sink_tq, i);
  return c;
}
/// S = diag(se^2) + cov over the quantities in use, as its inverse W embedded in a 3x3 matrix
/// (zeros for the rest: chi2 of a residual r is then r' W r) and ln det S, the Gaussian
/// likelihood's normalisation. Models scored with their own variances are compared by
/// chi2 + ln det S, so a noisier model does not fit "better" merely by admitting more noise.
struct Weight {
  M3 W = M3::Zero();
  double logdet = 0;
};
Weight weightOf(const V3& se, const M3& cov, const Use& u);
/// A lower-triangular L with L L' = cov (used block; zero elsewhere): draws of correlated noise.
M3 choleskyOf(const M3& cov);
inline V3 gauss3(SeededGauss& g) {
  const double a = g(), b = g(), c = g();
  return V3(a, b, c);
}
/// A chi-square variate with `dof` degrees of freedom over dof (the relative scatter of a variance
/// estimated with that many degrees of freedom); 1 for dof <= 0 (taken as known).
double chi2Ratio(SeededGauss& g, int dof);
inline int regimeIndex(double s) { return regimeOf(s) == "low" ? 0 : regimeOf(s) == "intermediate" ? 1 : 2; }

/// One scored slip of a baseline (b) / candidate (c) pair: the data (m, its uncertainty mse), the
/// two means, their weights W = S^-1 and noise factors L (L L' = the model's covariance).
struct PairPoint {
  double slip;
  int regime;
  V3 m, mse, b, c;
  M3 Wb, Wc, Lb, Lc;
};
struct PairInput {
  std::vector<PairPoint> pts;
  Use use;
};
/// The pair metrics of baseline means b and candidate means c against data m (one entry per point
/// of p), every draw of the bootstrap going through this same function.
PairMetrics pairMetrics(const PairInput& p, const std::vector<V3>& m, const std::vector<V3>& b, const std::vector<V3>& c);
/// Observed metrics and their parametric-bootstrap standard deviations: the data redrawn within
/// their uncertainty, both predictions within their (correlated) realisation noise; seeded.
void bootstrapMetrics(const PairInput& p, std::uint64_t seed, PairMetrics& value, PairMetrics& sd);

/// p-value of `chi2_obs` under "the model is right", by parametric bootstrap: residuals drawn from
/// the data's uncertainty and the prediction's (correlated) noise, and both variances redrawn with
/// the degrees of freedom they were estimated with (the data's spreads: runs - 1 per row; the
/// prediction's realisation variance: its realisations' pooled dof), so an estimated variance is
/// not treated as known. With every variance known it is the chi-square tail.
double bootstrapP(const Prediction& p, const MeasuredData& m, const std::vector<double>& slips, double chi2_obs,
                  std::uint64_t seed, int draws = 4000);

/// Weights and noise factors of a prediction at the slips of `base` it shares (index into base).
struct ModelPts {
  std::vector<int> j;  ///< index into the model's own slips, per base slip (-1: absent)
  std::vector<V3> mean;
  std::vector<M3> W, L;
  std::vector<double> logdet;
};
ModelPts modelPts(const Prediction& base, const Prediction& p, const MeasuredData& m);

// A model's prediction from its realisations: their mean; their pooled scatter is that model's
// own noise (a single realisation scatters by that much).
struct RealisationRuns {
  Prediction base;
  double v_dp = 0, v_sk = 0, v_tq = 0;  ///< realisation variance of one run, pooled
  int dof = 0;                          ///< its degrees of freedom
  bool complete = false;                ///< every measured slip has a mean
  int realisations = 0;
};

RealisationRuns realisationsOf(const std::vector<VariantResult>& res, const std::vector<int>& vars,
                               const std::vector<double>& slips, double omega);

/// A candidate as planned into runs: per level its realisations' variants.
struct CandidateRun {
  std::string name;
  std::vector<int> variants;  ///< plan variant index per level (its first realisation)
  std::vector<std::vector<int>> realisations;  ///< per level: every realisation's variant
  std::vector<std::string> level_text;
  int parameters = 0;
  DiagnoseCandidate def;  ///< as planned (magnitudes)
};

/// Step 1, simulate: what ran, and the slips every model is scored on.
struct Simulation {
  MeasuredData meas;             ///< as read
  MeasuredData meas_scored;      ///< without the slips left out as unsteady
  WheelRunConfig base_cfg;
  std::vector<double> slips, fit, held;                       ///< measured; chosen on; held back
  std::vector<double> slips_scored, fit_scored, held_scored;  ///< the same without unsteady slips
  double omega = 0;
  SweepPlan plan;
  int replicates = 0;
  bool by_start_x = false;       ///< realisations by wheel start position (else by bed seed)
  std::vector<int> base_vars;    ///< the baseline's realisations (plan variants)
  std::vector<CandidateRun> cands;
  bool candidates_run = false;   ///< false: the baseline fitted, the candidates were not run
  std::vector<VariantResult> res;
  RealisationRuns baseline;      ///< the baseline's realisations summarised
  bool all_done = false;         ///< every run asked for finished
  double runs_wall_s = 0;
  std::vector<std::string> notes;
  std::unique_ptr<Farm> farm;
};
/// `t0` started with the command: runs_wall_s is the time to the end of the runs.
Simulation simulate(const DiagnoseConfig& c, const util::Stopwatch& t0);

/// Step 2, score: each candidate level's prediction from its own realisations.
std::vector<CandidateInput> candidateInputs(const Simulation& s);

/// Step 4, verify: the triaxial test of the baseline material and of the named cause's.
struct Verification {
  std::vector<bed::TriaxialResult> results;
  std::vector<std::string> labels;
  double wall_s = 0;
};
Verification verifyMaterial(const DiagnoseConfig& c, Simulation& s, const Decision& d);

/// Step 5, report: diagnosis.json, triaxial.csv, the plots, diagnosis.md (also on stdout).
/// `t0` started with the command (the cost figures).
void report(const DiagnoseConfig& c, const Simulation& s, const Decision& d, const Verification& v,
            const util::Stopwatch& t0);

}  // namespace interlock::studies::diag
