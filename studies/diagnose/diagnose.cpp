// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/diagnose/diagnose.hpp"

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

#include <Eigen/Dense>

#include "bed/bedfile.hpp"
#include "bed/triaxial.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "studies/plots/run_plot.hpp"
#include "studies/run/bed_study.hpp"
#include "studies/run/triaxial_study.hpp"

namespace interlock::studies {

using nlohmann::json;
using yamlcheck::ConfigError;
using yamlcheck::Reader;
using yamlcheck::relativeTo;
namespace fs = std::filesystem;

namespace {

bool near(double a, double b) { return std::abs(a - b) < 1e-9; }
bool contains(const std::vector<double>& v, double x) {
  return std::any_of(v.begin(), v.end(), [&](double y) { return near(x, y); });
}
std::string flowText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}
/// A number as a short YAML scalar ("0.48", not 0.47999999999999998).
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}
const char* kRegimes[3] = {"low", "intermediate", "high"};

// Regularised lower incomplete gamma P(a, x) by its series, upper Q by Lentz's continued
// fraction (each where it converges fast).
double gammaP(double a, double x) {
  if (x <= 0) return 0;
  const double lg = std::lgamma(a);
  if (x < a + 1) {
    double sum = 1 / a, term = sum;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return sum * std::exp(-x + a * std::log(x) - lg);
  }
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-15) break;
  }
  return 1 - std::exp(-x + a * std::log(x) - lg) * h;
}

/// The measured value and spread at a slip (the caller checked it exists).
const MeasuredPoint& at(const MeasuredData& m, double s) { return *m.at(s); }

/// Grain friction of a config during the wheel run (the override, else the bed's run value).
double runFriction(const WheelRunConfig& c) {
  return std::isfinite(c.rig.grain_contact.friction) ? c.rig.grain_contact.friction : c.bed_spec.run_friction;
}

/// The triaxial test of a wheel config's bed material (its grains, its run-time contact law).
bed::TriaxialSpec triaxialOf(const WheelRunConfig& c, const DiagnoseConfig& d, const std::string& name) {
  bed::TriaxialSpec s = presetTriaxial("quick");
  s.name = name;
  s.grain = c.bed_spec.grain;
  s.material = c.bed_spec.material;
  s.shear_modulus_Pa = c.bed_spec.shear_modulus_Pa;
  s.friction = runFriction(c);
  const auto& g = c.rig.grain_contact;
  if (std::isfinite(g.rolling_friction)) s.material.rolling_friction = g.rolling_friction;
  if (std::isfinite(g.rolling_damping)) s.material.rolling_damping = g.rolling_damping;
  if (std::isfinite(g.cohesion_Jm3)) s.material.cohesion_Jm3 = g.cohesion_Jm3;
  s.grains = d.triaxial_grains;
  s.max_strain = d.triaxial_max_strain;
  s.confining_Pa = d.triaxial_confining_Pa;
  s.seed = c.bed_spec.seed;
  s.threads = 1;
  return s;
}

/// The quantities a residual can have, in this order: DP [N], sinkage [m], torque [N m].
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
struct Use {
  bool q[3] = {true, true, false};
  int n() const { return q[0] + q[1] + q[2]; }
};
Use useOf(const MeasuredData& m) { return Use{{m.has_dp, m.has_sinkage, m.has_torque}}; }
/// How each quantity is named in reports, with the unit and the factor from SI to it.
struct Quantity {
  const char* name;
  const char* unit;
  double scale;
};
constexpr Quantity kQuantity[3] = {{"DP", "N", 1}, {"sinkage", "mm", 1e3}, {"torque", "N m", 1}};
V3 measOf(const MeasuredPoint& q) { return V3(q.dp_N, q.sinkage_m, q.torque_Nm); }
/// The measured mean's uncertainty (spread / sqrt(runs)) per quantity.
V3 measSeOf(const MeasuredData& m, const MeasuredPoint& q) {
  return V3(m.se(q.dp_sd_N), m.se(q.sinkage_sd_m), m.se(q.torque_sd_Nm));
}
double entry(const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : 0.0; }
V3 predOf(const Prediction& p, std::size_t i) { return V3(p.dp_N[i], p.sink_m[i], entry(p.tq_Nm, i)); }
/// Covariance of the prediction's mean at point i (its realisation noise): variances and, where the
/// realisations measured them, the correlations between the quantities.
M3 covOf(const Prediction& p, std::size_t i) {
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
Weight weightOf(const V3& se, const M3& cov, const Use& u) {
  int idx[3], k = 0;
  for (int q = 0; q < 3; ++q)
    if (u.q[q]) idx[k++] = q;
  Weight w;
  if (k == 0) return w;
  Eigen::MatrixXd S(k, k);
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) S(a, b) = cov(idx[a], idx[b]) + (a == b ? se(idx[a]) * se(idx[a]) : 0.0);
  const Eigen::MatrixXd Si = S.inverse();
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) w.W(idx[a], idx[b]) = Si(a, b);
  w.logdet = std::log(std::max(S.determinant(), 1e-300));
  return w;
}
/// A lower-triangular L with L L' = cov (used block; zero elsewhere): draws of correlated noise.
M3 choleskyOf(const M3& cov) {
  M3 c = cov;
  for (int q = 0; q < 3; ++q)
    if (!(c(q, q) > 0)) c.row(q).setZero(), c.col(q).setZero(), c(q, q) = 0;
  Eigen::LDLT<M3> ldlt(c);
  M3 L = ldlt.matrixL();
  const V3 d = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
  return ldlt.transpositionsP().transpose() * L * d.asDiagonal();
}
V3 gauss3(SeededGauss& g) {
  const double a = g(), b = g(), c = g();
  return V3(a, b, c);
}
/// A chi-square variate with `dof` degrees of freedom over dof (the relative scatter of a variance
/// estimated with that many degrees of freedom); 1 for dof <= 0 (taken as known).
double chi2Ratio(SeededGauss& g, int dof) {
  if (dof <= 0) return 1;
  if (dof > 200) return std::max(1e-6, 1 + std::sqrt(2.0 / dof) * g());
  double s = 0;
  for (int k = 0; k < dof; ++k) {
    const double z = g();
    s += z * z;
  }
  return std::max(1e-6, s / dof);
}
int regimeIndex(double s) { return regimeOf(s) == "low" ? 0 : regimeOf(s) == "intermediate" ? 1 : 2; }

/// Pair metrics of a baseline (b) and a candidate (c) against the data (m), in a fixed order, so
/// the observed values and every bootstrap draw go through the same code. Each model's residual
/// is weighted by its own W (the data's uncertainty plus that model's realisation noise).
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
std::vector<double> pairMetrics(const PairInput& p, const std::vector<V3>& m, const std::vector<V3>& b,
                                const std::vector<V3>& c) {
  std::vector<double> out(kOverall + 18, 0.0);
  double sdb = 0, sdc = 0, ssb = 0, ssc = 0, xb = 0, xc = 0;
  double rsdb[3] = {0}, rsdc[3] = {0}, rssb[3] = {0}, rssc[3] = {0}, rxb[3] = {0}, rxc[3] = {0};
  int rn[3] = {0};
  const std::size_t n = p.pts.size();
  for (std::size_t i = 0; i < n; ++i) {
    const PairPoint& q = p.pts[i];
    const V3 eb = b[i] - m[i], ec = c[i] - m[i];
    const double chib = eb.dot(q.Wb * eb), chic = ec.dot(q.Wc * ec);
    // RMSE of the quantities the data have (a quantity the data lack has no residual).
    const double eb0 = p.use.q[0] ? eb(0) : 0, ec0 = p.use.q[0] ? ec(0) : 0;
    const double kb = p.use.q[1] ? eb(1) : 0, kc = p.use.q[1] ? ec(1) : 0;
    sdb += eb0 * eb0, sdc += ec0 * ec0, ssb += kb * kb, ssc += kc * kc, xb += chib, xc += chic;
    const int r = q.regime;
    rsdb[r] += eb0 * eb0, rsdc[r] += ec0 * ec0, rssb[r] += kb * kb, rssc[r] += kc * kc, rxb[r] += chib, rxc[r] += chic;
    ++rn[r];
  }
  if (n == 0) return out;
  out[RMSE_DP_B] = std::sqrt(sdb / n), out[RMSE_DP_C] = std::sqrt(sdc / n);
  out[RMSE_SK_B] = std::sqrt(ssb / n), out[RMSE_SK_C] = std::sqrt(ssc / n);
  out[CHI2_B] = xb, out[CHI2_C] = xc;
  out[GAIN] = xb > 0 ? 1 - std::sqrt(xc / xb) : 0;
  out[GAIN_DP] = out[RMSE_DP_B] - out[RMSE_DP_C];
  out[GAIN_SK] = out[RMSE_SK_B] - out[RMSE_SK_C];
  for (int r = 0; r < 3; ++r) {
    if (rn[r] == 0) continue;
    double* o = &out[kOverall + 6 * r];
    o[0] = std::sqrt(rsdb[r] / rn[r]), o[1] = std::sqrt(rsdc[r] / rn[r]);
    o[2] = std::sqrt(rssb[r] / rn[r]), o[3] = std::sqrt(rssc[r] / rn[r]);
    o[4] = rxb[r], o[5] = rxc[r];
  }
  return out;
}

/// Observed metrics and their parametric-bootstrap standard deviations: the data redrawn within
/// their uncertainty, both predictions within their (correlated) realisation noise; seeded.
void bootstrap(const PairInput& p, std::uint64_t seed, std::vector<double>& value, std::vector<double>& sd) {
  const std::size_t n = p.pts.size();
  std::vector<V3> m(n), b(n), c(n);
  for (std::size_t i = 0; i < n; ++i) m[i] = p.pts[i].m, b[i] = p.pts[i].b, c[i] = p.pts[i].c;
  value = pairMetrics(p, m, b, c);
  const int draws = 2000;
  std::vector<double> s1(value.size(), 0.0), s2(value.size(), 0.0);
  SeededGauss g(seed);
  for (int k = 0; k < draws; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const PairPoint& q = p.pts[i];
      m[i] = q.m + q.mse.cwiseProduct(gauss3(g));
      b[i] = q.b + q.Lb * gauss3(g);
      c[i] = q.c + q.Lc * gauss3(g);
    }
    const auto v = pairMetrics(p, m, b, c);
    for (std::size_t j = 0; j < v.size(); ++j) s1[j] += v[j], s2[j] += v[j] * v[j];
  }
  sd.assign(value.size(), 0.0);
  for (std::size_t j = 0; j < value.size(); ++j) {
    const double mean = s1[j] / draws;
    sd[j] = std::sqrt(std::max(0.0, s2[j] / draws - mean * mean));
  }
}

struct CandidateRun {
  std::string name;
  std::vector<int> variants;  ///< plan variant index per level (its first realisation)
  std::vector<std::vector<int>> realisations;  ///< per level: every realisation's variant
  std::vector<std::string> level_text;
  int parameters = 0;
  DiagnoseCandidate def;  ///< as planned (magnitudes)
};


}  // namespace

std::string regimeOf(double s) {
  if (s < 0.3 - 1e-9) return "low";
  if (s <= 0.6 + 1e-9) return "intermediate";
  return "high";
}

double chi2Survival(double x, int k) {
  if (k <= 0) return 1;
  if (!(x > 0)) return 1;
  return std::clamp(1 - gammaP(0.5 * k, 0.5 * x), 0.0, 1.0);
}

Score scoreOf(const Prediction& p, const MeasuredData& m, const std::vector<double>& slips) {
  Score s;
  const Use u = useOf(m);
  double sdp = 0, ssk = 0, stq = 0, rdp = 0, rsk = 0, rtq = 0;
  int np = 0;
  for (std::size_t i = 0; i < p.slip.size(); ++i) {
    const MeasuredPoint* q = m.at(p.slip[i]);
    if (!q || (!slips.empty() && !contains(slips, p.slip[i]))) continue;
    const V3 e = predOf(p, i) - measOf(*q);
    const Weight w = weightOf(measSeOf(m, *q), covOf(p, i), u);
    s.chi2 += e.dot(w.W * e);
    s.logdet += w.logdet;
    if (u.q[0]) sdp += e(0) * e(0), rdp += e(0);
    if (u.q[1]) ssk += e(1) * e(1), rsk += e(1);
    if (u.q[2]) stq += e(2) * e(2), rtq += e(2);
    ++np;
  }
  s.n = u.n() * np;
  if (np > 0) {
    s.rmse_dp_N = std::sqrt(sdp / np), s.rmse_sinkage_m = std::sqrt(ssk / np), s.rmse_torque_Nm = std::sqrt(stq / np);
    s.mean_dp_resid_N = rdp / np, s.mean_sink_resid_m = rsk / np, s.mean_torque_resid_Nm = rtq / np;
  }
  return s;
}

namespace {
/// The grain_contact parameter every level of `d` sets alone, with its values and the baseline's
/// (rolling_friction, cohesion_Jm3, friction): then the magnitude can be fitted continuously.
void inferMagnitudes(DiagnoseCandidate& d, const WheelRunConfig& b) {
  d.magnitudes.clear(), d.magnitude_name.clear();
  std::string key;
  std::vector<double> v;
  for (const auto& l : d.levels) {
    if (!l.IsMap() || l.size() != 1 || !l["grain_contact"] || !l["grain_contact"].IsMap() || l["grain_contact"].size() != 1)
      return;
    const auto kv = *l["grain_contact"].begin();
    const std::string k = kv.first.as<std::string>();
    if (!key.empty() && k != key) return;
    key = k;
    try {
      v.push_back(kv.second.as<double>());
    } catch (const std::exception&) {
      return;
    }
  }
  const auto& g = b.rig.grain_contact;
  const auto& mat = b.bed_spec.material;
  double base = std::numeric_limits<double>::quiet_NaN();
  if (key == "rolling_friction") base = std::isfinite(g.rolling_friction) ? g.rolling_friction : mat.rolling_friction;
  else if (key == "cohesion_Jm3") base = std::isfinite(g.cohesion_Jm3) ? g.cohesion_Jm3 : mat.cohesion_Jm3;
  else if (key == "friction") base = runFriction(b);
  else return;
  d.magnitude_name = "grain_contact." + key, d.magnitudes = v, d.base_magnitude = base;
}
}  // namespace

std::vector<DiagnoseCandidate> defaultCandidates(const WheelRunConfig& b) {
  std::vector<DiagnoseCandidate> out;
  const bool spec = b.bed_file.empty();  // a bed file cannot be re-made with other grains
  if (spec && b.bed_spec.grain.kind != bed::GrainKind::Polyhedron) {
    // Angular grains at the same volume-equivalent size and target packing; half the step, since
    // the stiff wheel crushes corners (a polyhedron overlapped 0.54 d at the bed's step in the
    // quick shape comparison).
    YAML::Node s;
    s["bed"]["grain"]["shape"] = "polyhedron";
    s["rig"]["dt_scale"] = num(0.5 * b.rig.dt_scale);
    out.push_back({"polyhedral-grains", {s}, 0});
  }
  if (spec && b.bed_spec.grain.size.kind == "mono") {
    // d_max / d_min = 2 about the same median: Johnson et al.'s "broader size distribution".
    YAML::Node s;
    s["bed"]["grain"]["distribution"] = "uniform";
    s["bed"]["grain"]["spread"] = num(2.0);
    // The largest class must fit a layer twice (BedSpec::validate): fewer, thicker layers if not.
    bed::SizeDistribution wide = b.bed_spec.grain.size;
    wide.kind = "uniform", wide.spread = 2.0;
    const double d_max = wide.classDiameters().back();
    const int layers = std::max(1, std::min(b.bed_spec.layers, static_cast<int>(std::floor(b.bed_spec.depth_m / (2 * d_max)))));
    if (layers != b.bed_spec.layers) s["bed"]["bed"]["layers"] = layers;
    out.push_back({"size-distribution", {s}, 0});
  }
  {
    DiagnoseCandidate c{"rolling-resistance", {}, 1};
    const double mr = std::isfinite(b.rig.grain_contact.rolling_friction) ? b.rig.grain_contact.rolling_friction
                                                                          : b.bed_spec.material.rolling_friction;
    for (double v : mr < 0.05 ? std::vector<double>{0.1, 0.3} : std::vector<double>{std::min(1.0, 2 * mr), std::min(1.0, 4 * mr)}) {
      YAML::Node s;
      s["grain_contact"]["rolling_friction"] = num(v);
      c.levels.push_back(s);
    }
    out.push_back(c);
  }
  {
    // Cohesion energy density as a fraction of the grains' Young's modulus: the SJKR force
    // 2 pi k R* delta over the Hertz force (4/3) E* sqrt(R*) delta^1.5 is
    // 3 pi k sqrt(R*) / (2 E* sqrt(delta)), so k / E fixes it at a given relative overlap,
    // whatever the grain size and stiffness.
    const double nu = b.bed_spec.material.nu;
    const double E = b.bed_spec.material.E_Pa > 0 ? b.bed_spec.material.E_Pa : 2 * b.bed_spec.shear_modulus_Pa * (1 + nu);
    DiagnoseCandidate c{"cohesion", {}, 1};
    for (double f : {0.004, 0.016}) {
      YAML::Node s;
      s["grain_contact"]["cohesion_Jm3"] = num(f * E);
      c.levels.push_back(s);
    }
    out.push_back(c);
  }
  {
    const double mu = runFriction(b);
    DiagnoseCandidate c{"refit", {}, 1};
    for (double f : {0.6, 1.4}) {
      YAML::Node s;
      s["grain_contact"]["friction"] = num(std::min(1.5, f * mu));
      c.levels.push_back(s);
    }
    out.push_back(c);
  }
  for (auto& d : out) inferMagnitudes(d, b);
  return out;
}

DiagnoseConfig loadDiagnoseConfig(const std::string& measured, const std::string& baseline, const std::string& plan) {
  DiagnoseConfig c;
  c.measured_path = measured;
  c.baseline_path = baseline;
  c.plan_path = plan;
  const MeasuredData m = readMeasured(measured);
  const WheelRunConfig base_cfg = loadWheelConfig(baseline);  // a bad baseline is named before anything runs
  if (plan.empty()) {
    c.candidate_replicates = c.replicates;
    return c;
  }
  const Reader r = Reader::load(plan);
  r.onlyKeys({"fit_slips", "replicates", "replicate_by", "candidate_replicates", "candidates", "candidates_if_fits", "triaxial", "p_value", "min_aic_gain", "seed", "include_unsteady", "runs_dir", "output", "jobs",
              "threads"});
  if (r.has("fit_slips")) {
    c.fit_slips = r.numbers("fit_slips", -0.999, 1, "(slip)");
    for (double s : c.fit_slips)
      if (!m.at(s)) r.fail("fit_slips", "slip " + std::to_string(s) + " is not in the measured data " + measured);
  }
  c.replicates = static_cast<int>(r.number("replicates", 1, 8, "(realisations of the baseline)", c.replicates));
  c.candidate_replicates = static_cast<int>(
      r.number("candidate_replicates", 1, 8, "(realisations of each candidate level)", c.replicates));
  if (r.has("replicate_by")) {
    const std::string b = r.text("replicate_by");
    if (b != "bed-seed" && b != "start-x") r.fail("replicate_by", "'" + b + "' is unknown; use bed-seed or start-x");
    c.replicate_by_start_x = b == "start-x";
  }
  if (r.has("candidates")) {
    c.candidates_given = true;
    const YAML::Node& cs = r.node()["candidates"];
    if (!cs.IsSequence() || cs.size() == 0)
      r.fail("candidates", "give a list of {name: NAME, levels: [{...overrides...}, ...]}");
    for (std::size_t k = 0; k < cs.size(); ++k) {
      const std::string where = "candidates." + std::to_string(k);
      if (!cs[k].IsMap()) r.fail(where, "expected {name: NAME, levels: [{...}, ...]} or {name: NAME, set: {...}}");
      const Reader v(r.file(), cs[k], where + ".");
      v.onlyKeys({"name", "levels", "set", "parameters"});
      DiagnoseCandidate d;
      d.name = v.text("name");
      if (d.name.empty() || d.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos ||
          d.name.rfind("baseline", 0) == 0)
        v.fail("name", "'" + d.name + "' must be lower-case letters, digits and '-' (e.g. rolling-resistance), not baseline*");
      for (const auto& o : c.candidates)
        if (o.name == d.name) v.fail("name", "'" + d.name + "' names two candidates");
      if (v.has("levels") == v.has("set")) v.fail("levels", "give either levels: [{...}, ...] or set: {...}");
      if (v.has("set")) {
        if (!cs[k]["set"].IsMap()) v.fail("set", "expected a map of overrides of the baseline config");
        d.levels.push_back(cs[k]["set"]);
      } else {
        const YAML::Node& ls = cs[k]["levels"];
        if (!ls.IsSequence() || ls.size() == 0) v.fail("levels", "expected a non-empty list of override maps");
        for (std::size_t j = 0; j < ls.size(); ++j) {
          if (!ls[j].IsMap()) v.fail("levels." + std::to_string(j), "expected a map of overrides of the baseline config");
          d.levels.push_back(ls[j]);
        }
      }
      d.parameters = static_cast<int>(v.number("parameters", 0, 10, "(fitted parameters)", d.levels.size() > 1 ? 1 : 0));
      inferMagnitudes(d, base_cfg);
      c.candidates.push_back(d);
    }
  }
  if (r.has("candidates_if_fits")) {
    const std::string s = r.text("candidates_if_fits");
    if (s != "false" && s != "true") r.fail("candidates_if_fits", "give true or false");
    c.candidates_if_fits = s == "true";
  }
  c.include_unsteady = r.flag("include_unsteady", c.include_unsteady);
  if (r.has("triaxial")) {
    const YAML::Node& t = r.node()["triaxial"];
    if (t.IsScalar()) {
      const std::string s = r.text("triaxial");
      if (s != "false" && s != "true") r.fail("triaxial", "give false, true or {grains: N, max_strain: E, confining_kPa: P}");
      c.triaxial = s == "true";
    } else {
      const Reader t2 = r.child("triaxial");
      t2.onlyKeys({"grains", "max_strain", "confining_kPa"});
      c.triaxial_grains = static_cast<int>(t2.number("grains", 20, 100000, "(count)", c.triaxial_grains));
      c.triaxial_max_strain = t2.number("max_strain", 0.01, 0.5, "(axial strain)", c.triaxial_max_strain);
      c.triaxial_confining_Pa = 1e3 * t2.number("confining_kPa", 0.01, 1e4, "kPa", 1e-3 * c.triaxial_confining_Pa);
    }
  }
  c.p_value = r.number("p_value", 1e-6, 0.5, "(probability)", c.p_value);
  c.min_aic_gain = r.number("min_aic_gain", 0, 1e3, "(chi2 units)", c.min_aic_gain);
  c.seed = static_cast<std::uint64_t>(r.number("seed", 0, 9.0e15, "(integer)", static_cast<double>(c.seed)));
  if (r.has("runs_dir")) c.runs_dir = relativeTo(plan, r.text("runs_dir"));
  readFarmKeys(r, plan, c.out_dir, c.jobs, c.threads);
  return c;
}

namespace {

/// p-value of `chi2_obs` under "the model is right", by parametric bootstrap: residuals drawn from
/// the data's uncertainty and the prediction's (correlated) noise, and both variances redrawn with
/// the degrees of freedom they were estimated with (the data's spreads: runs - 1 per row; the
/// prediction's realisation variance: its realisations' pooled dof), so an estimated variance is
/// not treated as known. With every variance known it is the chi-square tail.
double bootstrapP(const Prediction& p, const MeasuredData& m, const std::vector<double>& slips, double chi2_obs,
                  std::uint64_t seed, int draws = 4000) {
  const Use u = useOf(m);
  struct Pt {
    V3 mse;
    M3 cov, L;
  };
  std::vector<Pt> pts;
  for (std::size_t i = 0; i < p.slip.size(); ++i) {
    const MeasuredPoint* q = m.at(p.slip[i]);
    if (!q || (!slips.empty() && !contains(slips, p.slip[i]))) continue;
    Pt t;
    t.mse = measSeOf(m, *q), t.cov = covOf(p, i);
    M3 total = t.cov;
    for (int k = 0; k < 3; ++k) total(k, k) += t.mse(k) * t.mse(k);
    t.L = choleskyOf(total);
    pts.push_back(t);
  }
  if (pts.empty()) return 1;
  const int dof_m = m.runs >= 2 ? m.runs - 1 : 0;
  SeededGauss g(seed);
  int hit = 0;
  for (int k = 0; k < draws; ++k) {
    const double fp = chi2Ratio(g, p.dof);  // one pooled estimate for the whole prediction
    double x = 0;
    for (const Pt& t : pts) {
      const V3 r = t.L * gauss3(g);
      V3 se = t.mse;
      for (int q = 0; q < 3; ++q) se(q) *= std::sqrt(chi2Ratio(g, dof_m));
      x += r.dot(weightOf(se, t.cov * fp, u).W * r);
    }
    hit += x >= chi2_obs;
  }
  return (1.0 + hit) / (draws + 1.0);
}

/// Weights and noise factors of a prediction at the slips of `base` it shares (index into base).
struct ModelPts {
  std::vector<int> j;  ///< index into the model's own slips, per base slip (-1: absent)
  std::vector<V3> mean;
  std::vector<M3> W, L;
  std::vector<double> logdet;
};
ModelPts modelPts(const Prediction& base, const Prediction& p, const MeasuredData& m) {
  ModelPts M;
  const Use u = useOf(m);
  for (std::size_t i = 0; i < base.slip.size(); ++i) {
    const auto it = std::find_if(p.slip.begin(), p.slip.end(), [&](double x) { return near(x, base.slip[i]); });
    const MeasuredPoint* q = m.at(base.slip[i]);
    if (it == p.slip.end() || !q) {
      M.j.push_back(-1), M.mean.push_back(V3::Zero()), M.W.push_back(M3::Zero()), M.L.push_back(M3::Zero());
      M.logdet.push_back(0);
      continue;
    }
    const std::size_t j = it - p.slip.begin();
    M.j.push_back(static_cast<int>(j)), M.mean.push_back(predOf(p, j));
    const M3 cov = covOf(p, j);
    const Weight w = weightOf(measSeOf(m, *q), cov, u);
    M.W.push_back(w.W), M.L.push_back(choleskyOf(cov)), M.logdet.push_back(w.logdet);
  }
  return M;
}

}  // namespace

namespace {
/// a + t (b - a), elementwise over every per-slip vector of two predictions on the same slips.
Prediction lerpPrediction(const Prediction& a, const Prediction& b, double t) {
  Prediction p = a;
  auto mix = [&](std::vector<double>& x, const std::vector<double>& y) {
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) x[i] += t * (y[i] - x[i]);
  };
  mix(p.dp_N, b.dp_N), mix(p.sink_m, b.sink_m), mix(p.tq_Nm, b.tq_Nm);
  mix(p.var_dp, b.var_dp), mix(p.var_sink, b.var_sink), mix(p.var_tq, b.var_tq);
  mix(p.cov_dp_sink, b.cov_dp_sink), mix(p.cov_dp_tq, b.cov_dp_tq), mix(p.cov_sink_tq, b.cov_sink_tq);
  mix(p.run_var_dp, b.run_var_dp), mix(p.run_var_sink, b.run_var_sink), mix(p.run_var_tq, b.run_var_tq);
  for (std::size_t i = 0; i < p.steady.size() && i < b.steady.size(); ++i) p.steady[i] = p.steady[i] && b.steady[i];
  for (std::size_t i = 0; i < p.runs.size() && i < b.runs.size(); ++i) p.runs[i] = std::min(p.runs[i], b.runs[i]);
  p.dof = std::min(a.dof, b.dof);
  return p;
}
/// Same slips in the same order: the interpolation is meaningful.
bool sameSlips(const Prediction& a, const Prediction& b) {
  if (a.slip.size() != b.slip.size()) return false;
  for (std::size_t i = 0; i < a.slip.size(); ++i)
    if (!near(a.slip[i], b.slip[i])) return false;
  return true;
}
}  // namespace

MagnitudeFit fitMagnitude(const std::vector<std::pair<double, const Prediction*>>& nodes_in, const MeasuredData& m,
                          const std::vector<double>& fit) {
  MagnitudeFit F;
  auto nodes = nodes_in;
  std::sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (nodes.size() < 2) return F;
  for (std::size_t k = 1; k < nodes.size(); ++k)
    if (!sameSlips(*nodes[0].second, *nodes[k].second) || !(nodes[k].first > nodes[k - 1].first)) return F;
  auto at = [&](double x) {
    std::size_t k = 1;
    while (k + 1 < nodes.size() && x > nodes[k].first) ++k;
    const double t = (x - nodes[k - 1].first) / (nodes[k].first - nodes[k - 1].first);
    return lerpPrediction(*nodes[k - 1].second, *nodes[k].second, std::clamp(t, 0.0, 1.0));
  };
  const double lo = nodes.front().first, hi = nodes.back().first;
  const int n = 400;
  std::vector<double> x(n + 1), obj(n + 1);
  int best = 0;
  for (int i = 0; i <= n; ++i) {
    x[i] = lo + (hi - lo) * i / n;
    const Score s = scoreOf(at(x[i]), m, fit);
    obj[i] = s.chi2 + s.logdet;
    if (obj[i] < obj[best]) best = i;
  }
  F.ok = true;
  F.value = x[best];
  // The 68 % interval of one parameter: where -2 ln L is within 1 of its minimum, around it.
  int a = best, b = best;
  while (a > 0 && obj[a - 1] <= obj[best] + 1) --a;
  while (b < n && obj[b + 1] <= obj[best] + 1) ++b;
  F.lo = x[a], F.hi = x[b];
  F.at_edge = a == 0 || b == n;
  F.pred = at(F.value);
  return F;
}

double chi2Quantile(double p_upper, int k) {
  if (k <= 0) return 0;
  double lo = 0, hi = std::max(10.0, 4.0 * k);
  while (chi2Survival(hi, k) > p_upper) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-10 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi2Survival(mid, k) > p_upper ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Decision decide(const MeasuredData& meas, const Prediction& base, bool base_complete, const std::vector<double>& slips,
                const std::vector<double>& fit, const std::vector<double>& held, const std::vector<CandidateInput>& cands,
                double p_value, double min_aic_gain, std::uint64_t seed) {
  Decision D;
  Score &b_all = D.b_all, &b_fit = D.b_fit, &b_held = D.b_held;
  b_all = scoreOf(base, meas, {}), b_fit = scoreOf(base, meas, fit), b_held = scoreOf(base, meas, held);
  D.p_chi2 = chi2Survival(b_all.chi2, b_all.n);
  D.p_base = bootstrapP(base, meas, {}, b_all.chi2, seed);
  D.fits = base_complete && D.p_base > p_value;
  const bool fits = D.fits;
  // Where the misfit is: the regime with the largest share of the baseline's chi2.
  double* rchi = D.regime_chi2;
  std::vector<double>* rs = D.regime_slips;
  for (double s : slips) rs[regimeIndex(s)].push_back(s);
  int& worst = D.worst;
  for (int r = 0; r < 3; ++r) {
    if (rs[r].empty()) continue;
    rchi[r] = scoreOf(base, meas, rs[r]).chi2;
    if (worst < 0 || rchi[r] > rchi[worst]) worst = r;
  }
  const Use use = useOf(meas);
  const ModelPts B = modelPts(base, base, meas);
  // The smallest uniform shift of each measured quantity that would, on average, lift chi2 to
  // the p_value threshold: E[chi2] = n + delta^2 sum_i W_i(q, q).
  {
    const double crit = chi2Quantile(p_value, b_all.n);
    for (int q = 0; q < 3; ++q) {
      double w = 0;
      for (std::size_t i = 0; i < B.j.size(); ++i) w += B.W[i](q, q);
      D.detectable[q] = use.q[q] && w > 0 ? std::sqrt(std::max(0.0, crit - b_all.n) / w) : 0.0;
    }
  }

  // Pair inputs of the baseline and a prediction on the slips both have.
  auto pairOf = [&](const Prediction& cp) {
    PairInput P;
    P.use = use;
    const ModelPts C = modelPts(base, cp, meas);
    for (std::size_t i = 0; i < base.slip.size(); ++i) {
      if (C.j[i] < 0 || B.j[i] < 0) continue;
      const MeasuredPoint& q = at(meas, base.slip[i]);
      P.pts.push_back({base.slip[i], regimeIndex(base.slip[i]), measOf(q), measSeOf(meas, q), B.mean[i], C.mean[i],
                       B.W[i], C.W[i], B.L[i], C.L[i]});
    }
    return P;
  };
  bootstrap(pairOf(base), seed + 1, D.base_metric, D.base_sd);

  // Candidates: the level that fits the fit slips best, then scored everywhere.
  std::vector<CandidateScore>& scores = D.scores;
  scores.resize(cands.size());
  const double aic_base = b_all.chi2 + b_all.logdet;  // -2 ln L up to a constant
  for (std::size_t k = 0; k < cands.size(); ++k) {
    auto& S = scores[k];
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < cands[k].levels.size(); ++j) {
      const bool done = cands[k].complete[j];
      // -2 ln L on the fit slips (chi2 + ln det S), as the magnitude fit and the selection null use.
      const Score sf = done ? scoreOf(cands[k].levels[j], meas, fit) : Score{};
      const double x = done ? sf.chi2 + sf.logdet : std::numeric_limits<double>::quiet_NaN();
      S.chi2_fit_levels.push_back(done ? sf.chi2 : x);
      if (done && x < best) best = x, S.best_level = static_cast<int>(j), S.pred = cands[k].levels[j];
    }
    S.complete = S.best_level >= 0;
    if (!S.complete) continue;
    // A magnitude fitted continuously, when the candidate says which parameter its levels set
    // and every level finished: the baseline (at its own value, when known) and the levels are
    // the nodes; the level nearest the fitted value names the runs reported.
    const auto& mg = cands[k].magnitudes;
    if (cands[k].parameters >= 1 && mg.size() == cands[k].levels.size() && mg.size() >= 1 &&
        std::all_of(cands[k].complete.begin(), cands[k].complete.end(), [](char c) { return c != 0; })) {
      std::vector<std::pair<double, const Prediction*>> nodes;
      if (std::isfinite(cands[k].base_magnitude)) nodes.push_back({cands[k].base_magnitude, &base});
      for (std::size_t j = 0; j < mg.size(); ++j) nodes.push_back({mg[j], &cands[k].levels[j]});
      S.magnitude = fitMagnitude(nodes, meas, fit);
      if (S.magnitude.ok) {
        S.pred = S.magnitude.pred;
        for (std::size_t j = 0; j < mg.size(); ++j)
          if (std::abs(mg[j] - S.magnitude.value) < std::abs(mg[S.best_level] - S.magnitude.value)) S.best_level = static_cast<int>(j);
      }
    }
    S.fit = scoreOf(S.pred, meas, fit), S.held = scoreOf(S.pred, meas, held), S.all = scoreOf(S.pred, meas, {});
    S.aic_gain = aic_base - (S.all.chi2 + S.all.logdet + 2 * cands[k].parameters);
    bootstrap(pairOf(S.pred), seed + 2 + k, S.metric, S.metric_sd);
    S.where_ok = worst < 0 || S.metric[kOverall + 6 * worst + 5] < S.metric[kOverall + 6 * worst + 4];
  }

  // Selection: the best AIC gain that the same candidates would reach if none had any effect.
  // Each inert candidate level is the baseline's mean plus that level's own realisation noise,
  // the baseline is redrawn within its own, each inert candidate keeps its best level on the fit
  // slips (as the real ones do), and the best of them is recorded: the best of k is biased upward,
  // and a named cause must beat what that bias alone reaches 95 % of the time.
  {
    std::vector<std::vector<ModelPts>> lv(cands.size());
    bool any = false;
    for (std::size_t k = 0; k < cands.size(); ++k)
      if (scores[k].complete)
        for (std::size_t j = 0; j < cands[k].levels.size(); ++j)
          if (cands[k].complete[j]) lv[k].push_back(modelPts(base, cands[k].levels[j], meas)), any = true;
    if (any) {
      SeededGauss g(seed + 1000);
      const int draws = 1000;
      std::vector<double> best(draws);
      std::vector<V3> m(B.j.size()), base_draw(B.j.size(), V3::Zero());
      std::vector<char> cont(cands.size(), 0), cont_base(cands.size(), 0);
      for (std::size_t k = 0; k < cands.size(); ++k)
        if (scores[k].magnitude.ok) cont[k] = 1, cont_base[k] = std::isfinite(cands[k].base_magnitude);
      std::vector<char> in_fit(B.j.size());
      for (std::size_t i = 0; i < B.j.size(); ++i) {
        in_fit[i] = contains(fit, base.slip[i]);
        if (const MeasuredPoint* q = meas.at(base.slip[i])) m[i] = measOf(*q);
      }
      for (int d = 0; d < draws; ++d) {
        double chib = 0;
        for (std::size_t i = 0; i < B.j.size(); ++i)
          if (B.j[i] >= 0) {
            base_draw[i] = B.mean[i] + B.L[i] * gauss3(g);
            const V3 e = base_draw[i] - m[i];
            chib += e.dot(B.W[i] * e) + B.logdet[i];
          }
        double top = -std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < cands.size(); ++k) {
          if (lv[k].empty()) continue;
          double fit_best = std::numeric_limits<double>::infinity(), all_best = 0;
          // Inert levels: the baseline's mean plus each level's own noise.
          std::vector<std::vector<V3>> draw(lv[k].size(), std::vector<V3>(B.j.size(), V3::Zero()));
          for (std::size_t l = 0; l < lv[k].size(); ++l)
            for (std::size_t i = 0; i < B.j.size(); ++i)
              if (lv[k][l].j[i] >= 0 && B.j[i] >= 0) draw[l][i] = B.mean[i] + lv[k][l].L[i] * gauss3(g);
          auto score = [&](const std::vector<V3>& c, const ModelPts& C) {
            double xf = 0, xa = 0;
            for (std::size_t i = 0; i < B.j.size(); ++i)
              if (C.j[i] >= 0 && B.j[i] >= 0) {
                const V3 e = c[i] - m[i];
                const double x = e.dot(C.W[i] * e) + C.logdet[i];
                xa += x, xf += in_fit[i] ? x : 0;
              }
            if (xf < fit_best) fit_best = xf, all_best = xa;
          };
          for (std::size_t l = 0; l < lv[k].size(); ++l) score(draw[l], lv[k][l]);
          // A continuous magnitude searches between its nodes too (here between the inert levels
          // and, with a known baseline value, the baseline's own draw), with the nearer node's weights.
          if (cont[k]) {
            std::vector<const std::vector<V3>*> nd;
            std::vector<const ModelPts*> nw;
            if (cont_base[k]) nd.push_back(&base_draw), nw.push_back(&B);
            for (std::size_t l = 0; l < lv[k].size(); ++l) nd.push_back(&draw[l]), nw.push_back(&lv[k][l]);
            std::vector<V3> c(B.j.size());
            for (std::size_t a = 0; a + 1 < nd.size(); ++a)
              for (int q = 1; q < 20; ++q) {
                const double t = q / 20.0;
                for (std::size_t i = 0; i < B.j.size(); ++i) c[i] = (*nd[a])[i] + t * ((*nd[a + 1])[i] - (*nd[a])[i]);
                score(c, t < 0.5 ? *nw[a] : *nw[a + 1]);
              }
          }
          top = std::max(top, chib - all_best - 2 * cands[k].parameters);
        }
        best[d] = top;
      }
      double s1 = 0, s2 = 0;
      for (double x : best) s1 += x, s2 += x * x;
      D.null_gain_mean = s1 / draws;
      D.null_gain_sd = std::sqrt(std::max(0.0, s2 / draws - D.null_gain_mean * D.null_gain_mean));
      std::sort(best.begin(), best.end());
      D.null_gain_q95 = best[static_cast<std::size_t>(0.95 * (draws - 1))];
    }
  }

  for (std::size_t k = 0; k < cands.size(); ++k) {
    auto& S = scores[k];
    if (!S.complete) {
      S.why = cands[k].not_run.empty() ? "its runs did not finish" + cands[k].incomplete_note : cands[k].not_run;
      continue;
    }
    const bool held_ok = held.empty() || S.held.chi2 <= b_held.chi2;
    const bool real = S.metric[GAIN] > 2 * S.metric_sd[GAIN];
    S.beats_null = S.aic_gain > D.null_gain_q95;
    S.warranted = !fits && S.aic_gain >= min_aic_gain && S.beats_null && real && held_ok && S.where_ok;
    if (fits)
      S.why = "not needed: the baseline fits within noise";
    else if (S.aic_gain < min_aic_gain)
      S.why = "AIC gain " + fmt("%.1f", S.aic_gain) + " < " + fmt("%.1f", min_aic_gain);
    else if (!S.beats_null)
      S.why = "AIC gain " + fmt("%.1f", S.aic_gain) + " within what the best of the candidates would reach with no effect (95 %: " +
              fmt("%.1f", D.null_gain_q95) + ")";
    else if (!real)
      S.why = "gain " + fmt("%.2f", S.metric[GAIN]) + " within twice its sd " + fmt("%.2f", S.metric_sd[GAIN]);
    else if (!held_ok)
      S.why = "predicts the held-back slips worse (chi2 " + fmt("%.1f", S.held.chi2) + " vs " + fmt("%.1f", b_held.chi2) + ")";
    else if (!S.where_ok)
      S.why = std::string("does not reduce the misfit at ") + kRegimes[worst] + " slip, where it was";
    else
      S.why = "warranted";
  }
  int& cause = D.cause;
  for (std::size_t k = 0; k < cands.size(); ++k)
    if (scores[k].warranted && (cause < 0 || scores[k].aic_gain > scores[cause].aic_gain)) cause = static_cast<int>(k);
  // Ambiguity: another warranted candidate whose AIC gain is within twice the bootstrap sd of the
  // difference (the data redrawn, both candidates within their noise; the baseline cancels).
  if (cause >= 0) {
    for (std::size_t k = 0; k < cands.size(); ++k)
      if (static_cast<int>(k) != cause && scores[k].warranted &&
          (D.runner_up < 0 || scores[k].aic_gain > scores[D.runner_up].aic_gain))
        D.runner_up = static_cast<int>(k);
    if (D.runner_up >= 0) {
      const int k1 = cause, k2 = D.runner_up;
      const ModelPts C1 = modelPts(base, scores[k1].pred, meas), C2 = modelPts(base, scores[k2].pred, meas);
      SeededGauss g(seed + 2000);
      const int draws = 2000;
      double s1 = 0, s2 = 0;
      for (int d = 0; d < draws; ++d) {
        double x = 0;
        for (std::size_t i = 0; i < B.j.size(); ++i) {
          if (C1.j[i] < 0 || C2.j[i] < 0) continue;
          const MeasuredPoint& q = at(meas, base.slip[i]);
          const V3 mm = measOf(q) + measSeOf(meas, q).cwiseProduct(gauss3(g));
          const V3 e1 = C1.mean[i] + C1.L[i] * gauss3(g) - mm, e2 = C2.mean[i] + C2.L[i] * gauss3(g) - mm;
          x += e2.dot(C2.W[i] * e2) + C2.logdet[i] - e1.dot(C1.W[i] * e1) - C1.logdet[i];
        }
        x += 2.0 * (cands[k2].parameters - cands[k1].parameters);
        s1 += x, s2 += x * x;
      }
      D.gain_difference = scores[k1].aic_gain - scores[k2].aic_gain;
      D.gain_difference_sd = std::sqrt(std::max(0.0, s2 / draws - (s1 / draws) * (s1 / draws)));
      D.ambiguous = D.gain_difference < 2 * D.gain_difference_sd;
      // What would separate them: the quantity and slip where their predictions differ most for
      // their noise (and the data's uncertainty, where the data have that quantity) -- torque too,
      // which every run predicts even where the data lack it.
      double zbest = 0, va = 0, vb = 0;
      int qb = -1;
      std::size_t ib = 0;
      const Prediction &P1 = scores[k1].pred, &P2 = scores[k2].pred;
      for (std::size_t i = 0; i < P1.slip.size(); ++i) {
        const auto it = std::find_if(P2.slip.begin(), P2.slip.end(), [&](double x) { return near(x, P1.slip[i]); });
        if (it == P2.slip.end()) continue;
        const std::size_t j = it - P2.slip.begin();
        const V3 a = predOf(P1, i), b = predOf(P2, j);
        const M3 ca = covOf(P1, i), cb = covOf(P2, j);
        const MeasuredPoint* q = meas.at(P1.slip[i]);
        for (int k = 0; k < 3; ++k) {
          const double se = q && use.q[k] ? measSeOf(meas, *q)(k) : 0.0;
          const double sd = std::sqrt(ca(k, k) + cb(k, k) + se * se);
          if (sd > 0 && std::abs(a(k) - b(k)) / sd > zbest)
            zbest = std::abs(a(k) - b(k)) / sd, qb = k, ib = i, va = a(k), vb = b(k);
        }
      }
      char t[400];
      if (qb >= 0 && zbest >= 2) {
        const Quantity& Q = kQuantity[qb];
        std::snprintf(t, sizeof t, "%s at slip %.2f: %s predicts %.3g %s, %s %.3g %s (%.1f sd apart)%s", Q.name, P1.slip[ib],
                      cands[k1].name.c_str(), Q.scale * va, Q.unit, cands[k2].name.c_str(), Q.scale * vb, Q.unit, zbest,
                      use.q[qb] ? "" : "; these data do not have it: measure it");
      } else {
        std::snprintf(t, sizeof t,
                      "no quantity at the measured slips separates them by 2 sd (largest %.1f sd): run another slip, or a "
                      "triaxial or shear test of the soil",
                      zbest);
      }
      D.separate = t;
    }
  }
  std::string& verdict = D.verdict;
  int promising = -1;  // a candidate that improves the fit but not beyond the selection bias or noise
  for (std::size_t k = 0; k < cands.size(); ++k)
    if (scores[k].complete && scores[k].aic_gain >= min_aic_gain && (promising < 0 || scores[k].aic_gain > scores[promising].aic_gain))
      promising = static_cast<int>(k);
  char t[700];
  if (!base_complete) {
    verdict = "incomplete: some baseline runs failed; rerun to finish them";
  } else if (fits) {
    std::snprintf(t, sizeof t,
                  "no systematic discrepancy: the baseline fits within the data's spread (p = %.3g); the smallest uniform "
                  "effect these data would show at p = %.2g:",
                  D.p_base, p_value);
    verdict = t;
    bool first = true;
    for (int q = 0; q < 3; ++q)
      if (use.q[q]) {
        const Quantity& Q = kQuantity[q];
        std::snprintf(t, sizeof t, "%s %s %.2g %s", first ? "" : ",", Q.name, Q.scale * D.detectable[q], Q.unit);
        verdict += t, first = false;
      }
  } else if (cause >= 0 && D.ambiguous) {
    std::snprintf(t, sizeof t,
                  "ambiguous: %s or %s (AIC gains %.1f and %.1f, difference %.1f within twice its sd %.1f); to separate them: %s",
                  cands[cause].name.c_str(), cands[D.runner_up].name.c_str(), scores[cause].aic_gain,
                  scores[D.runner_up].aic_gain, D.gain_difference, D.gain_difference_sd, D.separate.c_str());
    verdict = t;
  } else if (cause >= 0) {
    verdict = "cause: " + cands[cause].name;
  } else if (promising >= 0) {
    std::snprintf(t, sizeof t,
                  "insufficient evidence: the misfit is systematic and %s improves the fit (AIC gain %.1f), but not beyond "
                  "chance (%s)",
                  cands[promising].name.c_str(), scores[promising].aic_gain, scores[promising].why.c_str());
    verdict = t;
  } else {
    verdict = "unexplained: the baseline misfit is systematic, but no candidate extension explains it";
  }
  return D;
}

namespace {
const CaseResult* caseOf(const VariantResult& v, double s, double omega) {
  for (const auto& k : v.cases)
    if (near(k.slip, s) && near(k.omega_rad_s, omega)) return &k;
  return nullptr;
}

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

}  // namespace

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

int runDiagnose(DiagnoseConfig c, int jobs_override, int threads_override) {
  if (jobs_override > 0) c.jobs = jobs_override;
  if (threads_override > 0) c.threads = threads_override;
  if (c.candidate_replicates <= 0) c.candidate_replicates = c.replicates;  // like with like
  const util::Stopwatch t0;
  const MeasuredData meas = readMeasured(c.measured_path);
  const WheelRunConfig base_cfg = loadWheelConfig(c.baseline_path);
  BaseConfig B;
  B.path = c.baseline_path, B.text = c.baseline_path;
  B.node = YAML::LoadFile(c.baseline_path);
  const std::string source = c.plan_path.empty() ? c.baseline_path : c.plan_path;

  // Slips: all measured; the fit slips choose each candidate's level, the rest are held back.
  const std::vector<double> slips = meas.slips();
  std::vector<double> fit = c.fit_slips;
  if (fit.empty()) {
    for (double s : slips)
      if (s <= 0.5 + 1e-9) fit.push_back(s);
    if (fit.size() == slips.size() && slips.size() > 1) fit.pop_back();
  }
  std::sort(fit.begin(), fit.end());
  std::vector<double> held;
  for (double s : slips)
    if (!contains(fit, s)) held.push_back(s);

  auto farm = Farm::make(c.jobs);
  int threads = c.threads;
  if (threads == 0 && farm->workers() > 1 && farm->describe().find("MPI") == std::string::npos)
    threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / farm->workers());

  // The runs: baseline realisations, then every candidate level, all at the measured slips and load.
  SweepPlan plan;
  plan.source = source;
  plan.out_dir = c.runs_dir.empty() ? c.out_dir + "/runs" : c.runs_dir;
  plan.measured_path = c.measured_path;
  const double omega = base_cfg.omegas.front();
  auto variant = [&](const std::string& name, const YAML::Node& level) {
    YAML::Node set = YAML::Clone(level);  // a copy: the level itself is reported as given
    set["rig"]["slips"] = slips;
    set["rig"]["omegas_rad_s"] = std::vector<double>{omega};
    set["rig"]["load_N"] = meas.load_N;
    plan.variants.push_back(makeVariant(source, B, name, set));
    if (threads > 0) plan.variants.back().cfg.threads = threads;
    return static_cast<int>(plan.variants.size()) - 1;
  };
  std::vector<std::string> notes;
  int reps = c.replicates;
  const bool by_x = c.replicate_by_start_x || !base_cfg.bed_file.empty();
  if (!base_cfg.bed_file.empty() && !c.replicate_by_start_x && reps > 1)
    notes.push_back("the baseline names a bed file: its realisations start the wheel at other places on it (no bed-to-bed scatter)");
  std::vector<int> base_vars;
  for (int k = 0; k < reps; ++k) {
    YAML::Node set(YAML::NodeType::Map);
    if (k > 0 && by_x)  // one grain size further on per realisation (a fresh patch of the same bed)
      set["rig"]["start_x_m"] = num(base_cfg.rig.startX() + k * base_cfg.bed_spec.grain.size.d_m);
    else if (k > 0)
      set["bed"]["bed"]["seed"] = static_cast<unsigned long long>(base_cfg.bed_spec.seed + k);
    base_vars.push_back(variant(k == 0 ? "baseline" : "baseline-r" + std::to_string(k + 1), set));
  }
  const auto cands_in = c.candidates_given ? c.candidates : defaultCandidates(base_cfg);
  std::vector<CandidateRun> cands;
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
  std::vector<VariantResult> res = runPlan(stage1, *farm);
  // The baseline's results are final after this stage (the second keeps them): summarised once.
  const RealisationRuns BR = realisationsOf(res, base_vars, slips, omega);
  // Slips where the baseline is not steady (a trend, Fz off the load, too few independent
  // samples) are left out of the scoring for every model, unless the plan asks for them: an
  // unsteady average is not the soil's steady response, and every model must be scored on the
  // same slips.
  std::vector<double> unsteady;
  for (std::size_t i = 0; i < BR.base.slip.size(); ++i)
    if (!BR.base.steady[i] && !c.include_unsteady) unsteady.push_back(BR.base.slip[i]);
  MeasuredData meas_s = meas;
  meas_s.points.erase(std::remove_if(meas_s.points.begin(), meas_s.points.end(),
                                     [&](const MeasuredPoint& q) { return contains(unsteady, q.slip); }),
                      meas_s.points.end());
  auto keep = [&](std::vector<double> v) {
    v.erase(std::remove_if(v.begin(), v.end(), [&](double s) { return contains(unsteady, s); }), v.end());
    return v;
  };
  const std::vector<double> slips_s = keep(slips), fit_s = keep(fit), held_s = keep(held);
  if (!unsteady.empty()) {
    std::string t = "left out of the scoring as not steady in the baseline (include_unsteady: true scores them):";
    for (double s : unsteady) t += " " + num(s);
    notes.push_back(t);
  }
  if (fit_s.empty())
    throw ConfigError(c.measured_path + ": no fit slip has a steady baseline (see the baseline cases' steady_note in " +
                      plan.out_dir + "); drive longer (rig.drive_time_s in " + c.baseline_path +
                      ") or set include_unsteady: true in the plan");
  const bool run_cands =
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
  const bool all_done = std::all_of(res.begin(), res.begin() + (run_cands ? res.size() : base_vars.size()),
                                    [](const VariantResult& v) { return v.complete; });
  const double runs_wall = t0.seconds();

  const Prediction& base = BR.base;
  const double v_dp = BR.v_dp, v_sk = BR.v_sk;
  const int dof = BR.dof;
  const bool base_complete = BR.complete;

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
  const Decision D = decide(meas_s, base, base_complete, slips_s, fit_s, held_s, cin, c.p_value, c.min_aic_gain, c.seed);
  const Score &b_all = D.b_all, &b_fit = D.b_fit, &b_held = D.b_held;
  const double p_base = D.p_base;
  const bool fits = D.fits;
  const double* rchi = D.regime_chi2;
  const std::vector<double>* rs = D.regime_slips;
  const int worst = D.worst, cause = D.cause;
  const std::vector<double>&base_metric = D.base_metric, &base_sd = D.base_sd;
  const std::vector<CandidateScore>& scores = D.scores;
  const std::string& verdict = D.verdict;
  if (!farm->root()) return all_done ? 0 : 6;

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
  // Triaxial curves of the baseline material and, when a cause is named, of the extended one.
  std::vector<bed::TriaxialResult> tri;
  std::vector<std::string> tri_label;
  double tri_wall = 0;
  if (c.triaxial && base_cfg.bed_file.empty()) {
    auto runOne = [&](const WheelRunConfig& wc, const std::string& label) {
      bed::Progress prog;
      prog.line = [label](const std::string& l) { std::cerr << "[triaxial " << label << "] " << l << std::endl; };
      try {
        tri.push_back(bed::runTriaxial(triaxialOf(wc, c, label), prog));
        tri_label.push_back(label);
      } catch (const std::exception& e) {
        notes.push_back("triaxial test of " + label + " failed: " + e.what());
      }
    };
    const util::Stopwatch tt;
    runOne(base_cfg, "baseline");
    if (cause >= 0) runOne(plan.variants[cands[cause].variants[scores[cause].best_level]].cfg, cands[cause].name);
    tri_wall = tt.seconds();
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
  auto regimeJson = [&](const std::vector<double>& m, const std::vector<double>& sd, bool cand) {
    json j = json::object();
    for (int r = 0; r < 3; ++r) {
      if (rs[r].empty()) continue;
      const int o = kOverall + 6 * r + (cand ? 1 : 0);
      j[kRegimes[r]] = {{"slips", rs[r]}, {"rmse_dp_N", m[o]}, {"rmse_dp_sd_N", sd[o]}, {"rmse_sinkage_m", m[o + 2]},
                        {"rmse_sinkage_sd_m", sd[o + 2]}, {"chi2", m[o + 4]}};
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
  J["baseline"] = {{"rmse_dp_N", b_all.rmse_dp_N}, {"rmse_dp_sd_N", base_sd[RMSE_DP_B]}, {"rmse_torque_Nm", b_all.rmse_torque_Nm},
                   {"rmse_sinkage_m", b_all.rmse_sinkage_m}, {"rmse_sinkage_sd_m", base_sd[RMSE_SK_B]},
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
      jc["rmse_dp_N"] = S.all.rmse_dp_N, jc["rmse_dp_sd_N"] = S.metric_sd[RMSE_DP_C];
      jc["rmse_sinkage_m"] = S.all.rmse_sinkage_m, jc["rmse_sinkage_sd_m"] = S.metric_sd[RMSE_SK_C];
      jc["chi2"] = S.all.chi2, jc["chi2_fit"] = S.fit.chi2, jc["chi2_held_back"] = S.held.chi2;
      jc["aic_gain"] = S.aic_gain, jc["beats_selection_null"] = S.beats_null;
      if (S.magnitude.ok)
        jc["magnitude"] = {{"parameter", cands[k].def.magnitude_name}, {"value", S.magnitude.value},
                           {"lo_68", S.magnitude.lo}, {"hi_68", S.magnitude.hi}, {"at_edge", S.magnitude.at_edge},
                           {"baseline_value", std::isfinite(cands[k].def.base_magnitude) ? json(cands[k].def.base_magnitude)
                                                                                         : json(nullptr)}};
      jc["rmse_torque_Nm"] = S.all.rmse_torque_Nm;
      jc["gain"] = S.metric[GAIN], jc["gain_sd"] = S.metric_sd[GAIN];
      jc["gain_dp_N"] = S.metric[GAIN_DP], jc["gain_dp_sd_N"] = S.metric_sd[GAIN_DP];
      jc["gain_sinkage_m"] = S.metric[GAIN_SK], jc["gain_sinkage_sd_m"] = S.metric_sd[GAIN_SK];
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
                  cands[cause].level_text[S.best_level].c_str(), b_all.rmse_dp_N, base_sd[RMSE_DP_B], S.all.rmse_dp_N,
                  S.metric_sd[RMSE_DP_C], 1e3 * b_all.rmse_sinkage_m, 1e3 * base_sd[RMSE_SK_B],
                  1e3 * S.all.rmse_sinkage_m, 1e3 * S.metric_sd[RMSE_SK_C], 100 * S.metric[GAIN], 100 * S.metric_sd[GAIN],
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
                b_held.chi2, b_all.rmse_dp_N, base_sd[RMSE_DP_B], 1e3 * b_all.rmse_sinkage_m, 1e3 * base_sd[RMSE_SK_B]);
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
                  S.all.rmse_dp_N, S.metric_sd[RMSE_DP_C], 1e3 * S.all.rmse_sinkage_m, 1e3 * S.metric_sd[RMSE_SK_C],
                  100 * S.metric[GAIN], 100 * S.metric_sd[GAIN], S.why.c_str());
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
      const int o = kOverall + 6 * r;
      const auto& m = scores[k].metric;
      std::snprintf(line, sizeof line, " %.2f → %.2f | %.2f → %.2f |", m[o], m[o + 1], 1e3 * m[o + 2], 1e3 * m[o + 3]);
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
  return all_done ? 0 : 6;
}

}  // namespace interlock::studies
