// SPDX-License-Identifier: GPL-3.0-or-later
// interlock diagnose's pure parts: the chi-square tail that decides "within noise", the mobility
// regimes, the misfit of a prediction (residuals over measured spread and realisation noise) and
// the default candidates derived from a baseline.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "studies/config/wheel_config.hpp"
#include "studies/diagnose.hpp"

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
