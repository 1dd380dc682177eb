// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/diagnose.hpp"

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
#include "bed/triaxial.hpp"
#include "studies/bed_study.hpp"
#include "studies/triaxial_study.hpp"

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

/// Pair metrics of a baseline (b) and a candidate (c) against the data (m), in a fixed order, so
/// the observed values and every bootstrap draw go through the same code.
struct PairInput {
  std::vector<double> slip, m_dp, m_sk, b_dp, b_sk, c_dp, c_sk, s2_dp_b, s2_sk_b, s2_dp_c, s2_sk_c;
  bool use_dp = true, use_sk = true;  ///< the quantities the data have
};
std::vector<double> pairMetrics(const PairInput& p, const std::vector<double>& mdp, const std::vector<double>& msk,
                                const std::vector<double>& bdp, const std::vector<double>& bsk,
                                const std::vector<double>& cdp, const std::vector<double>& csk) {
  std::vector<double> out(kOverall + 18, 0.0);
  double sdb = 0, sdc = 0, ssb = 0, ssc = 0, xb = 0, xc = 0;
  double rsdb[3] = {0}, rsdc[3] = {0}, rssb[3] = {0}, rssc[3] = {0}, rxb[3] = {0}, rxc[3] = {0};
  int rn[3] = {0};
  const std::size_t n = p.slip.size();
  for (std::size_t i = 0; i < n; ++i) {
    // A quantity the data lack has no residual (its columns hold zeros and stay out of chi2).
    const double eb = p.use_dp ? bdp[i] - mdp[i] : 0, ec = p.use_dp ? cdp[i] - mdp[i] : 0;
    const double kb = p.use_sk ? bsk[i] - msk[i] : 0, kc = p.use_sk ? csk[i] - msk[i] : 0;
    const double chib = (p.use_dp ? eb * eb / p.s2_dp_b[i] : 0) + (p.use_sk ? kb * kb / p.s2_sk_b[i] : 0);
    const double chic = (p.use_dp ? ec * ec / p.s2_dp_c[i] : 0) + (p.use_sk ? kc * kc / p.s2_sk_c[i] : 0);
    sdb += eb * eb, sdc += ec * ec, ssb += kb * kb, ssc += kc * kc, xb += chib, xc += chic;
    const int r = regimeOf(p.slip[i]) == "low" ? 0 : regimeOf(p.slip[i]) == "intermediate" ? 1 : 2;
    rsdb[r] += eb * eb, rsdc[r] += ec * ec, rssb[r] += kb * kb, rssc[r] += kc * kc, rxb[r] += chib, rxc[r] += chic;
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
/// their spread, both predictions within their realisation noise (seeded: reproducible).
void bootstrap(const PairInput& p, const std::vector<double>& sd_m_dp, const std::vector<double>& sd_m_sk,
               std::vector<double>& value, std::vector<double>& sd) {
  value = pairMetrics(p, p.m_dp, p.m_sk, p.b_dp, p.b_sk, p.c_dp, p.c_sk);
  const int draws = 2000;
  std::vector<double> s1(value.size(), 0.0), s2(value.size(), 0.0);
  SeededGauss g(0x5eed2015);
  const std::size_t n = p.slip.size();
  std::vector<double> mdp(n), msk(n), bdp(n), bsk(n), cdp(n), csk(n);
  for (int k = 0; k < draws; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      mdp[i] = p.m_dp[i] + sd_m_dp[i] * g(), msk[i] = p.m_sk[i] + sd_m_sk[i] * g();
      // realisation noise of each prediction: its variance is the part of sigma^2 beyond the data's
      bdp[i] = p.b_dp[i] + std::sqrt(std::max(0.0, p.s2_dp_b[i] - sd_m_dp[i] * sd_m_dp[i])) * g();
      bsk[i] = p.b_sk[i] + std::sqrt(std::max(0.0, p.s2_sk_b[i] - sd_m_sk[i] * sd_m_sk[i])) * g();
      cdp[i] = p.c_dp[i] + std::sqrt(std::max(0.0, p.s2_dp_c[i] - sd_m_dp[i] * sd_m_dp[i])) * g();
      csk[i] = p.c_sk[i] + std::sqrt(std::max(0.0, p.s2_sk_c[i] - sd_m_sk[i] * sd_m_sk[i])) * g();
    }
    const auto v = pairMetrics(p, mdp, msk, bdp, bsk, cdp, csk);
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
  double sdp = 0, ssk = 0, rdp = 0, rsk = 0;
  int np = 0;
  for (std::size_t i = 0; i < p.slip.size(); ++i) {
    const MeasuredPoint* q = m.at(p.slip[i]);
    if (!q || (!slips.empty() && !contains(slips, p.slip[i]))) continue;
    const double edp = p.dp_N[i] - q->dp_N, esk = p.sink_m[i] - q->sinkage_m;
    const double sdp_m = m.se(q->dp_sd_N), ssk_m = m.se(q->sinkage_sd_m);  // the measured mean's uncertainty
    if (m.has_dp) s.chi2 += edp * edp / (sdp_m * sdp_m + p.var_dp[i]), sdp += edp * edp, rdp += edp;
    if (m.has_sinkage) s.chi2 += esk * esk / (ssk_m * ssk_m + p.var_sink[i]), ssk += esk * esk, rsk += esk;
    ++np;
  }
  s.n = (m.has_dp + m.has_sinkage) * np;
  if (np > 0) {
    s.rmse_dp_N = std::sqrt(sdp / np), s.rmse_sinkage_m = std::sqrt(ssk / np);
    s.mean_dp_resid_N = rdp / np, s.mean_sink_resid_m = rsk / np;
  }
  return s;
}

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
    // Cohesion energy density as a fraction of the grains' Young's modulus: the SJKR force over
    // the Hertz force is 3 pi k sqrt(R) / (4 E* sqrt(delta)), so k / E fixes it at a given
    // relative overlap, whatever the grain size and stiffness.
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
  return out;
}

DiagnoseConfig loadDiagnoseConfig(const std::string& measured, const std::string& baseline, const std::string& plan) {
  DiagnoseConfig c;
  c.measured_path = measured;
  c.baseline_path = baseline;
  c.plan_path = plan;
  const MeasuredData m = readMeasured(measured);
  loadWheelConfig(baseline);  // a bad baseline is named before anything runs
  if (plan.empty()) {
    c.candidate_replicates = c.replicates;
    return c;
  }
  const Reader r = Reader::load(plan);
  r.onlyKeys({"fit_slips", "replicates", "replicate_by", "candidate_replicates", "candidates", "candidates_if_fits", "triaxial", "p_value", "min_aic_gain", "runs_dir", "output", "jobs",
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
      c.candidates.push_back(d);
    }
  }
  if (r.has("candidates_if_fits")) {
    const std::string s = r.text("candidates_if_fits");
    if (s != "false" && s != "true") r.fail("candidates_if_fits", "give true or false");
    c.candidates_if_fits = s == "true";
  }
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
  if (r.has("runs_dir")) c.runs_dir = relativeTo(plan, r.text("runs_dir"));
  readFarmKeys(r, plan, c.out_dir, c.jobs, c.threads);
  return c;
}

Decision decide(const MeasuredData& meas, const Prediction& base, bool base_complete, const std::vector<double>& slips,
                const std::vector<double>& fit, const std::vector<double>& held, const std::vector<CandidateInput>& cands,
                double p_value, double min_aic_gain) {
  Decision D;
  Score &b_all = D.b_all, &b_fit = D.b_fit, &b_held = D.b_held;
  b_all = scoreOf(base, meas, {}), b_fit = scoreOf(base, meas, fit), b_held = scoreOf(base, meas, held);
  D.p_base = chi2Survival(b_all.chi2, b_all.n);
  D.fits = base_complete && D.p_base > p_value;
  const bool fits = D.fits;
  // Where the misfit is: the regime with the largest share of the baseline's chi2.
  double* rchi = D.regime_chi2;
  std::vector<double>* rs = D.regime_slips;
  for (double s : slips) rs[regimeOf(s) == "low" ? 0 : regimeOf(s) == "intermediate" ? 1 : 2].push_back(s);
  int& worst = D.worst;
  for (int r = 0; r < 3; ++r) {
    if (rs[r].empty()) continue;
    rchi[r] = scoreOf(base, meas, rs[r]).chi2;
    if (worst < 0 || rchi[r] > rchi[worst]) worst = r;
  }

  // Pair inputs of baseline and a prediction on the slips both have.
  auto pairOf = [&](const Prediction& cp, std::vector<double>& sd_dp, std::vector<double>& sd_sk) {
    PairInput P;
    P.use_dp = meas.has_dp, P.use_sk = meas.has_sinkage;
    sd_dp.clear(), sd_sk.clear();
    for (std::size_t i = 0; i < base.slip.size(); ++i) {
      const double s = base.slip[i];
      const auto it = std::find_if(cp.slip.begin(), cp.slip.end(), [&](double x) { return near(x, s); });
      if (it == cp.slip.end()) continue;
      const std::size_t j = it - cp.slip.begin();
      const MeasuredPoint& q = at(meas, s);
      P.slip.push_back(s), P.m_dp.push_back(q.dp_N), P.m_sk.push_back(q.sinkage_m);
      P.b_dp.push_back(base.dp_N[i]), P.b_sk.push_back(base.sink_m[i]);
      P.c_dp.push_back(cp.dp_N[j]), P.c_sk.push_back(cp.sink_m[j]);
      const double se_dp = meas.se(q.dp_sd_N), se_sk = meas.se(q.sinkage_sd_m);
      const double m2dp = se_dp * se_dp, m2sk = se_sk * se_sk;
      P.s2_dp_b.push_back(m2dp + base.var_dp[i]), P.s2_sk_b.push_back(m2sk + base.var_sink[i]);
      P.s2_dp_c.push_back(m2dp + cp.var_dp[j]), P.s2_sk_c.push_back(m2sk + cp.var_sink[j]);
      sd_dp.push_back(se_dp), sd_sk.push_back(se_sk);
    }
    return P;
  };
  std::vector<double>&base_metric = D.base_metric, &base_sd = D.base_sd;
  {
    std::vector<double> a, b2;
    const PairInput P = pairOf(base, a, b2);
    bootstrap(P, a, b2, base_metric, base_sd);
  }

  // Candidates: the level that fits the fit slips best, then scored everywhere.
  std::vector<CandidateScore>& scores = D.scores;
  scores.resize(cands.size());
  const double aic_base = b_all.chi2;
  for (std::size_t k = 0; k < cands.size(); ++k) {
    auto& S = scores[k];
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < cands[k].levels.size(); ++j) {
      const bool done = cands[k].complete[j];
      const double x = done ? scoreOf(cands[k].levels[j], meas, fit).chi2 : std::numeric_limits<double>::quiet_NaN();
      S.chi2_fit_levels.push_back(x);
      if (done && x < best) best = x, S.best_level = static_cast<int>(j), S.pred = cands[k].levels[j];
    }
    S.complete = S.best_level >= 0;
    if (!S.complete) {
      S.why = cands[k].not_run.empty() ? "its runs did not finish" + cands[k].incomplete_note : cands[k].not_run;
      continue;
    }
    S.fit = scoreOf(S.pred, meas, fit), S.held = scoreOf(S.pred, meas, held), S.all = scoreOf(S.pred, meas, {});
    S.aic_gain = aic_base - (S.all.chi2 + 2 * cands[k].parameters);
    std::vector<double> a, b2;
    const PairInput P = pairOf(S.pred, a, b2);
    bootstrap(P, a, b2, S.metric, S.metric_sd);
    S.where_ok = worst < 0 || S.metric[kOverall + 6 * worst + 5] < S.metric[kOverall + 6 * worst + 4];
    const bool held_ok = held.empty() || S.held.chi2 <= b_held.chi2;
    const bool real = S.metric[GAIN] > 2 * S.metric_sd[GAIN];
    S.warranted = !fits && S.aic_gain >= min_aic_gain && real && held_ok && S.where_ok;
    if (fits)
      S.why = "not needed: the baseline fits within noise";
    else if (S.aic_gain < min_aic_gain)
      S.why = "AIC gain " + fmt("%.1f", S.aic_gain) + " < " + fmt("%.1f", min_aic_gain);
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
  std::string& verdict = D.verdict;
  if (!base_complete)
    verdict = "incomplete: some baseline runs failed; rerun to finish them";
  else if (fits)
    verdict = "no extension warranted: the baseline fits within the data's spread";
  else if (cause < 0)
    verdict = "unexplained: the baseline misfit is systematic, but no candidate extension explains it";
  else
    verdict = "cause: " + cands[cause].name;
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
  double v_dp = 0, v_sk = 0;                   ///< realisation variance of one run, pooled
  int dof = 0;                                 ///< its degrees of freedom
  std::vector<double> run_var_dp, run_var_sk;  ///< per slip of `base`
  bool complete = false;                       ///< every measured slip has a mean
  int realisations = 0;
};

RealisationRuns realisationsOf(const std::vector<VariantResult>& res, const std::vector<int>& base_vars,
                               const std::vector<double>& slips, double omega) {
  RealisationRuns R;
  Prediction& base = R.base;
  double ss_dp = 0, ss_sk = 0, se2_dp = 0, se2_sk = 0;
  int& dof = R.dof;
  int nse = 0;
  std::vector<double> slip_ss_dp, slip_ss_sk;  // per slip: sum of squares about the mean
  std::vector<int> slip_n;
  for (double s : slips) {
    std::vector<const CaseResult*> ks;
    for (int v : base_vars)
      if (const auto* k = caseOf(res[v], s, omega)) ks.push_back(k);
    if (ks.empty()) continue;
    double mdp = 0, msk = 0;
    bool steady = true;
    for (const auto* k : ks) {
      mdp += k->summary.dp_N / ks.size(), msk += k->summary.sinkage_m / ks.size(), steady = steady && k->summary.steady;
      se2_dp += k->summary.dp_se_N * k->summary.dp_se_N, se2_sk += k->summary.sinkage_se_m * k->summary.sinkage_se_m, ++nse;
    }
    double a = 0, b = 0;
    for (const auto* k : ks) a += std::pow(k->summary.dp_N - mdp, 2), b += std::pow(k->summary.sinkage_m - msk, 2);
    ss_dp += a, ss_sk += b, slip_ss_dp.push_back(a), slip_ss_sk.push_back(b), slip_n.push_back(static_cast<int>(ks.size()));
    dof += static_cast<int>(ks.size()) - 1;
    base.slip.push_back(s), base.dp_N.push_back(mdp), base.sink_m.push_back(msk), base.steady.push_back(steady);
  }
  // Realisation variance of one run: pooled between realisations, never below the mean
  // within-run SE^2 (the rig's autocorrelation-aware SE). With 3 or more realisations a slip gets its own (run-to-run
  // scatter grows with slip: the wheel passes fewer grains), floored at a quarter of the pooled.
  R.v_dp = std::max(dof > 0 ? ss_dp / dof : 0.0, nse ? se2_dp / nse : 0.0);
  R.v_sk = std::max(dof > 0 ? ss_sk / dof : 0.0, nse ? se2_sk / nse : 0.0);
  R.run_var_dp.assign(base.slip.size(), R.v_dp), R.run_var_sk.assign(base.slip.size(), R.v_sk);
  for (std::size_t i = 0; i < base.slip.size(); ++i) {
    if (slip_n[i] >= 3) {
      R.run_var_dp[i] = std::max(slip_ss_dp[i] / (slip_n[i] - 1), 0.25 * R.v_dp);
      R.run_var_sk[i] = std::max(slip_ss_sk[i] / (slip_n[i] - 1), 0.25 * R.v_sk);
    }
    base.var_dp.push_back(R.run_var_dp[i] / slip_n[i]), base.var_sink.push_back(R.run_var_sk[i] / slip_n[i]);
    base.run_var_dp.push_back(R.run_var_dp[i]), base.run_var_sink.push_back(R.run_var_sk[i]);
    base.runs.push_back(slip_n[i]);
  }
  R.complete = base.slip.size() == slips.size();
  R.realisations = static_cast<int>(base_vars.size());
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
  for (std::size_t i = 0; i < p.slip.size(); ++i) {
    const auto it = std::find_if(borrow->slip.begin(), borrow->slip.end(), [&](double x) { return near(x, p.slip[i]); });
    if (it == borrow->slip.end()) continue;
    const std::size_t j = it - borrow->slip.begin();
    p.var_dp[i] = std::max(p.var_dp[i], borrow->run_var_dp[j]);
    p.var_sink[i] = std::max(p.var_sink[i], borrow->run_var_sink[j]);
  }
  return p;
}

int runDiagnose(DiagnoseConfig c, int jobs_override, int threads_override) {
  if (jobs_override > 0) c.jobs = jobs_override;
  if (threads_override > 0) c.threads = threads_override;
  if (c.candidate_replicates <= 0) c.candidate_replicates = c.replicates;  // like with like
  const auto t0 = std::chrono::steady_clock::now();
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
    CandidateRun cr{d.name, {}, {}, {}, d.parameters};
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
  const bool run_cands =
      c.candidates_if_fits || !decide(meas, BR.base, BR.complete, slips, fit, held, {}, c.p_value, c.min_aic_gain).fits;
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
  const double runs_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const Prediction& base = BR.base;
  const double v_dp = BR.v_dp, v_sk = BR.v_sk;
  const int dof = BR.dof;
  const bool base_complete = BR.complete;

  std::vector<CandidateInput> cin;
  for (const auto& cr : cands) {
    CandidateInput ci;
    ci.name = cr.name, ci.parameters = cr.parameters;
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
  const Decision D = decide(meas, base, base_complete, slips, fit, held, cin, c.p_value, c.min_aic_gain);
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
                  "%s: chi2 = %.1f over %d residuals (chi2/n = %.2f), p = %.3g, with sigma^2 = measured spread^2 + "
                  "realisation variance / %d realisations",
                  fits ? "within noise" : "systematic", b_all.chi2, b_all.n, b_all.n ? b_all.chi2 / b_all.n : 0.0,
                  p_base, reps);
    ev.push_back({{"what", "systematic or noise"}, {"chi2", b_all.chi2}, {"n", b_all.n}, {"p_value", p_base},
                  {"systematic", !fits}, {"finding", t}});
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
    const auto tt = std::chrono::steady_clock::now();
    runOne(base_cfg, "baseline");
    if (cause >= 0) runOne(plan.variants[cands[cause].variants[scores[cause].best_level]].cfg, cands[cause].name);
    tri_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - tt).count();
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
    ev.push_back({{"what", "ranking"}, {"finding", t}});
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
                   {"sinkage_sim_sd_m", std::sqrt(base.var_sink[i])}, {"steady", static_cast<bool>(base.steady[i])}});
  }
  json J;
  J["measured"] = c.measured_path;
  J["baseline_config"] = c.baseline_path;
  J["fit_slips"] = fit;
  J["held_back_slips"] = held;
  J["baseline"] = {{"rmse_dp_N", b_all.rmse_dp_N}, {"rmse_dp_sd_N", base_sd[RMSE_DP_B]},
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
      jc["aic_gain"] = S.aic_gain;
      jc["gain"] = S.metric[GAIN], jc["gain_sd"] = S.metric_sd[GAIN];
      jc["gain_dp_N"] = S.metric[GAIN_DP], jc["gain_dp_sd_N"] = S.metric_sd[GAIN_DP];
      jc["gain_sinkage_m"] = S.metric[GAIN_SK], jc["gain_sinkage_sd_m"] = S.metric_sd[GAIN_SK];
      jc["by_regime"] = regimeJson(S.metric, S.metric_sd, true);
      json cp = json::array();
      for (std::size_t i = 0; i < S.pred.slip.size(); ++i)
        cp.push_back({{"slip", S.pred.slip[i]}, {"dp_sim_N", S.pred.dp_N[i]}, {"sinkage_sim_m", S.pred.sink_m[i]},
                      {"steady", static_cast<bool>(S.pred.steady[i])}});
      jc["points"] = cp;
    }
    J["candidates"].push_back(jc);
  }
  J["cause"] = cause >= 0 ? cands[cause].name : "none";
  J["verdict"] = verdict;
  J["evidence"] = ev;
  J["notes"] = notes;
  J["thresholds"] = {{"p_value", c.p_value}, {"min_aic_gain", c.min_aic_gain}};
  J["runs_dir"] = plan.out_dir;
  double case_wall = 0;
  int fresh = 0, ncase = 0;
  for (const auto& v : res)
    for (const auto& k : v.cases) case_wall += k.wall_s, ++ncase, fresh += k.reused ? 0 : 1;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  J["cost"] = {{"wall_s", wall}, {"runs_wall_s", runs_wall}, {"triaxial_wall_s", tri_wall}, {"cases", ncase},
               {"cases_run_now", fresh}, {"case_wall_s_sum", case_wall}, {"farm", farm->describe()}};
  bed::writeFileAtomic(c.out_dir + "/diagnosis.json", J.dump(1) + "\n");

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
    bed::writeFileAtomic(c.out_dir + "/triaxial.csv", tc.str());
    tri_plot = runPlot("plot_triaxial.py", {c.out_dir + "/triaxial.csv", c.out_dir + "/triaxial.png", "--title",
                                            "triaxial: baseline material" + std::string(tri.size() > 1 ? " and the cause's" : "")});
  }
  const bool plotted = runPlot("plot_diagnosis.py", {c.out_dir + "/diagnosis.json", c.out_dir + "/diagnosis.png"});

  // diagnosis.md
  std::ostringstream md;
  char line[1024];
  md << "# Diagnosis\n\nMeasured: `" << c.measured_path << "` (" << meas.meta.at("source") << "; soil: " << meas.meta.at("soil")
     << "). Baseline: `" << c.baseline_path << "`" << (c.plan_path.empty() ? "" : ", plan `" + c.plan_path + "`")
     << ". " << timeText(wall) << " in all (" << fresh << " of " << ncase << " cases run now, " << timeText(case_wall)
     << " of case time, triaxial " << timeText(tri_wall) << ") on " << farm->describe() << ".\n\n";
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
  md << "\n## Candidates\n\nEach candidate's level is chosen on the fit slips; chi2 over all slips; AIC gain = baseline "
        "chi2 − (candidate chi2 + 2 × fitted parameters).\n\n"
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
    std::snprintf(line, sizeof line, "| %s | `%s` | %.1f | %.1f | %.1f | %.2f ± %.2f | %.2f ± %.2f | %.0f ± %.0f %% | %s |\n",
                  cands[k].name.c_str(), cands[k].level_text[S.best_level].c_str(), S.fit.chi2, S.held.chi2, S.aic_gain,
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
  md << "\nsigma² of a residual = measured spread² + the prediction's realisation variance (one run's pooled scatter "
        "over the baseline's bed realisations, divided by the realisations averaged). ± values are parametric-bootstrap "
        "standard deviations (2000 draws, seeded). Runs: `"
     << plan.out_dir << "` (kept; a rerun reuses finished cases).\n";
  bed::writeFileAtomic(c.out_dir + "/diagnosis.md", md.str());
  std::cout << md.str();
  return all_done ? 0 : 6;
}

}  // namespace interlock::studies
