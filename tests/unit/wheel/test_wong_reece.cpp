// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>

#include "wheel/wong_reece.hpp"

using namespace interlock;
using namespace interlock::terra;

namespace {
// Frictionless, cohesionless Bekker soil with n = 1 and theta_m = theta2 = 0: only the front
// normal stress acts, and the integrals have closed forms.
SoilParams linearSoil(double K) {
  SoilParams s;
  s.form = SoilParams::Form::Bekker;
  s.k_c = 0;
  s.k_phi = K;
  s.n = 1;
  s.c_Pa = 0;
  s.phi_deg = 0;
  s.c1 = s.c2 = 0;
  s.theta2_deg = 0;
  return s;
}
}  // namespace

TEST(WongReece, NOneVerticalForceAndCompactionResistanceMatchClosedForms) {
  const WheelParams w;
  const SoilParams s = linearSoil(8e5);
  for (double z : {0.002, 0.01, 0.03}) {
    const WheelResult r = wongReeceAtSinkage(w, s, 0.3, z);
    const double th1 = std::acos(1 - z / w.radius_m), K = s.k_phi, R = w.radius_m, b = w.width_m;
    const double W = K * R * R * b * (th1 / 2 - std::sin(2 * th1) / 4);
    const double Rc = K * R * R * b * std::pow(1 - std::cos(th1), 2) / 2;
    EXPECT_NEAR(r.vertical_force_N, W, 1e-10 * W) << "z = " << z;
    EXPECT_NEAR(r.compaction_resistance_N, Rc, 1e-10 * Rc);
    EXPECT_EQ(r.torque_Nm, 0.0);  // no shear strength, no torque
    EXPECT_NEAR(r.drawbar_pull_N, -Rc, 1e-10 * Rc);
  }
}

TEST(WongReece, LargeWheelSinkageTendsToBekkersClosedForm) {
  // Bekker: z0 = [3 W / ((3 - n) b K sqrt(2 r))]^(2 / (2 n + 1)), small-angle; n = 1.
  WheelParams w;
  w.radius_m = 20.0;
  const SoilParams s = linearSoil(8e5);
  const double W = 110;
  const double z0 = std::pow(3 * W / (2 * w.width_m * s.k_phi * std::sqrt(2 * w.radius_m)), 2.0 / 3.0);
  const WheelResult r = wongReece(w, s, 0.0, W);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.sinkage_m, z0, 1e-3 * z0);
}

TEST(WongReece, SlipDefinitionsRoundTripThroughTheVelocityRatio) {
  for (double i : {0.0, 0.1, 0.5, 0.99}) EXPECT_NEAR(1 - velocityRatio(i), i, 1e-15);
  for (double i : {-0.1, -0.5, -0.9}) EXPECT_NEAR(1 / velocityRatio(i) - 1, i, 1e-15);
  EXPECT_TRUE(std::isinf(velocityRatio(-1)));
}
