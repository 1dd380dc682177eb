// SPDX-License-Identifier: GPL-3.0-or-later
// Measured-data CSV: units converted to SI, bad files named with the line/column and the fix;
// calibration's best point and its delta-chi2 region; sweep misfit arithmetic.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "studies/calibrate/calibrate.hpp"
#include "studies/config/yaml_check.hpp"
#include "studies/io/measured.hpp"
#include "studies/sweep/sweep.hpp"

using namespace interlock::studies;
namespace fs = std::filesystem;

namespace {
// Five metadata lines: the column header is line 6, the first data row line 7.
const char* kHeader =
    "# interlock measured wheel data v1\n# wheel: MER, r 0.13 m\n# load_N: 110\n# soil: test soil\n# source: unit test\n";

std::string writeCsv(const std::string& name, const std::string& text) {
  const fs::path d = fs::temp_directory_path() / "interlock_measured_test";
  fs::create_directories(d);
  const std::string p = (d / name).string();
  std::ofstream(p) << text;
  return p;
}

std::string errorOf(const std::string& name, const std::string& text) {
  const std::string p = writeCsv(name, text);
  try {
    readMeasured(p);
  } catch (const interlock::yamlcheck::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MeasuredData, ReadsUnitsIntoSiAndSortsBySlip) {
  const std::string p = writeCsv("ok.csv", std::string(kHeader) +
                                               "sinkage_mm,sinkage_sd_mm,slip,dp_kN,dp_sd_N,torque_Nm,torque_sd_Nm\n"
                                               "12.5,1.0,0.3,0.025,2.0,3.0,0.2\n"
                                               "8.0,0.5,0.0,-0.004,1.5,1.0,0.1\n");
  const MeasuredData d = readMeasured(p);
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.load_N, 110);
  EXPECT_TRUE(d.has_torque);
  EXPECT_EQ(d.points[0].slip, 0.0);
  EXPECT_DOUBLE_EQ(d.points[1].sinkage_m, 12.5e-3);
  EXPECT_DOUBLE_EQ(d.points[1].dp_N, 25.0);
  EXPECT_DOUBLE_EQ(d.points[0].dp_N, -4.0);
  EXPECT_DOUBLE_EQ(d.points[1].sinkage_sd_m, 1e-3);
  EXPECT_EQ(d.meta.at("source"), "unit test");
  // The writer's text reads back to the same values.
  const MeasuredData e = readMeasured(writeCsv("round.csv", measuredCsv(d)));
  ASSERT_EQ(e.points.size(), 2u);
  EXPECT_DOUBLE_EQ(e.points[1].sinkage_m, d.points[1].sinkage_m);
  EXPECT_DOUBLE_EQ(e.points[1].torque_sd_Nm, d.points[1].torque_sd_Nm);
  EXPECT_EQ(e.meta.at("soil"), "test soil");
}

TEST(MeasuredData, BadFilesNameTheLineColumnAndFix) {
  const std::string H = kHeader;
  EXPECT_NE(errorOf("nosd.csv", H + "slip,dp_N,sinkage_mm,sinkage_sd_mm\n0.1,1,5,1\n").find("dp needs both its value column"),
            std::string::npos);
  EXPECT_NE(errorOf("noquantity.csv", H + "slip\n0.1\n").find("no measured quantity"), std::string::npos);
  EXPECT_NE(errorOf("nounit.csv", H + "slip,dp,dp_sd_N,sinkage_m,sinkage_sd_m\n0.1,1,1,0.01,0.001\n")
                .find("column 'dp' is not known or has no unit (name it dp_N or dp_kN)"),
            std::string::npos);
  EXPECT_NE(errorOf("range.csv", H + "slip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n1.5,1,1,0.01,0.001\n")
                .find("line 7: slip 1.5 is outside -1..1"),
            std::string::npos);
  EXPECT_NE(errorOf("dup.csv", H + "slip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n0.1,1,1,0.01,0.001\n0.1,2,1,0.01,0.001\n")
                .find("line 8: slip 0.1 is listed twice (also line 7)"),
            std::string::npos);
  EXPECT_NE(errorOf("nan.csv", H + "slip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n0.1,abc,1,0.01,0.001\n")
                .find("column 'dp_N': 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(errorOf("sd0.csv", H + "slip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n0.1,1,0,0.01,0.001\n")
                .find("a spread must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf("meta.csv", "# wheel: x\n# load_N: 110\n# soil: y\nslip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n0,1,1,0.01,0.001\n")
                .find("metadata 'source' is missing"),
            std::string::npos);
  EXPECT_NE(errorOf("load.csv", "# wheel: x\n# load_N: heavy\n# soil: y\n# source: z\nslip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n0,1,1,0.01,0.001\n")
                .find("metadata 'load_N': 'heavy'"),
            std::string::npos);
  EXPECT_NE(errorOf("short.csv", H + "slip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n0,1,1\n").find("3 values for 5 columns"),
            std::string::npos);
  EXPECT_NE(errorOf("missing.csv", "").find("no header row"), std::string::npos);
  EXPECT_NE(errorOf("empty_cell.csv", H + "slip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n0.1,,1,0.01,0.001\n")
                .find("column 'dp_N': '' is not a number"),
            std::string::npos);
  EXPECT_NE(errorOf("inf.csv", H + "slip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n0.1,inf,1,0.01,0.001\n")
                .find("column 'dp_N': 'inf' is not a number"),
            std::string::npos);
  // Units the header names but the values contradict.
  EXPECT_NE(errorOf("mm_as_m.csv", H + "slip,dp_N,dp_sd_N,sinkage_m,sinkage_sd_m\n0.1,10,1,15,1\n")
                .find("line 7: column 'sinkage_m': sinkage 15.000000 m is more than half a metre: the values look like "
                      "millimetres; name the column sinkage_mm"),
            std::string::npos);
  EXPECT_NE(errorOf("m_as_mm.csv", H + "slip,dp_N,dp_sd_N,sinkage_mm,sinkage_sd_mm\n0.1,10,1,0.015,0.001\n0.3,12,1,0.02,0.001\n")
                .find("column 'sinkage_mm': every sinkage is below 0.1 mm (largest 0.020000 mm): the values look like "
                      "metres; name the column sinkage_m"),
            std::string::npos);
  EXPECT_NE(errorOf("n_as_kn.csv", H + "slip,dp_kN,dp_sd_N,sinkage_m,sinkage_sd_m\n0.1,25,1,0.01,0.001\n")
                .find("line 7: column 'dp_kN': |DP| 25000.000000 N is over 10x the load"),
            std::string::npos);
  try {
    readMeasured("/no/such/file.csv");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/file.csv: cannot open"), std::string::npos);
  }
}

namespace {
CaseResult fakeCase(double slip, double dp, double sink) {
  CaseResult c;
  c.slip = slip, c.omega_rad_s = 2;
  c.summary.slip = slip, c.summary.dp_N = dp, c.summary.dp_se_N = 0;
  c.summary.sinkage_m = sink, c.summary.sinkage_se_m = 0, c.summary.steady = true;
  return c;
}
}  // namespace

TEST(SweepMisfit, ChiSquareAndRmseFollowFromResidualsOverSpread) {
  MeasuredData m;
  m.points = {{0.0, 10, 2, 0.010, 0.001}, {0.3, 20, 2, 0.020, 0.002}};
  VariantResult v;
  v.cases = {fakeCase(0.0, 12, 0.011), fakeCase(0.3, 20, 0.016), fakeCase(0.7, 99, 0.1)};  // 0.7 not measured
  const Misfit f = misfitOf(v, m);
  ASSERT_EQ(f.points.size(), 2u);
  // (2/2)^2 + (1/1)^2 + 0 + (4/2)^2 = 1 + 1 + 4
  EXPECT_NEAR(f.chi2, 6.0, 1e-9);
  EXPECT_EQ(f.n, 4);
  EXPECT_NEAR(f.rmse_dp_N, std::sqrt((4.0 + 0.0) / 2), 1e-12);
  EXPECT_NEAR(f.rmse_sinkage_m, std::sqrt((1e-6 + 16e-6) / 2), 1e-12);
  const Misfit g = misfitOf(v, m, {0.3});
  EXPECT_EQ(g.points.size(), 1u);
  EXPECT_NEAR(g.chi2, 4.0, 1e-9);
}

TEST(Calibration, BestPointIsTheChiSquareMinimumWithItsDeltaChiSquareRegion) {
  // A bowl chi2 = ((p - 0.60)/0.01)^2 + ((mu - 0.55)/0.25)^2 over a 3 x 3 grid.
  CalibrationResult r;
  for (double p : {0.58, 0.60, 0.62})
    for (double mu : {0.3, 0.55, 0.8}) {
      GridPoint g{p, mu, gridName(p, mu), {}, true};
      g.fit.chi2 = std::pow((p - 0.60) / 0.01, 2) + std::pow((mu - 0.55) / 0.25, 2);
      g.fit.n = 6;
      r.grid.push_back(g);
    }
  pickBest(r);
  ASSERT_GE(r.best, 0);
  EXPECT_DOUBLE_EQ(r.grid[r.best].packing, 0.60);
  EXPECT_DOUBLE_EQ(r.grid[r.best].friction, 0.55);
  // Packing neighbours are 4 above the minimum (outside 2.30); friction neighbours 1 (inside).
  EXPECT_DOUBLE_EQ(r.packing_lo, 0.60);
  EXPECT_DOUBLE_EQ(r.packing_hi, 0.60);
  EXPECT_DOUBLE_EQ(r.friction_lo, 0.3);
  EXPECT_DOUBLE_EQ(r.friction_hi, 0.8);
  EXPECT_TRUE(r.at_edge);  // the friction region reaches both grid edges
  EXPECT_EQ(gridName(0.6, 0.55), "p0.600_mu0.55");
  // An unfinished point is never the best, however small its partial chi2.
  r.grid[0].complete = false;
  r.grid[0].fit.chi2 = -1;
  pickBest(r);
  EXPECT_DOUBLE_EQ(r.grid[r.best].packing, 0.60);
}

// Any subset of DP, sinkage and torque: a DP-only file (the common lab case) is read, written back
// with its own columns only, and scored on DP alone (one residual per slip, not two).
TEST(MeasuredData, ADpOnlyFileIsReadAndScoredOnDpAlone) {
  const fs::path f = fs::temp_directory_path() / "interlock_dp_only.csv";
  std::ofstream(f) << kHeader << "slip,dp_N,dp_sd_N\n0.3,20,2\n0.0,5,1\n";
  const MeasuredData d = readMeasured(f.string());
  EXPECT_TRUE(d.has_dp);
  EXPECT_FALSE(d.has_sinkage);
  EXPECT_FALSE(d.has_torque);
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_DOUBLE_EQ(d.points[0].dp_N, 5);
  const std::string back = measuredCsv(d);
  EXPECT_NE(back.find("slip,dp_N,dp_sd_N\n"), std::string::npos) << back;
  EXPECT_EQ(back.find("sinkage"), std::string::npos) << back;
  // Scoring: residuals 3 N and -2 N over sigma^2 = 1 + 0.5^2 and 4 + 0.5^2; the simulated sinkage,
  // which the data cannot check, does not enter.
  VariantResult v;
  for (double s : {0.0, 0.3}) {
    CaseResult c{};
    c.slip = s, c.omega_rad_s = 2;
    c.summary.dp_N = s == 0.0 ? 8 : 18, c.summary.dp_se_N = 0.5, c.summary.sinkage_m = 0.05, c.summary.sinkage_se_m = 1e-3;
    v.cases.push_back(c);
  }
  const Misfit m = misfitOf(v, d);
  EXPECT_EQ(m.n, 2);
  EXPECT_NEAR(m.chi2, 9 / 1.25 + 4 / 4.25, 1e-12);
  EXPECT_EQ(m.rmse_sinkage_m, 0.0);
  // A sinkage-only file the same way.
  std::ofstream(f) << kHeader << "slip,sinkage_mm,sinkage_sd_mm\n0.0,40,1\n";
  const MeasuredData k = readMeasured(f.string());
  EXPECT_FALSE(k.has_dp);
  EXPECT_TRUE(k.has_sinkage);
  const Misfit mk = misfitOf(v, k);
  EXPECT_EQ(mk.n, 1);
  EXPECT_NEAR(mk.chi2, std::pow(0.010, 2) / (1e-6 + 1e-6), 1e-9);
}
