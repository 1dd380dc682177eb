// SPDX-License-Identifier: GPL-3.0-or-later
// Realisation statistics (studies/stats/realisations.hpp) and the convergence study's checks
// (studies/converge/converge.hpp): intervals that cover the known difference of synthetic
// realisations at their stated level, and a planted change the check must flag.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "studies/converge/converge.hpp"
#include "studies/stats/realisations.hpp"
#include "studies/sweep/sweep.hpp"

using namespace interlock::studies;

namespace {
// One model's realisations: true mean mu, bed-to-bed offset sd sb, each run's window error sd se
// (reported as its within-run SE with 30 dof, as a run of ~30 independent samples).
struct Runs {
  std::vector<double> x, se, dof;
};
Runs draw(SeededGauss& g, double mu, double sb, double se, int n) {
  Runs r;
  for (int k = 0; k < n; ++k) r.x.push_back(mu + sb * g() + se * g()), r.se.push_back(se), r.dof.push_back(30);
  return r;
}
// Fraction of trials whose 95 % interval of a - b holds the true difference.
double coverage(int n, double sb, double se, bool pooled, int groups, std::uint64_t seed, double* reject0 = nullptr) {
  SeededGauss g(seed);
  const int trials = 3000;
  const double mu_a = 12, mu_b = 5;
  int hit = 0, rejected = 0;
  for (int t = 0; t < trials; ++t) {
    const Runs a = draw(g, mu_a, sb, se, n), b = draw(g, mu_b, sb, se, n);
    stats::Estimate ea, eb;
    if (pooled) {
      // The converge study's pool: `groups` models at one slip, equal realisation variance.
      stats::Pool p;
      p.add(a.x, a.se), p.add(b.x, b.se);
      for (int k = 2; k < groups; ++k) {
        const Runs o = draw(g, 0, sb, se, n);
        p.add(o.x, o.se);
      }
      ea = stats::estimateOf(a.x, p, a.se, a.dof), eb = stats::estimateOf(b.x, p, b.se, b.dof);
    } else {
      ea = stats::estimateOf(a.x, a.se, a.dof), eb = stats::estimateOf(b.x, b.se, b.dof);
    }
    const auto d = stats::differenceOf(ea, eb);
    hit += d.lo <= mu_a - mu_b && mu_a - mu_b <= d.hi;
    // Null: b against a second draw of the same model.
    const Runs c = draw(g, mu_b, sb, se, n);
    const auto d0 = stats::differenceOf(stats::estimateOf(c.x, c.se, c.dof), eb);
    rejected += d0.p < 0.05;
  }
  if (reject0) *reject0 = static_cast<double>(rejected) / trials;
  return static_cast<double>(hit) / trials;
}
}  // namespace

TEST(Realisations, DifferenceIntervalCoversTheTrueDifferenceBetweenRealisations) {
  // Bed-to-bed scatter 3x the window error: the realisations' own spread must carry it.
  for (int n : {2, 3, 5}) {
    double rej = 0;
    const double cov = coverage(n, 6, 2, false, 2, 100 + n, &rej);
    std::printf("[coverage] own variance, n = %d, sb/se = 3: 95 %% interval covers %.3f, p < 0.05 under the null %.3f\n",
                n, cov, rej);
    EXPECT_GT(cov, 0.93) << n;
    EXPECT_LT(cov, 0.985) << n;
    EXPECT_LT(rej, 0.07) << n;
  }
}

TEST(Realisations, PooledVarianceOverModelsCoversWithItsDegreesOfFreedom) {
  const double cov = coverage(2, 6, 2, true, 8, 7);
  std::printf("[coverage] pooled over 8 models, n = 2, sb/se = 3: covers %.3f\n", cov);
  EXPECT_GT(cov, 0.93);
  EXPECT_LT(cov, 0.975);
}

TEST(Realisations, SingleRunIntervalIsRightOnlyWithoutBedScatter) {
  // One run: the window SE alone. Without bed scatter it covers; with it, it must not claim to.
  const double cov_clean = coverage(1, 0, 2, false, 2, 11);
  const double cov_scatter = coverage(1, 6, 2, false, 2, 12);
  std::printf("[coverage] one run each: covers %.3f without bed scatter, %.3f with sb/se = 3\n", cov_clean, cov_scatter);
  EXPECT_GT(cov_clean, 0.93);
  EXPECT_LT(cov_clean, 0.97);
  EXPECT_LT(cov_scatter, 0.6);
  SeededGauss g(3);
  const Runs a = draw(g, 0, 0, 2, 1);
  EXPECT_FALSE(stats::estimateOf(a.x, a.se, a.dof).between);
}

TEST(Realisations, AgreeingRealisationsAreNoMorePreciseThanTheirWindows) {
  const auto e = stats::estimateOf({10.0, 10.0, 10.0}, {2.0, 2.0, 2.0}, {30, 30, 30});
  EXPECT_DOUBLE_EQ(e.var_run, 4.0);
  EXPECT_NEAR(e.se(), 2.0 / std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(e.between);
}

namespace {
VariantResult variant(const std::string& name, const std::vector<std::pair<double, double>>& slip_dp, double sink_m) {
  VariantResult v;
  v.name = name;
  for (const auto& [s, dp] : slip_dp) {
    CaseResult k;
    k.slip = s, k.omega_rad_s = 2;
    k.summary.dp_N = dp, k.summary.dp_se_N = 0.5, k.summary.n_eff_dp = 20;
    k.summary.sinkage_m = sink_m, k.summary.sinkage_se_m = 2e-4, k.summary.n_eff_sinkage = 20;
    k.summary.steady = true;
    v.cases.push_back(k);
  }
  return v;
}
}  // namespace

TEST(Converge, APlantedChangeIsFlaggedAndNoChangeIsNot) {
  ConvergeConfig c;
  c.slips = {0.1, 0.3};
  c.realisations = 2;
  c.levels = {{ConvergeFactor::BedWidth, 1.5}, {ConvergeFactor::TimeStep, 0.5}};
  // Two realisations each; bed scatter about 1 N. Width moves DP by +12 N at 0.3; dt moves nothing.
  std::vector<VariantResult> res = {
      variant("baseline-s1", {{0.1, 6.0}, {0.3, 29.0}}, 0.005), variant("baseline-s2", {{0.1, 7.2}, {0.3, 30.1}}, 0.0052),
      variant("w-s1", {{0.1, 6.3}, {0.3, 41.5}}, 0.0051),        variant("w-s2", {{0.1, 7.0}, {0.3, 41.9}}, 0.0050),
      variant("dt-s1", {{0.1, 6.1}, {0.3, 29.4}}, 0.0050),       variant("dt-s2", {{0.1, 7.4}, {0.3, 29.8}}, 0.0051)};
  const std::vector<std::string> lv = {"baseline", "baseline", "bed_width-x1.5", "bed_width-x1.5", "time_step-x0.5",
                                       "time_step-x0.5"};
  const auto R = analyseConvergence(c, lv, res);
  ASSERT_EQ(R.rows.size(), 6u);
  for (const auto& row : R.rows) {
    if (row.level == "bed_width-x1.5" && row.slip == 0.3) {
      EXPECT_NEAR(row.ddp.diff.d, 41.7 - 29.55, 1e-9);
      EXPECT_FALSE(row.ddp.pass);
    }
    if (row.level == "time_step-x0.5") {
      EXPECT_TRUE(row.ddp.pass) << row.slip;
      EXPECT_TRUE(row.dsinkage.pass) << row.slip;
    }
  }
  ASSERT_EQ(R.factors.size(), 2u);
  EXPECT_EQ(R.factors[0].name, "bed_width");
  EXPECT_FALSE(R.factors[0].converged());
  EXPECT_FALSE(R.factors[0].pass);
  EXPECT_TRUE(R.factors[1].converged());
}

TEST(Converge, LevelNamesAreFolderNamesAndTheBaselineIsRefused) {
  EXPECT_EQ((ConvergeLevel{ConvergeFactor::GrainSize, 0.67}.name()), "grain_size-x0.67");
  EXPECT_EQ((ConvergeLevel{ConvergeFactor::StartX, 0.05}.name()), "start_x+0.05");
  EXPECT_THROW(convergeFactorFromName("bed_size"), std::invalid_argument);
}

TEST(Converge, DriveTimeLengthensTheBedByTheFastestCasesExtraTravel) {
  WheelRunConfig b = presetWheel("quick");
  b.slips = {0.1, 0.3};
  b.omegas = {2};
  YAML::Node node;
  const YAML::Node set = convergeSet({ConvergeFactor::DriveTime, 2}, b, node);
  const double v = b.rig.geometry.radius_m * 2 * (1 - 0.1);
  EXPECT_NEAR(set["rig"]["drive_time_s"].as<double>(), 2 * b.rig.drive_time_s, 1e-12);
  EXPECT_NEAR(set["bed"]["bed"]["length_m"].as<double>(), b.bed_spec.length_m + v * b.rig.drive_time_s, 1e-12);
}

#include <filesystem>
#include <fstream>

#include "studies/verdict/verdict.hpp"

namespace {
// Column `name`'s realisations: DP = dp(slip) + offset_k, one VariantResult per realisation.
std::vector<VariantResult> column(const std::string& name, double shift, const std::vector<double>& offsets) {
  std::vector<VariantResult> out;
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    std::vector<std::pair<double, double>> pts;
    for (double s : {0.0, 0.1, 0.3, 0.7}) pts.push_back({s, 20 * s + shift + offsets[k]});
    out.push_back(variant(name + "-s" + std::to_string(k + 1), pts, 0.005 + 1e-4 * offsets[k]));
  }
  return out;
}
VerdictConfig twoColumns() {
  VerdictConfig c;
  c.slips = {0, 0.1, 0.3, 0.7};
  c.columns = {{"angular", YAML::Node(), 3, {}, {}}, {"round", YAML::Node(), 3, {}, {}}};
  c.compare = {{"angular", "round"}};
  return c;
}
}  // namespace

TEST(Verdict, APlantedLowSlipGainIsReportedWithItsInterval) {
  // Angular grains pull 8 N more at every slip; realisation offsets of about 1 N.
  auto res = column("angular", 8, {-1.0, 0.2, 0.9});
  for (auto& v : column("round", 0, {0.7, -0.8, 0.1})) res.push_back(v);
  const std::vector<std::string> col = {"angular", "angular", "angular", "round", "round", "round"};
  const VerdictConfig c = twoColumns();
  const auto R = analyseVerdict(c, col, res);
  ASSERT_EQ(R.pairs.size(), 1u);
  const auto& P = R.pairs[0];
  ASSERT_EQ(P.points.size(), 4u);
  for (const auto& q : P.points) {
    EXPECT_NEAR(q.dp.d, 8 + (0.1 / 3) - 0.0, 1e-9);  // mean offsets 0.0333 and 0.0
    EXPECT_GT(q.dp.lo, 0);
    EXPECT_LT(q.dp.lo, q.dp.d);
    EXPECT_GT(q.dp.hi, q.dp.d);
  }
  EXPECT_NE(P.sentence.find("angular raises DP at every one of them"), std::string::npos) << P.sentence;
  EXPECT_EQ(P.sentence.find("i = 0.7"), std::string::npos) << "0.7 is above low_slip_max: " << P.sentence;
}

TEST(Verdict, NoPlantedDifferenceIsNotCalledAGain) {
  auto res = column("angular", 0, {-1.0, 0.2, 0.9});
  for (auto& v : column("round", 0, {0.7, -0.8, 0.1})) res.push_back(v);
  const std::vector<std::string> col = {"angular", "angular", "angular", "round", "round", "round"};
  const auto R = analyseVerdict(twoColumns(), col, res);
  EXPECT_NE(R.pairs[0].sentence.find("no difference is resolved"), std::string::npos) << R.pairs[0].sentence;
}

TEST(Verdict, ConfigErrorsNameTheFieldAndTheFix) {
  const auto dir = std::filesystem::temp_directory_path() / "interlock_verdict_cfg";
  std::filesystem::create_directories(dir);
  auto load = [&](const std::string& body) {
    const auto p = (dir / "v.yaml").string();
    std::ofstream(p) << "preset: quick\n" << body;
    try {
      loadVerdictConfig(p);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(load("columns: [{name: a}]\n").find("at least two columns"), std::string::npos);
  EXPECT_NE(load("columns: [{name: a}, {name: b, lanes: [0.1, 0.3], realisations: 2}]\n").find("lanes or realisations"),
            std::string::npos);
  EXPECT_NE(load("columns: [{name: a}, {name: b}]\ncompare: [[a, c]]\n").find("compare.0"), std::string::npos);
  EXPECT_NE(load("slips: [0.1]\ncolumns: [{name: a}, {name: b, slips: [0.3]}]\n").find("not in the study's slips"),
            std::string::npos);
  EXPECT_NE(load("columns: [{name: a, set: {bed: {bed: {seed: 4}}}}, {name: b}]\n").find("seed"), std::string::npos);
  EXPECT_EQ(load("columns: [{name: a}, {name: b, lanes: [0.11, 0.33]}]\n"), "no error");
}

TEST(Holm, AdjustedPValuesFollowTheStepDownDefinition) {
  // m = 3, p = (0.01, 0.04, 0.03): sorted 0.01, 0.03, 0.04 take 3 x 0.01 = 0.03, then
  // max(0.03, 2 x 0.03) = 0.06, then max(0.06, 1 x 0.04) = 0.06; each back in its place.
  const auto a = stats::holmAdjusted({0.01, 0.04, 0.03});
  ASSERT_EQ(a.size(), 3u);
  EXPECT_DOUBLE_EQ(a[0], 0.03);
  EXPECT_DOUBLE_EQ(a[1], 0.06);
  EXPECT_DOUBLE_EQ(a[2], 0.06);
  // Capped at 1; one test is its own family.
  const auto b = stats::holmAdjusted({0.5, 0.6});
  EXPECT_DOUBLE_EQ(b[0], 1.0);
  EXPECT_DOUBLE_EQ(b[1], 1.0);
  EXPECT_DOUBLE_EQ(stats::holmAdjusted({0.02})[0], 0.02);
  EXPECT_TRUE(stats::holmAdjusted({}).empty());
}

TEST(Verdict, WithNoDifferenceTheSentenceNamesOneAtMostAtTheFamilyWiseRate) {
  // Two columns of the same model, 3 realisations each, a bed offset of sd 3 N drawn anew at each
  // of the 3 low slips (independent slips: where a per-slip rule errs most often). The sentence
  // may name a difference (a "raises" or "lowers") in at most 5 % of the trials; each slip's
  // unadjusted 95 % interval alone would name one in about 1 - 0.95^3 = 14 %.
  SeededGauss g(20261220);
  const int trials = 2000;
  int named = 0, named_raw = 0;
  VerdictConfig c = twoColumns();
  const std::vector<std::string> col = {"angular", "angular", "angular", "round", "round", "round"};
  for (int t = 0; t < trials; ++t) {
    std::vector<VariantResult> res;
    for (int k = 0; k < 6; ++k) {
      std::vector<std::pair<double, double>> pts;
      for (double s : c.slips) pts.push_back({s, 20 * s + 3 * g()});
      res.push_back(variant(col[k] + "-s" + std::to_string(k % 3 + 1), pts, 0.005));
    }
    const auto R = analyseVerdict(c, col, res);
    const auto& P = R.pairs[0];
    named += P.sentence.find("raises") != std::string::npos || P.sentence.find("lowers") != std::string::npos;
    bool any = false;
    for (const auto& q : P.points) any = any || (q.slip <= c.low_slip_max + 1e-12 && (q.dp.lo > 0 || q.dp.hi < 0));
    named_raw += any;
  }
  const double rate = static_cast<double>(named) / trials, raw = static_cast<double>(named_raw) / trials;
  const double mc = std::sqrt(0.05 * 0.95 / trials);  // Monte Carlo SE of a 5 % rate
  EXPECT_LE(rate, 0.05 + 3 * mc) << "family-wise false naming rate " << rate;
  EXPECT_GT(raw, 0.05 + 3 * mc) << "the unadjusted rule should overshoot (else this test could not fail): " << raw;
  std::printf("no difference: sentence names one in %.3f of %d trials (unadjusted per-slip rule: %.3f)\n", rate, trials, raw);
}

TEST(Verdict, APlantedGainAtOneLowSlipIsStillNamedAfterTheAdjustment) {
  // 12 N more at i = 0.1 only, bed offsets of ~1 N: Holm keeps the power for a clear effect.
  auto res = column("angular", 0, {-1.0, 0.2, 0.9});
  for (auto& v : res)
    for (auto& k : v.cases)
      if (k.slip == 0.1) k.summary.dp_N += 12;
  for (auto& v : column("round", 0, {0.7, -0.8, 0.1})) res.push_back(v);
  const std::vector<std::string> col = {"angular", "angular", "angular", "round", "round", "round"};
  const auto R = analyseVerdict(twoColumns(), col, res);
  const auto& P = R.pairs[0];
  EXPECT_NE(P.sentence.find("raises DP at i = 0.1"), std::string::npos) << P.sentence;
  EXPECT_NE(P.sentence.find("is not resolved at i = 0 and i = 0.3"), std::string::npos) << P.sentence;
  EXPECT_NE(P.sentence.find("Holm-adjusted p over the 3 slips < 0.05"), std::string::npos) << P.sentence;
  for (const auto& q : P.points) {
    if (q.slip > 0.3) {
      EXPECT_EQ(q.dp_p_holm, -1) << "above low_slip_max, outside the family";
    } else {
      EXPECT_GE(q.dp_p_holm, q.dp.p);
    }
  }
}

// One realisation per column: each has only its run's window SE (0.5 N here), which misses the
// bed-to-bed scatter. A planted 8 N gain is 11 of those SEs, yet the sentence may not call it
// resolved: it reports the interval and says why.
TEST(Verdict, ASingleRealisationPerColumnIsNeverCalledResolved) {
  auto res = column("angular", 8, {0.0});
  for (auto& v : column("round", 0, {0.0})) res.push_back(v);
  VerdictConfig c = twoColumns();
  for (auto& col : c.columns) col.realisations = 1;
  const auto R = analyseVerdict(c, {"angular", "round"}, res);
  const auto& P = R.pairs[0];
  ASSERT_FALSE(P.points.empty());
  for (const auto& q : P.points) {
    EXPECT_FALSE(q.between);
    EXPECT_LT(q.dp.p, 1e-3) << "the window SEs alone would call it resolved";
  }
  EXPECT_EQ(P.sentence.find("raises DP"), std::string::npos) << P.sentence;
  EXPECT_NE(P.sentence.find("no difference is resolved"), std::string::npos) << P.sentence;
  EXPECT_NE(P.sentence.find("single realisation"), std::string::npos) << P.sentence;
}
