// SPDX-License-Identifier: GPL-3.0-or-later
// Triaxial test (bed/triaxial.hpp): the servo, the stages, the summary and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "bed/triaxial.hpp"

using namespace interlock;
using namespace interlock::bed;

namespace {
// A small sphere sample sheared a short way: cheap enough to run several times. Spheres of the
// test's size (d = 4 mm), sigma3 = 10 kPa.
TriaxialSpec smallSpec(double friction, int threads) {
  TriaxialSpec s;
  s.grain.kind = GrainKind::Sphere;
  s.grain.size.d_m = 4e-3;
  s.grains = 150;
  s.friction = friction;
  s.prep_friction = 0.1;
  s.confining_Pa = 10e3;
  s.inertial_number = 5e-3;
  s.max_strain = 0.08;
  s.output_strain = 0.002;
  s.threads = threads;
  return s;
}

// Runs are shared between tests (each costs seconds): keyed by friction and thread count.
const TriaxialResult& run(double friction, int threads) {
  static std::map<std::pair<double, int>, TriaxialResult> cache;
  auto key = std::make_pair(friction, threads);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, runTriaxial(smallSpec(friction, threads))).first;
  return it->second;
}
// One thread unless the test is about threads: 150 grains are too few to gain from a second one.
const TriaxialResult& run(double friction) { return run(friction, 1); }
}  // namespace

TEST(TriaxialSummary, FindsPeakResidualAndDilatancyOfAKnownCurve) {
  // phi rises linearly to 40 deg at 5 % strain and falls to 30 deg at 10 %, then stays there;
  // ev = -0.5 e1 (dilatancy rate D = 0.5, sin psi = D / (2 + D) = 0.2) up to 10 %, then constant.
  TriaxialResult r;
  for (int i = 1; i <= 100; ++i) {
    TriaxialSample s;
    s.axial_strain = 0.002 * i;
    const double e = s.axial_strain;
    s.phi_deg = e <= 0.05 ? 40 * e / 0.05 : (e <= 0.1 ? 40 - 10 * (e - 0.05) / 0.05 : 30);
    const double sn = std::sin(s.phi_deg * M_PI / 180);
    s.stress_ratio = (1 + sn) / (1 - sn);
    s.volumetric_strain = e <= 0.1 ? -0.5 * e : -0.05;
    r.curve.push_back(s);
  }
  summariseTriaxial(r, 0.2);
  // Smoothing over +-0.5 % strain (3 samples of 0.2 %) flattens the tip of the peak by at most
  // its slope x window, and shifts the peak of this lopsided tip towards the gentler side by less
  // than the half-window.
  EXPECT_NEAR(r.peak_strain, 0.05, 0.0061);
  EXPECT_NEAR(r.peak_phi_deg, 40, 2.5);
  EXPECT_LT(r.peak_phi_deg, 40 + 1e-9);
  EXPECT_NEAR(r.residual_phi_deg, 30, 1e-9);
  EXPECT_NEAR(r.max_dilatancy_rate, 0.5, 1e-9);
  EXPECT_NEAR(r.max_dilatancy_deg, std::asin(0.2) * 180 / M_PI, 1e-9);
  EXPECT_LE(r.strain_at_max_dilatancy, 0.09 + 1e-12);
}

TEST(TriaxialSummary, MobilisedFrictionAngleOfAStressRatio) {
  // s1/s3 = 3 is the textbook phi = 30 deg: sin phi = (3 - 1) / (3 + 1) = 1/2.
  EXPECT_NEAR(mobilisedFrictionDeg(30e3, 10e3), 30, 1e-12);
  EXPECT_NEAR(mobilisedFrictionDeg(10e3, 10e3), 0, 1e-12);
}

TEST(Triaxial, IsotropicStageReachesTheConfiningPressure) {
  const auto& r = run(0.5);
  EXPECT_TRUE(r.iso_reached);
  EXPECT_LT(r.iso_stress_error, 0.03);  // tolerance 1 % on interval means; instantaneous within 3 %
  EXPECT_GT(r.initial_packing, 0.5);
  EXPECT_LT(r.initial_packing, 0.7);
  EXPECT_GT(r.initial_coordination, 3.0);  // a jammed, load-bearing sample
}

TEST(Triaxial, LateralServoHoldsSigma3WhileShearing) {
  const auto& r = run(0.5);
  ASSERT_GE(r.curve.size(), 30u);
  EXPECT_NEAR(r.curve.back().axial_strain, 0.08, 0.003);
  // 150 grains: a lateral wall has ~20 contacts, and single rearrangements move its stress by a
  // few percent within one output interval; the servo keeps the mean on target.
  double mean_dev = 0;
  for (const auto& s : r.curve) {
    mean_dev += std::abs(s.sigma3_Pa / 10e3 - 1) / r.curve.size();
    EXPECT_NEAR(s.sigma_x_Pa / 10e3, 1.0, 0.08) << "at e1 = " << s.axial_strain;
    EXPECT_NEAR(s.sigma_y_Pa / 10e3, 1.0, 0.08) << "at e1 = " << s.axial_strain;
  }
  EXPECT_LT(mean_dev, 0.015);
  EXPECT_LT(r.sigma3_max_deviation, 0.06);
  // A sheared sample carries a deviatoric load: s1 well above s3.
  EXPECT_GT(r.peak_stress_ratio, 1.5);
  EXPECT_LT(r.inertial_number, 6e-3);
}

TEST(Triaxial, LateralWallsFollowTheDilationWhateverTheSpecsSpeedCap) {
  // A lateral wall must move out at (1 + D) / 2 x rate x L / 2 for a dilatancy rate D: here
  // (rate 2.3 /s, L 20 mm) ~0.015 m/s at D = 0.3. A wall-speed cap of 0.005 m/s in the spec
  // (the isotropic stage's) would leave the walls behind the dilating sample, and sigma3 climbed
  // to 6x its target before the shear-stage cap followed the rate and the cell (it did the same,
  // to 13x, for 2,000 tri-spheres in a 77 mm cell under the default 0.05 m/s).
  TriaxialSpec s = smallSpec(0.5, 1);
  s.servo.max_speed_m_s = 0.005;
  const TriaxialResult r = runTriaxial(s);
  ASSERT_TRUE(r.iso_reached);
  EXPECT_GT(r.max_dilatancy_rate, 0.1) << "the sample must dilate for the test to mean anything";
  EXPECT_LT(r.sigma3_max_deviation, 0.08);
  EXPECT_TRUE(r.sigma3_held);
}

TEST(Triaxial, ASigma3ThatStraysBeyondItsToleranceMarksTheTestInvalid) {
  // The same quick-rate run judged against a tolerance tighter than its measured deviation.
  TriaxialSpec s = smallSpec(0.5, 1);
  const TriaxialResult& ok = run(0.5);
  ASSERT_TRUE(ok.sigma3_held);
  s.sigma3_tolerance = 0.5 * ok.sigma3_max_deviation;
  const TriaxialResult r = runTriaxial(s);
  EXPECT_DOUBLE_EQ(r.sigma3_max_deviation, ok.sigma3_max_deviation);  // the same run, judged again
  EXPECT_FALSE(r.sigma3_held);
}

TEST(Triaxial, FrictionlessGrainsMobiliseLessFrictionThanFrictionalOnes) {
  const auto& a = run(0.0);
  const auto& b = run(0.5);
  // Frictionless spheres: phi of a few degrees (Peyneau & Roux 2008: sin phi ~ 0.1 at the
  // critical state); mu = 0.5: tens of degrees. A margin of 8 degrees is far from both.
  EXPECT_LT(a.peak_phi_deg + 8, b.peak_phi_deg);
  EXPECT_LT(a.residual_phi_deg + 5, b.residual_phi_deg);
  // Frictional grains dilate more than frictionless ones.
  EXPECT_LT(a.max_dilatancy_rate, b.max_dilatancy_rate);
}

TEST(Triaxial, SameCurveAtOneAndTwoThreads) {
  // A smaller, shorter run: determinism needs no long curve, and two threads on 80 grains gain
  // nothing (fork/join per step dominates), so the test only pays for it.
  TriaxialSpec s1 = smallSpec(0.5, 1);
  s1.grains = 80;
  s1.max_strain = 0.03;
  s1.output_strain = 0.001;
  TriaxialSpec s2 = s1;
  s2.threads = 2;
  const TriaxialResult a = runTriaxial(s1), b = runTriaxial(s2);
  ASSERT_GE(a.curve.size(), 25u);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (size_t i = 0; i < a.curve.size(); ++i) {
    EXPECT_EQ(a.curve[i].sigma1_Pa, b.curve[i].sigma1_Pa) << i;
    EXPECT_EQ(a.curve[i].volumetric_strain, b.curve[i].volumetric_strain) << i;
  }
  EXPECT_EQ(a.steps, b.steps);
}

TEST(Triaxial, RejectsBadSpecsWithTheField) {
  TriaxialSpec s = smallSpec(0.5, 1);
  s.confining_Pa = 0;
  EXPECT_THROW(s.validate("t"), std::invalid_argument);
  s = smallSpec(0.5, 1);
  s.max_strain = 0.8;
  try {
    s.validate("t");
    FAIL() << "max_strain 0.8 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_strain"), std::string::npos);
  }
}
