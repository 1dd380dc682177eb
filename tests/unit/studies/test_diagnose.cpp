// SPDX-License-Identifier: GPL-3.0-or-later
// interlock diagnose's pure parts: the chi-square tail that decides "within noise", the mobility
// regimes, the misfit of a prediction (residuals over measured spread and realisation noise) and
// the default candidates derived from a baseline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "studies/config/wheel_config.hpp"
#include "studies/diagnose/diagnose.hpp"

using namespace interlock::studies;
namespace fs = std::filesystem;

// Closed forms: 2 degrees of freedom P(X >= x) = exp(-x/2); 1 dof = erfc(sqrt(x/2)); 4 dof =
// exp(-x/2)(1 + x/2). Both branches of the incomplete gamma (series below a+1, fraction above).
TEST(Chi2Survival, MatchesClosedFormsForOneTwoAndFourDegreesOfFreedom) {
  for (double x : {0.1, 0.5, 1.0, 2.0, 3.84, 7.0, 15.0, 40.0}) {
    EXPECT_NEAR(chi2Survival(x, 2), std::exp(-x / 2), 1e-12 * std::max(1.0, std::exp(-x / 2)) + 1e-15) << x;
    EXPECT_NEAR(chi2Survival(x, 1), std::erfc(std::sqrt(x / 2)), 1e-10) << x;
    EXPECT_NEAR(chi2Survival(x, 4), std::exp(-x / 2) * (1 + x / 2), 1e-10) << x;
  }
  EXPECT_EQ(chi2Survival(0, 3), 1.0);
  // The textbook 5 % points: 3.841 (1 dof), 18.307 (10 dof).
  EXPECT_NEAR(chi2Survival(3.841, 1), 0.05, 2e-4);
  EXPECT_NEAR(chi2Survival(18.307, 10), 0.05, 2e-4);
}

TEST(MobilityRegime, SplitsAtThreeTenthsAndSixTenthsOfSlip) {
  EXPECT_EQ(regimeOf(-0.2), "low");
  EXPECT_EQ(regimeOf(0.0), "low");
  EXPECT_EQ(regimeOf(0.29), "low");
  EXPECT_EQ(regimeOf(0.3), "intermediate");
  EXPECT_EQ(regimeOf(0.6), "intermediate");
  EXPECT_EQ(regimeOf(0.61), "high");
  EXPECT_EQ(regimeOf(0.99), "high");
}

// chi2 = sum r^2 / (measured sd^2 + the prediction's variance), DP and sinkage, on the slips asked.
TEST(DiagnoseScore, WeighsResidualsByMeasuredSpreadPlusRealisationVariance) {
  MeasuredData m;
  m.load_N = 20;
  m.points = {{0.1, 10.0, 1.0, 0.010, 0.001}, {0.5, 20.0, 2.0, 0.020, 0.002}};
  Prediction p;
  p.slip = {0.1, 0.5};
  p.dp_N = {13.0, 20.0};       // residuals +3, 0
  p.sink_m = {0.010, 0.026};   // residuals 0, +6 mm
  p.var_dp = {3.0, 0.0};       // sigma^2 = 1 + 3 = 4 at 0.1
  p.var_sink = {0.0, 5e-6};    // sigma^2 = 4e-6 + 5e-6 = 9e-6 at 0.5
  p.steady = {1, 1};
  const Score all = scoreOf(p, m, {});
  EXPECT_EQ(all.n, 4);
  EXPECT_NEAR(all.chi2, 9.0 / 4.0 + 36e-6 / 9e-6, 1e-9);
  EXPECT_NEAR(all.rmse_dp_N, std::sqrt(9.0 / 2), 1e-12);
  EXPECT_NEAR(all.rmse_sinkage_m, std::sqrt(36e-6 / 2), 1e-12);
  EXPECT_NEAR(all.mean_dp_resid_N, 1.5, 1e-12);
  const Score low = scoreOf(p, m, {0.1});
  EXPECT_EQ(low.n, 2);
  EXPECT_NEAR(low.chi2, 9.0 / 4.0, 1e-12);
}

// A tri-sphere baseline gets all five extensions; a polyhedral one no polyhedral candidate; the
// refit brackets the baseline's friction.
TEST(DiagnoseCandidates, DefaultsFollowTheBaseline) {
  WheelRunConfig tri = presetWheel("quick");
  tri.bed_spec.grain.kind = interlock::bed::GrainKind::TriSphere;
  auto names = [](const std::vector<DiagnoseCandidate>& v) {
    std::vector<std::string> n;
    for (const auto& c : v) n.push_back(c.name);
    return n;
  };
  const auto a = defaultCandidates(tri);
  EXPECT_EQ(names(a), (std::vector<std::string>{"polyhedral-grains", "size-distribution", "rolling-resistance", "cohesion",
                                                "refit"}));
  for (const auto& c : a) EXPECT_EQ(c.parameters, c.levels.size() > 1 ? 1 : 0) << c.name;
  const auto& refit = a.back();
  const double mu = tri.bed_spec.run_friction;
  ASSERT_EQ(refit.levels.size(), 2u);
  EXPECT_LT(refit.levels[0]["grain_contact"]["friction"].as<double>(), mu);
  EXPECT_GT(refit.levels[1]["grain_contact"]["friction"].as<double>(), mu);
  WheelRunConfig poly = tri;
  poly.bed_spec.grain.kind = interlock::bed::GrainKind::Polyhedron;
  EXPECT_EQ(names(defaultCandidates(poly)).front(), "size-distribution");
  // Levels are short scalars in the reports, and parse back to the value.
  YAML::Emitter e;
  e << YAML::Flow << refit.levels[0];
  EXPECT_EQ(std::string(e.c_str()).find("999"), std::string::npos) << e.c_str();
}

// The broader size distribution keeps every layer at least two of its largest grains thick
// (BedSpec::validate): the quick bed's two 30 mm layers become one for d_max ~ 19 mm.
TEST(DiagnoseCandidates, BroaderSizesStillFitTheirLayers) {
  WheelRunConfig tri = presetWheel("quick");
  tri.bed_spec.grain.kind = interlock::bed::GrainKind::TriSphere;
  const auto a = defaultCandidates(tri);
  ASSERT_GE(a.size(), 2u);
  ASSERT_EQ(a[1].name, "size-distribution");
  const YAML::Node& set = a[1].levels.at(0);
  interlock::bed::BedSpec spec = tri.bed_spec;
  spec.grain.size.kind = set["bed"]["grain"]["distribution"].as<std::string>();
  spec.grain.size.spread = set["bed"]["grain"]["spread"].as<double>();
  EXPECT_THROW(spec.validate("quick, two layers"), std::invalid_argument);  // why the override exists
  ASSERT_TRUE(set["bed"]["bed"]["layers"]);
  spec.layers = set["bed"]["bed"]["layers"].as<int>();
  EXPECT_LT(spec.layers, tri.bed_spec.layers);
  EXPECT_NO_THROW(spec.validate("quick, broader sizes"));
}

// Plan files: errors name the file and the field.
TEST(DiagnosePlan, BadPlansAreNamedWithTheField) {
  const fs::path d = fs::temp_directory_path() / "interlock_diagnose_test";
  fs::create_directories(d);
  const std::string meas = (d / "m.csv").string(), base = (d / "w.yaml").string(), plan = (d / "p.yaml").string();
  std::ofstream(meas) << "# wheel: w\n# load_N: 20\n# soil: s\n# source: unit test\nslip,dp_N,dp_sd_N,sinkage_mm,sinkage_sd_mm\n"
                         "0.1,1,1,5,1\n0.7,3,1,9,1\n";
  std::ofstream(base) << "preset: quick\n";
  auto fails = [&](const std::string& text, const std::string& what) {
    std::ofstream(plan) << text;
    try {
      loadDiagnoseConfig(meas, base, plan);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::exception& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(plan), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
  };
  fails("fit_slips: [0.3]\n", "fit_slips");
  fails("candidates: [{name: Rolling, set: {grain_contact: {rolling_friction: 0.1}}}]\n", "name");
  fails("candidates: [{name: a, levels: []}]\n", "levels");
  fails("triaxial: maybe\n", "triaxial");
  fails("replicates: 0\n", "replicates");
  std::ofstream(plan) << "fit_slips: [0.1]\nreplicates: 3\ntriaxial: false\ncandidates:\n"
                         "  - {name: rolling-resistance, levels: [{grain_contact: {rolling_friction: 0.2}}]}\n";
  const auto c = loadDiagnoseConfig(meas, base, plan);
  EXPECT_EQ(c.replicates, 3);
  EXPECT_FALSE(c.triaxial);
  ASSERT_EQ(c.candidates.size(), 1u);
  EXPECT_EQ(c.candidates[0].parameters, 0);
}

// The decision of `interlock diagnose` on data with a known hidden effect: the baseline and the
// candidates are curves over slip, each candidate the baseline plus its own signature (angular
// grains: stronger at low slip and a shallower wheel; rolling resistance: a uniform pull and a
// little less sinkage; cohesion: pull growing with slip), and the data are the baseline plus
// one hidden signature (at a magnitude between a candidate's two levels) plus seeded noise of
// the stated spread. The diagnosis must name the hidden one, with a gain above twice its sd,
// and "none" when nothing is hidden.
namespace {
struct Signature {
  double dp_low_N, dp_slope_N, sink_m;  // DP shift: dp_low (1 - slip) + dp_slope slip
};
const std::vector<double> kSlips = {0, 0.1, 0.3, 0.5, 0.7};
double baseDp(double s) { return -5 + 60 * s; }
double baseSink(double s) { return 0.005 + 0.015 * s; }
Prediction curve(const Signature& g, double scale, double var_dp, double var_sink) {
  Prediction p;
  for (double s : kSlips) {
    p.slip.push_back(s);
    p.dp_N.push_back(baseDp(s) + scale * (g.dp_low_N * (1 - s) + g.dp_slope_N * s));
    p.sink_m.push_back(baseSink(s) + scale * g.sink_m);
    p.var_dp.push_back(var_dp), p.var_sink.push_back(var_sink), p.steady.push_back(1);
  }
  return p;
}
const std::vector<std::pair<std::string, Signature>> kSignatures = {
    {"polyhedral-grains", {14, 2, -0.004}}, {"rolling-resistance", {6, 6, -0.0015}}, {"cohesion", {0, 16, 0.0005}}};
MeasuredData dataWith(const Signature* hidden, double scale, std::uint64_t seed, double noise = 1) {
  SeededGauss g(seed);
  MeasuredData m;
  m.load_N = 110;
  for (double s : kSlips) {
    MeasuredPoint q;
    q.slip = s;
    q.dp_sd_N = 2, q.sinkage_sd_m = 0.0005;
    q.dp_N = baseDp(s) + (hidden ? scale * (hidden->dp_low_N * (1 - s) + hidden->dp_slope_N * s) : 0) + noise * 2 * g();
    q.sinkage_m = baseSink(s) + (hidden ? scale * hidden->sink_m : 0) + noise * 0.0005 * g();
    m.points.push_back(q);
  }
  return m;
}
std::vector<CandidateInput> candidates() {
  std::vector<CandidateInput> v;
  for (const auto& [name, sig] : kSignatures) {
    CandidateInput c;
    c.name = name;
    const bool ladder = name != "polyhedral-grains";  // polyhedra: one level; the others two
    for (double scale : ladder ? std::vector<double>{0.6, 1.5} : std::vector<double>{1.0})
      c.levels.push_back(curve(sig, scale, 1.0, 0.25e-6)), c.complete.push_back(1);
    c.parameters = ladder ? 1 : 0;
    v.push_back(c);
  }
  return v;
}
}  // namespace

TEST(DiagnoseDecision, NamesTheHiddenEffectWithARealGainAndNoneWhenNothingIsHidden) {
  const std::vector<double> fit = {0, 0.1, 0.3, 0.5}, held = {0.7};
  const Prediction base = curve({0, 0, 0}, 0, 0.5, 0.125e-6);  // mean of 2 runs of variance 1 N^2
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    for (const auto& [name, sig] : kSignatures) {
      const double scale = 1.0;  // polyhedra: their one level; the others: between the ladder's 0.6 and 1.5
      const Decision D = decide(dataWith(&sig, scale, seed), base, true, kSlips, fit, held, candidates(), 0.05, 4);
      ASSERT_GE(D.cause, 0) << name << " seed " << seed << ": " << D.verdict;
      EXPECT_EQ(candidates()[D.cause].name, name) << "seed " << seed << ": " << D.verdict;
      const auto& S = D.scores[D.cause];
      EXPECT_GT(S.metric.gain, 2 * S.metric_sd.gain);
      EXPECT_GT(S.aic_gain, 4);
      EXPECT_FALSE(D.fits);
    }
    const Decision none = decide(dataWith(nullptr, 0, seed), base, true, kSlips, fit, held, candidates(), 0.05, 4);
    EXPECT_TRUE(none.fits) << "seed " << seed << ": p = " << none.p_base;
    EXPECT_EQ(none.cause, -1);
  }
}

// A candidate that fits the fit slips but predicts the held-back slip worse than the baseline is
// not warranted, however well it fits where it was tuned.
TEST(DiagnoseDecision, ACandidateThatPredictsTheHeldBackSlipsWorseIsNotNamed) {
  const std::vector<double> fit = {0, 0.1, 0.3, 0.5}, held = {0.7};
  const Prediction base = curve({0, 0, 0}, 0, 0.5, 0.125e-6);
  const Signature hidden{10, 0, 0};  // data: +10 (1 - slip) N
  CandidateInput c;
  c.name = "refit";
  Prediction p = curve(hidden, 1, 1.0, 0.25e-6);
  p.dp_N.back() += 6;  // right at the fit slips, 6 N off at 0.7 (the baseline: 3 N)
  c.levels = {p}, c.complete = {1};
  const Decision D = decide(dataWith(&hidden, 1, 3, 0), base, true, kSlips, fit, held, {c}, 0.05, 4);  // no noise
  EXPECT_FALSE(D.fits);
  EXPECT_EQ(D.cause, -1) << D.verdict;
  EXPECT_NE(D.scores[0].why.find("held-back"), std::string::npos) << D.scores[0].why;
}

// "# runs: N": each row is the mean of N repeated runs, so its uncertainty is the spread /
// sqrt(N); a bad count is named with the file, the key and the fix.
TEST(MeasuredRuns, RowsAveragedOverRepeatedRunsWeighByTheirStandardError) {
  const fs::path d = fs::temp_directory_path() / "interlock_diagnose_test";
  fs::create_directories(d);
  const std::string p = (d / "runs.csv").string();
  const std::string head = "# wheel: w\n# load_N: 20\n# soil: s\n# source: unit test\n";
  const std::string rows = "slip,dp_N,dp_sd_N,sinkage_mm,sinkage_sd_mm\n0.1,10,2,5,1\n";
  std::ofstream(p) << head << "# runs: 4\n" << rows;
  const MeasuredData m4 = readMeasured(p);
  EXPECT_EQ(m4.runs, 4);
  EXPECT_DOUBLE_EQ(m4.se(2.0), 1.0);
  std::ofstream(p) << head << rows;
  const MeasuredData m1 = readMeasured(p);
  EXPECT_EQ(m1.runs, 1);
  Prediction q;
  q.slip = {0.1}, q.dp_N = {13}, q.sink_m = {0.005}, q.var_dp = {0}, q.var_sink = {0}, q.steady = {1};
  EXPECT_NEAR(scoreOf(q, m1, {}).chi2, 9.0 / 4.0, 1e-12);  // sigma = the spread, 2 N
  EXPECT_NEAR(scoreOf(q, m4, {}).chi2, 9.0 / 1.0, 1e-12);  // sigma = 2 / sqrt(4) = 1 N
  std::ofstream(p) << head << "# runs: 2.5\n" << rows;
  try {
    readMeasured(p);
    ADD_FAILURE() << "accepted runs: 2.5";
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p), std::string::npos) << msg;
    EXPECT_NE(msg.find("'runs'"), std::string::npos) << msg;
  }
}

// synth-data from several variants: each is a repeated run; a row is their mean, its spread their
// sample sd (at least the noise's), and the data say how many runs.
TEST(SynthesizeRuns, AveragesRepeatedRunsAndStatesTheirSpread) {
  auto run = [](const std::string& name, double dp, double sink) {
    VariantResult v;
    v.name = name;
    for (double s : {0.1, 0.5}) {
      CaseResult c;
      c.slip = s, c.omega_rad_s = 2;
      c.summary.dp_N = dp + 10 * s, c.summary.sinkage_m = sink, c.summary.load_N = 20;
      v.cases.push_back(c);
    }
    return v;
  };
  const std::vector<VariantResult> vs = {run("a", 1, 0.010), run("b", 3, 0.012), run("c", 5, 0.014)};
  const double tiny_dp = 1e-9, tiny_sk = 1e-12;  // noise far below the runs' scatter
  const MeasuredData d = synthesize(vs, tiny_dp, tiny_sk, 7, {{"wheel", "w"}, {"soil", "s"}, {"source", "test"}});
  EXPECT_EQ(d.runs, 3);
  EXPECT_EQ(d.meta.at("runs"), "3");
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_NEAR(d.points[0].dp_N, 3 + 1, 1e-6);          // mean of 1, 3, 5 (+ 10 x 0.1)
  EXPECT_NEAR(d.points[0].dp_sd_N, 2.0, 1e-6);         // sample sd of 1, 3, 5
  EXPECT_NEAR(d.points[1].sinkage_m, 0.012, 1e-9);
  EXPECT_NEAR(d.points[1].sinkage_sd_m, 0.002, 1e-9);
  // One variant: the noise is the stated spread, no runs line.
  const MeasuredData one = synthesize(vs[0], 2.0, 0.001, 7, {{"wheel", "w"}, {"soil", "s"}, {"source", "test"}});
  EXPECT_EQ(one.runs, 1);
  EXPECT_EQ(one.meta.count("runs"), 0u);
  EXPECT_DOUBLE_EQ(one.points[0].dp_sd_N, 2.0);
}

namespace {
/// A variant's cases at `slips` with the given DP (N), sinkage (m) and a within-run SE each.
VariantResult runOf(const std::vector<double>& slips, const std::vector<double>& dp, const std::vector<double>& sk) {
  VariantResult v;
  for (std::size_t i = 0; i < slips.size(); ++i) {
    CaseResult c{};
    c.slip = slips[i], c.omega_rad_s = 2.0;
    c.summary.slip = slips[i], c.summary.dp_N = dp[i], c.summary.sinkage_m = sk[i];
    c.summary.dp_se_N = 0.5, c.summary.sinkage_se_m = 2e-4, c.summary.steady = true;
    v.cases.push_back(c);
  }
  return v;
}
}  // namespace

// Like with like: a candidate whose realisations are the baseline's own runs is the same model,
// so it must score exactly the baseline's chi2 (AIC gain = -2 x its fitted parameters) and never
// be named. Scored with the baseline's variance over 2 runs but its own over 1 (the old default,
// candidate_replicates 1) such a candidate gained +8.8 ... +35.
TEST(DiagnoseLikeWithLike, ACandidateIdenticalToTheBaselineGainsNothing) {
  const std::vector<double> slips = {0.0, 0.3, 0.7};
  std::vector<VariantResult> res = {runOf(slips, {5, 20, 40}, {0.004, 0.008, 0.015}),
                                    runOf(slips, {9, 17, 46}, {0.006, 0.007, 0.018})};
  res.push_back(res[0]), res.push_back(res[1]);  // the candidate: the very same runs
  const Prediction base = realisationPrediction(res, {0, 1}, slips, 2.0, nullptr);
  const Prediction same = realisationPrediction(res, {2, 3}, slips, 2.0, &base);
  // Own variance: pooled between the two runs (dof 3), over 2 runs.
  double ss = 0;
  for (std::size_t i = 0; i < slips.size(); ++i) ss += std::pow(res[0].cases[i].summary.dp_N - base.dp_N[i], 2) * 2;
  EXPECT_NEAR(base.var_dp[0], ss / 3 / 2, 1e-12);
  EXPECT_EQ(base.runs[0], 2);
  MeasuredData m;
  m.load_N = 20;
  m.points = {{0.0, 15.0, 2.0, 0.001, 0.001}, {0.3, 30.0, 2.0, 0.004, 0.001}, {0.7, 50.0, 2.0, 0.010, 0.001}};
  CandidateInput c;
  c.name = "same", c.parameters = 1, c.levels = {same}, c.complete = {1};
  const Decision D = decide(m, base, true, slips, {0.0, 0.3}, {0.7}, {c}, 0.05, 4);
  ASSERT_FALSE(D.fits);  // the data are far off: the candidates are scored
  EXPECT_DOUBLE_EQ(D.scores[0].all.chi2, D.b_all.chi2);
  EXPECT_DOUBLE_EQ(D.scores[0].aic_gain, -2.0);
  EXPECT_FALSE(D.scores[0].warranted);
  EXPECT_LT(D.cause, 0);
  // One realisation cannot show its own scatter: it borrows the baseline's per-run variance, so
  // its mean (one run) carries twice the variance of the baseline's (two runs).
  const Prediction one = realisationPrediction(res, {2}, slips, 2.0, &base);
  EXPECT_EQ(one.runs[0], 1);
  EXPECT_NEAR(one.var_dp[0], 2 * base.var_dp[0], 1e-12);
  EXPECT_NEAR(one.var_sink[2], 2 * base.var_sink[2], 1e-15);
}

TEST(DiagnoseLikeWithLike, CandidatesDefaultToAsManyRealisationsAsTheBaseline) {
  const fs::path dir = fs::temp_directory_path() / "interlock_diag_reps";
  fs::create_directories(dir);
  const std::string meas = (dir / "m.csv").string(), plan = (dir / "plan.yaml").string();
  std::ofstream(meas) << "# wheel: w\n# load_N: 20\n# soil: s\n# source: unit test\nslip,dp_N,dp_sd_N,sinkage_mm,sinkage_sd_mm\n"
                         "0.1,10,2,5,1\n";
  const std::string base = (dir / "w.yaml").string();
  std::ofstream(base) << "preset: quick\n";
  std::ofstream(plan) << "replicates: 3\n";
  EXPECT_EQ(loadDiagnoseConfig(meas, base, plan).candidate_replicates, 3);
  std::ofstream(plan) << "replicates: 3\ncandidate_replicates: 1\n";
  EXPECT_EQ(loadDiagnoseConfig(meas, base, plan).candidate_replicates, 1);
  EXPECT_EQ(loadDiagnoseConfig(meas, base, "").candidate_replicates, loadDiagnoseConfig(meas, base, "").replicates);
}

// ---- Tests that can fail (issue #17, item 6): each asserts a property of the decision on
// synthetic data whose answer is known, and where the answer depends on a part of the rule, the
// same data scored without that part is shown to go wrong.
namespace {
/// `n` candidates with no effect: each level is the baseline's curve plus its own realisation
/// noise (a fresh draw of the run-to-run scatter, variance var_dp / var_sink), as a real candidate
/// that changes nothing would come out of the simulator.
std::vector<CandidateInput> inertCandidates(int n, std::uint64_t seed, double var_dp, double var_sink) {
  SeededGauss g(seed);
  std::vector<CandidateInput> v;
  for (int k = 0; k < n; ++k) {
    CandidateInput c;
    c.name = "inert-" + std::to_string(k);
    c.parameters = 1;
    for (int l = 0; l < 2; ++l) {
      Prediction p = curve({0, 0, 0}, 0, var_dp, var_sink);
      for (std::size_t i = 0; i < p.slip.size(); ++i)
        p.dp_N[i] += std::sqrt(var_dp) * g(), p.sink_m[i] += std::sqrt(var_sink) * g();
      c.levels.push_back(p), c.complete.push_back(1);
    }
    v.push_back(c);
  }
  return v;
}
}  // namespace

// An effect outside every candidate family (a softer soil: DP 8 N lower and the wheel 3 mm deeper
// at every slip; every candidate raises DP or lifts the wheel) is systematic but "unexplained".
TEST(DiagnoseDecision, AnEffectOutsideEveryCandidateFamilyIsUnexplained) {
  const std::vector<double> fit = {0, 0.1, 0.3, 0.5}, held = {0.7};
  const Prediction base = curve({0, 0, 0}, 0, 0.5, 0.125e-6);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    MeasuredData m = dataWith(nullptr, 0, seed);
    for (auto& q : m.points) q.dp_N -= 8, q.sinkage_m += 0.003;
    const Decision D = decide(m, base, true, kSlips, fit, held, candidates(), 0.05, 4);
    EXPECT_FALSE(D.fits) << "seed " << seed;
    EXPECT_EQ(D.cause, -1) << "seed " << seed << ": " << D.verdict;
    EXPECT_EQ(D.verdict.rfind("unexplained", 0), 0u) << D.verdict;
  }
}

// Candidates that change nothing are never named, however many are tried: the data hold an effect
// no candidate has (so the baseline misfit is systematic and the candidates are scored), and five
// inert candidates of two levels each compete. Without the selection null (AIC gain >= 4 and a
// gain above twice its sd alone) the best of them would pass for a cause on some seeds; with it,
// at most the nominal 5 % -- and a near miss is reported as "insufficient evidence".
TEST(DiagnoseDecision, CandidatesWithNoEffectAreNotNamed) {
  const std::vector<double> fit = {0, 0.1, 0.3, 0.5}, held = {0.7};
  const Prediction base = curve({0, 0, 0}, 0, 0.5, 0.125e-6);
  int named = 0, naive = 0, insufficient = 0;
  const int seeds = 60;
  for (int seed = 1; seed <= seeds; ++seed) {
    MeasuredData m = dataWith(nullptr, 0, 100 + seed);
    for (auto& q : m.points) q.dp_N -= 3 + 6 * q.slip, q.sinkage_m += 0.0008;  // outside every family, modest
    const auto inert = inertCandidates(5, 7000 + seed, 1.0, 0.25e-6);
    const Decision D = decide(m, base, true, kSlips, fit, held, inert, 0.05, 4, 11 + seed);
    if (D.fits) continue;
    named += D.cause >= 0;
    insufficient += D.verdict.rfind("insufficient evidence", 0) == 0;
    for (const auto& S : D.scores) {
      const bool held_ok = S.held.chi2 <= D.b_held.chi2;
      if (S.complete && S.aic_gain >= 4 && S.metric.gain > 2 * S.metric_sd.gain && held_ok && S.where_ok) {
        ++naive;
        break;
      }
    }
  }
  std::printf("[decision] inert candidates named %d of %d, by the rule without the selection null %d, "
              "'insufficient evidence' %d\n", named, seeds, naive, insufficient);
  EXPECT_LE(named, 3);
  EXPECT_GT(naive, named) << "the data should tempt the rule without the selection null";
}

// A real effect at a signal-to-noise ratio near one (rolling resistance at a quarter of the
// signature that the decision test finds at 1.0) is never named as a cause: the verdict is "no
// systematic discrepancy", "insufficient evidence" or "unexplained".
TEST(DiagnoseDecision, AtSignalToNoiseNearOneNoCauseIsNamed) {
  const std::vector<double> fit = {0, 0.1, 0.3, 0.5}, held = {0.7};
  const Prediction base = curve({0, 0, 0}, 0, 0.5, 0.125e-6);
  const Signature rolling = kSignatures[1].second;
  int causes = 0, none = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Decision D = decide(dataWith(&rolling, 0.25, seed), base, true, kSlips, fit, held, candidates(), 0.05, 4, seed);
    causes += D.cause >= 0;
    none += D.fits;
    if (D.fits) EXPECT_NE(D.verdict.find("smallest uniform effect"), std::string::npos) << D.verdict;
  }
  std::printf("[snr~1] causes named %d of 20, 'no systematic discrepancy' %d\n", causes, none);
  EXPECT_LE(causes, 1);
  EXPECT_GE(none, 10);
}

// The p-value means what it says when the prediction's variance is estimated: data drawn from the
// model itself, the realisation variance estimated from 2 runs at each of 5 slips (5 degrees of
// freedom), rejected at p < 0.05 about 5 % of the time by the bootstrap that redraws the estimate;
// the chi-square tail that takes it as known rejects more often.
TEST(DiagnoseDecision, PValueWithAnEstimatedVarianceHoldsItsLevel) {
  const double run_var_dp = 16, run_var_sk = 4e-6;  // the simulation's run-to-run scatter dominates
  SeededGauss g(42);
  int reject_boot = 0, reject_chi2 = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    Prediction p;
    double ss_dp = 0, ss_sk = 0;
    std::vector<double> mdp, msk;
    for (double s : kSlips) {
      const double a1 = g(), a2 = g(), b1 = g(), b2 = g();
      mdp.push_back(baseDp(s) + std::sqrt(run_var_dp) * (a1 + a2) / 2);
      msk.push_back(baseSink(s) + std::sqrt(run_var_sk) * (b1 + b2) / 2);
      ss_dp += run_var_dp * (a1 - a2) * (a1 - a2) / 2, ss_sk += run_var_sk * (b1 - b2) * (b1 - b2) / 2;
    }
    for (std::size_t i = 0; i < kSlips.size(); ++i) {
      p.slip.push_back(kSlips[i]), p.dp_N.push_back(mdp[i]), p.sink_m.push_back(msk[i]), p.steady.push_back(1);
      p.var_dp.push_back(ss_dp / 5 / 2), p.var_sink.push_back(ss_sk / 5 / 2);
    }
    p.dof = 5;
    const Decision D = decide(dataWith(nullptr, 0, 5000 + t, 1), p, true, kSlips, kSlips, {}, {}, 0.05, 4, 77 + t);
    reject_boot += D.p_base < 0.05, reject_chi2 += D.p_chi2 < 0.05;
  }
  std::printf("[p-value] rejection at 0.05 under the null: bootstrap %.3f, chi-square tail %.3f\n",
              static_cast<double>(reject_boot) / trials, static_cast<double>(reject_chi2) / trials);
  EXPECT_GE(reject_boot, 0.02 * trials);
  EXPECT_LE(reject_boot, 0.085 * trials);
  EXPECT_GT(reject_chi2, reject_boot);
}

// Unequal realisations: a baseline of 3 runs and a candidate of 2 runs of the same model, each
// scored with its own scatter over its own count, so the candidate is not named by its noise.
TEST(DiagnoseLikeWithLike, UnequalRealisationsOfTheSameModelAreNotNamed) {
  const std::vector<double> slips = {0.0, 0.3, 0.7};
  SeededGauss g(9);
  int named = 0;
  for (int t = 0; t < 40; ++t) {
    std::vector<VariantResult> res;
    for (int r = 0; r < 5; ++r) {
      std::vector<double> dp, sk;
      for (double s : slips) dp.push_back(baseDp(s) + 3 * g()), sk.push_back(baseSink(s) + 1e-3 * g());
      res.push_back(runOf(slips, dp, sk));
    }
    const Prediction base = realisationPrediction(res, {0, 1, 2}, slips, 2.0, nullptr);
    const Prediction cand = realisationPrediction(res, {3, 4}, slips, 2.0, &base);
    EXPECT_EQ(base.runs[0], 3);
    EXPECT_EQ(cand.runs[0], 2);
    EXPECT_EQ(base.dof, 6);
    EXPECT_EQ(cand.dof, 3);
    MeasuredData m;
    m.load_N = 110;
    for (double s : slips) m.points.push_back({s, baseDp(s) + 15, 2.0, baseSink(s) - 0.004, 0.5e-3});  // far off
    CandidateInput c;
    c.name = "same-model", c.parameters = 1, c.levels = {cand}, c.complete = {1};
    const Decision D = decide(m, base, true, slips, {0.0, 0.3}, {0.7}, {c}, 0.05, 4, 300 + t);
    named += D.cause >= 0;
  }
  std::printf("[unequal] the same model at 3 and 2 realisations named %d of 40\n", named);
  EXPECT_LE(named, 2);
}

// Torque and the DP-sinkage correlation: a data set with torque adds its residuals, and a
// prediction whose DP and sinkage noise is correlated weighs their joint residual by the inverse
// covariance (closed form for 2 x 2).
TEST(DiagnoseScore, TorqueCountsAndCorrelatedNoiseIsWeighedJointly) {
  MeasuredData m;
  m.load_N = 110, m.has_torque = true;
  MeasuredPoint q{0.3, 20.0, 1.0, 0.010, 0.001, 5.0, 0.5};
  m.points = {q};
  Prediction p;
  p.slip = {0.3}, p.dp_N = {22}, p.sink_m = {0.012}, p.tq_Nm = {6}, p.steady = {1};
  p.var_dp = {3}, p.var_sink = {3e-6}, p.var_tq = {0.75};
  const double rho = 0.6;
  p.cov_dp_sink = {rho * std::sqrt(3 * 3e-6)};
  const Score s = scoreOf(p, m, {});
  EXPECT_EQ(s.n, 3);
  // DP-sinkage block: S = [[4, c], [c, 4e-6]], c = 0.6 sqrt(3 * 3e-6); residuals (2, 0.002).
  const double c = rho * std::sqrt(9e-6), det = 4 * 4e-6 - c * c;
  const double joint = (2 * 2 * 4e-6 - 2 * 2 * 0.002 * c + 0.002 * 0.002 * 4) / det;
  EXPECT_NEAR(s.chi2, joint + 1.0 / (0.25 + 0.75), 1e-9 * s.chi2);
  EXPECT_NEAR(s.rmse_torque_Nm, 1.0, 1e-12);
}

// A magnitude fitted continuously: the hidden rolling signature at scale 1.0 sits between the
// candidate's rungs (0.6 and 1.5, i.e. mu_r 0.12 and 0.30 with the baseline's 0 as a third node);
// the fit returns mu_r near 0.2 and its 68 % interval covers the truth about 68 % of the time.
TEST(DiagnoseMagnitude, FittedBetweenTheRungsWithAnIntervalThatCovers) {
  const std::vector<double> fit = {0, 0.1, 0.3, 0.5}, held = {0.7};
  const Prediction base = curve({0, 0, 0}, 0, 0.5, 0.125e-6);
  const Signature rolling = kSignatures[1].second;
  int cover = 0, named = 0;
  double sum = 0;
  const int seeds = 40;
  for (int seed = 1; seed <= seeds; ++seed) {
    CandidateInput c;
    c.name = "rolling-resistance", c.parameters = 1;
    for (double scale : {0.6, 1.5}) c.levels.push_back(curve(rolling, scale, 1.0, 0.25e-6)), c.complete.push_back(1);
    c.magnitudes = {0.12, 0.30}, c.base_magnitude = 0, c.magnitude_name = "grain_contact.rolling_friction";
    const Decision D = decide(dataWith(&rolling, 1.0, 300 + seed), base, true, kSlips, fit, held, {c}, 0.05, 4, seed);
    const MagnitudeFit& F = D.scores[0].magnitude;
    ASSERT_TRUE(F.ok);
    sum += F.value;
    cover += F.lo <= 0.2 && 0.2 <= F.hi;
    named += D.cause == 0;
  }
  std::printf("[magnitude] mean fitted mu_r %.4f (truth 0.2), 68 %% interval covers %d of %d, named %d\n", sum / seeds,
              cover, seeds, named);
  EXPECT_NEAR(sum / seeds, 0.2, 0.01);
  EXPECT_GE(cover, 0.5 * seeds);
  EXPECT_LE(cover, 0.85 * seeds);
  EXPECT_GE(named, 0.9 * seeds);
}

// The gain's bootstrap sd means what it says: over repeated experiments (the data and both
// models' realisation noise drawn afresh each time, a real rolling effect hidden), the spread of
// the observed normalised gain matches the mean bootstrap sd reported with it. Measured: the
// bootstrap, drawn around already-noisy values, is conservative by ~1/4 (ratio 1.24).
TEST(DiagnoseDecision, TheGainsBootstrapSdMatchesItsSpreadOverRepeatedExperiments) {
  const std::vector<double> fit = {0, 0.1, 0.3, 0.5}, held = {0.7};
  const Signature rolling = kSignatures[1].second;
  SeededGauss g(77);
  const int trials = 200;
  double s1 = 0, s2 = 0, sd_mean = 0, aic1 = 0, aic2 = 0;
  for (int t = 0; t < trials; ++t) {
    Prediction base = curve({0, 0, 0}, 0, 0.5, 0.125e-6), cand = curve(rolling, 1.0, 0.5, 0.125e-6);
    for (Prediction* p : {&base, &cand})
      for (std::size_t i = 0; i < p->slip.size(); ++i)
        p->dp_N[i] += std::sqrt(p->var_dp[i]) * g(), p->sink_m[i] += std::sqrt(p->var_sink[i]) * g();
    CandidateInput c;
    c.name = "rolling-resistance", c.parameters = 0, c.levels = {cand}, c.complete = {1};
    const Decision D = decide(dataWith(&rolling, 1.0, 900 + t), base, true, kSlips, fit, held, {c}, 0.05, 4, t);
    const auto& S = D.scores[0];
    s1 += S.metric.gain, s2 += S.metric.gain * S.metric.gain, sd_mean += S.metric_sd.gain / trials;
    aic1 += S.aic_gain, aic2 += S.aic_gain * S.aic_gain;
  }
  const double mean = s1 / trials, sd = std::sqrt(s2 / trials - mean * mean);
  std::printf("[gain] normalised gain %.3f: sd over experiments %.4f, mean bootstrap sd %.4f (ratio %.2f)\n", mean, sd,
              sd_mean, sd_mean / sd);
  EXPECT_GT(sd_mean / sd, 0.8);
  EXPECT_LT(sd_mean / sd, 1.35);
}

// Two candidates that explain DP and sinkage equally but predict different torque: the verdict is
// "ambiguous", names both, and names torque at the slip where they differ most as the measurement
// to make (these data have no torque).
TEST(DiagnoseDecision, TwoCandidatesThatFitAlikeAreAmbiguousAndTheSeparatingMeasurementIsNamed) {
  const std::vector<double> sl = {0, 0.3, 0.7};
  auto model = [&](double ddp, double dsk, double dtq_per_slip) {
    Prediction p;
    for (double s : sl) {
      p.slip.push_back(s), p.dp_N.push_back(10 + ddp), p.sink_m.push_back(0.01 + dsk), p.tq_Nm.push_back(5 + dtq_per_slip * s);
      p.var_dp.push_back(0.25), p.var_sink.push_back(1e-8), p.var_tq.push_back(0.01), p.steady.push_back(1);
    }
    return p;
  };
  MeasuredData m;
  m.load_N = 110;
  for (double s : sl) m.points.push_back({s, 15, 0.5, 0.005, 0.0002});
  const Prediction base = model(0, 0, 0);
  CandidateInput a, b;
  a.name = "more-torque", a.levels = {model(5, -0.005, 1)}, a.complete = {1};
  b.name = "less-torque", b.levels = {model(5, -0.005, -1)}, b.complete = {1};
  const Decision D = decide(m, base, true, sl, {0, 0.3}, {0.7}, {a, b}, 0.05, 4);
  ASSERT_TRUE(D.ambiguous) << D.verdict;
  EXPECT_EQ(D.verdict.rfind("ambiguous: ", 0), 0u) << D.verdict;
  EXPECT_NE(D.verdict.find("more-torque"), std::string::npos) << D.verdict;
  EXPECT_NE(D.verdict.find("less-torque"), std::string::npos) << D.verdict;
  // Torque at 0.7 differs by 1.4 N m against sqrt(0.01 + 0.01) N m of noise: 9.9 sd.
  EXPECT_NE(D.separate.find("torque at slip 0.70"), std::string::npos) << D.separate;
  EXPECT_NE(D.separate.find("5.7 N m"), std::string::npos) << D.separate;
  EXPECT_NE(D.separate.find("4.3 N m"), std::string::npos) << D.separate;
  EXPECT_NE(D.separate.find("measure it"), std::string::npos) << D.separate;
}

// The bootstrap sums and standard deviations of the paired metrics go field by field through
// PairMetrics::forEach: every field must be visited exactly once, or a metric's sd would be
// silently zero (or counted twice). Numbering the fields through forEach must reach them all.
TEST(DiagnosePairMetrics, ForEachVisitsEveryFieldExactlyOnce) {
  PairMetrics m;
  int n = 0;
  PairMetrics::forEach([&](double& x) { x += ++n; }, m);
  EXPECT_EQ(static_cast<std::size_t>(n) * sizeof(double), sizeof(PairMetrics));  // all doubles, none missed
  // Each field got its own number once: the numbers 1..n are all present.
  std::vector<double> seen;
  PairMetrics::forEach([&](const double& x) { seen.push_back(x); }, m);
  std::sort(seen.begin(), seen.end());
  for (int k = 0; k < n; ++k) EXPECT_EQ(seen[k], k + 1.0);
  // Named fields are the ones the visitor reached (no copy in between).
  EXPECT_GT(m.gain, 0);
  EXPECT_GT(m.regime[2].candidate.chi2, 0);
  // Several structs are walked in step: the same field of each.
  PairMetrics a, b;
  PairMetrics::forEach([](double& x, const double& y) { x = 2 * y; }, a, m);
  PairMetrics::forEach([&](const double& x, const double& y, const double& z) { EXPECT_EQ(x, 2 * y) << z; }, a, m, b);
}
