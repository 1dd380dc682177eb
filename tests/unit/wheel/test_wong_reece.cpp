// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "studies/config/soil_file.hpp"
#include "studies/config/yaml_check.hpp"
#include "wheel/wong_reece.hpp"

using namespace interlock;
using namespace interlock::terra;

namespace {
const std::string kSoils = INTERLOCK_SOURCE_DIR "/wheel/soils/";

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
std::string writeTmp(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + name;
  std::ofstream(p) << text;
  return p;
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

TEST(WongReece, EquilibriumCarriesTheLoad) {
  for (const char* f : {"mms_default.yaml", "transcribed/mms_set_a.yaml", "transcribed/mms_set_b.yaml", "lunar_generic.yaml"}) {
    const SoilParams s = loadSoil(kSoils + f);
    for (double i : {-0.7, -0.2, 0.0, 0.1, 0.5, 0.99})
      for (double load : {50.0, 110.0, 200.0}) {
        const WheelResult r = wongReece(WheelParams{}, s, i, load);
        ASSERT_TRUE(r.converged) << f << " i = " << i;
        EXPECT_NEAR(r.vertical_force_N, load, 1e-6 * load) << f << " i = " << i;
        EXPECT_GT(r.sinkage_m, 0);
      }
  }
}

TEST(WongReece, LinearShearDisplacementGivesNoShearThrustAtZeroSlip) {
  WheelParams w;
  w.linear_shear_displacement = true;
  const SoilParams s = loadSoil(kSoils + "lunar_generic.yaml");
  const WheelResult r = wongReece(w, s, 0.0, 110);
  EXPECT_EQ(r.thrust_N, 0.0);
  EXPECT_EQ(r.torque_Nm, 0.0);
  EXPECT_NEAR(r.drawbar_pull_N, -r.compaction_resistance_N, 1e-12);
}

TEST(WongReece, KinematicShearAtZeroSlipFollowsTheRimSliding) {
  // At i = 0 a rim point at theta has slid j = r[(th1 - th) - (sin th1 - sin th)] >= 0.
  const WheelParams w;
  const SoilParams s = loadSoil(kSoils + "lunar_generic.yaml");
  const double z = 0.02, th1 = std::acos(1 - z / w.radius_m);
  for (double th : {0.0, 0.3 * th1, 0.9 * th1}) {
    const Stress st = stressAt(w, s, 0.0, z, th);
    const double j = w.radius_m * ((th1 - th) - (std::sin(th1) - std::sin(th)));
    const double tmax = s.c_Pa + st.sigma_Pa * std::tan(s.phi_deg * M_PI / 180);
    EXPECT_NEAR(st.tau_Pa, tmax * (1 - std::exp(-j / s.K_m)), 1e-9 * tmax);
  }
  EXPECT_EQ(stressAt(w, s, 0.0, z, th1).tau_Pa, 0.0);  // nothing has slid at entry
}

TEST(WongReece, DrawbarPullRisesMonotonicallyWithDrivingSlip) {
  const SoilParams s = loadSoil(kSoils + "lunar_generic.yaml");
  for (bool linear : {false, true}) {
    WheelParams w;
    w.linear_shear_displacement = linear;
    double prev = -1e9;
    for (double i = 0; i <= 0.99 + 1e-12; i += 0.03) {
      const WheelResult r = wongReece(w, s, i, 110);
      EXPECT_GT(r.drawbar_pull_N, prev) << "i = " << i << (linear ? " linear" : " kinematic");
      prev = r.drawbar_pull_N;
    }
  }
}

// Every soil shipped as a default (wheel/soils/*.yaml; a new file is picked up without editing
// this test) must give the literature's shape: DP rising with driving slip, never falling, at
// the loads the examples use. "Never falls" allows 0.5 % of the peak: at the plateau (i > 0.9,
// shear fully mobilised) the slip-sinkage moves DP by ~0.1 N either way.
TEST(WongReece, EveryShippedSoilGivesDrawbarPullThatNeverFallsWithDrivingSlip) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kSoils)) {
    if (e.path().extension() != ".yaml") continue;
    const SoilParams s = loadSoil(e.path().string());
    ++n;
    for (double load : {80.0, 110.0, 150.0}) {
      const SlipResponse r = drivingSlipResponse(WheelParams{}, s, load);
      EXPECT_LE(r.dp_drop_N, 0.005 * r.dp_max_N) << e.path() << " load " << load << ": peaks at i = " << r.slip_at_max;
      EXPECT_GT(r.dp_max_N, wongReece(WheelParams{}, s, 0.0, load).drawbar_pull_N + 10)
          << e.path() << ": DP must rise with slip, not start at its plateau";
    }
  }
  EXPECT_GE(n, 2);
}

// Why the transcribed MMS sets are not defaults: their K is a fraction of the rim's kinematic
// slide at zero slip, so the shear is mobilised at i = 0 and DP can only fall as the c2 term
// deepens the sinkage. Set A's strength with the default's K and c2 does not fall.
TEST(WongReece, TranscribedMmsSetsMobiliseTheirShearAtZeroSlipAndLoseDrawbarPullWithSlip) {
  for (const char* f : {"transcribed/mms_set_a.yaml", "transcribed/mms_set_b.yaml"}) {
    SoilParams s = loadSoil(kSoils + f);
    const SlipResponse r = drivingSlipResponse(WheelParams{}, s, 110);
    EXPECT_GT(r.j0_over_K, 3.0) << f;  // > 95 % of the strength mobilised at i = 0
    EXPECT_GT(r.dp_drop_N, 0.2 * r.dp_max_N) << f;
    EXPECT_LT(r.slip_at_max, 0.15) << f;
  }
  SoilParams a = loadSoil(kSoils + "transcribed/mms_set_a.yaml");
  a.K_m = 1e-2;
  a.c2 = 0.15;
  EXPECT_EQ(drivingSlipResponse(WheelParams{}, a, 110).dp_drop_N, 0.0);
}

TEST(WongReece, BrakingPullsBackAndTorqueReverses) {
  const SoilParams s = loadSoil(kSoils + "lunar_generic.yaml");
  // Monotone while the shear is still mobilising; near the locked wheel (i -> -1) the shear is
  // saturated and the shift of theta_m with slip moves DP by < 1 %, either way.
  double prev = 1e9;
  for (double i : {-0.05, -0.2, -0.5}) {
    const WheelResult r = wongReece(WheelParams{}, s, i, 110);
    EXPECT_LT(r.drawbar_pull_N, prev) << "i = " << i;
    EXPECT_LT(r.drawbar_pull_N, 0);
    prev = r.drawbar_pull_N;
  }
  const WheelResult locked = wongReece(WheelParams{}, s, -1.0, 110);
  EXPECT_LT(locked.drawbar_pull_N, prev);
  EXPECT_LT(wongReece(WheelParams{}, s, -0.5, 110).torque_Nm, 0);
}

TEST(WongReece, SlipDefinitionsRoundTripThroughTheVelocityRatio) {
  for (double i : {0.0, 0.1, 0.5, 0.99}) EXPECT_NEAR(1 - velocityRatio(i), i, 1e-15);
  for (double i : {-0.1, -0.5, -0.9}) EXPECT_NEAR(1 / velocityRatio(i) - 1, i, 1e-15);
  EXPECT_TRUE(std::isinf(velocityRatio(-1)));
}

TEST(WongReece, CleatEffectiveRadiusReducesSinkage) {
  const SoilParams s = loadSoil(kSoils + "transcribed/mms_set_a.yaml");
  WheelParams w;
  w.cleat_height_m = 0.005;
  const double z0 = wongReece(w, s, 0.3, 110).sinkage_m;
  w.cleat_radius_factor = 1.0;
  EXPECT_NEAR(w.effectiveRadius(), 0.135, 1e-15);
  EXPECT_LT(wongReece(w, s, 0.3, 110).sinkage_m, z0);
}

TEST(SoilFile, ShippedSoilsCarryProvenance) {
  for (const char* f : {"mms_default.yaml", "transcribed/mms_set_a.yaml", "transcribed/mms_set_b.yaml", "lunar_generic.yaml"}) {
    const SoilParams s = loadSoil(kSoils + f);
    EXPECT_FALSE(s.provenance.empty()) << f;
    EXPECT_FALSE(s.caveats.empty()) << f;
  }
  const SoilParams a = loadSoil(kSoils + "transcribed/mms_set_a.yaml");
  EXPECT_EQ(a.form, SoilParams::Form::ReeceKeq);
  EXPECT_DOUBLE_EQ(a.pressureModulus(0.16), 1.41e5 / std::pow(0.16, 0.89));
}

TEST(SoilFile, BadFieldsAreNamedWithTheFix) {
  auto msg = [](const std::string& path) {
    try {
      loadSoil(path);
    } catch (const yamlcheck::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string base =
      "name: x\nprovenance: y\ncohesion_Pa: 100\nshear_deformation_modulus_m: 0.01\n"
      "pressure_sinkage: {form: bekker, k_c: 1000, k_phi: 800000, n: 1}\n";
  EXPECT_NE(msg(writeTmp("s1.yaml", base + "friction_angle_deg: 95\n")).find("'friction_angle_deg'"), std::string::npos);
  EXPECT_NE(msg(writeTmp("s2.yaml", base + "frction_angle_deg: 30\n")).find("unknown field"), std::string::npos);
  EXPECT_NE(msg(writeTmp("s3.yaml", base)).find("friction_angle_deg': missing"), std::string::npos);
  const std::string m4 = msg(writeTmp("s4.yaml", "name: x\nprovenance: y\ncohesion_Pa: 1\nfriction_angle_deg: 30\n"
                                                 "shear_deformation_modulus_m: 0.01\npressure_sinkage: {form: wong, n: 1}\n"));
  EXPECT_NE(m4.find("pressure_sinkage.form"), std::string::npos) << m4;
  EXPECT_NE(m4.find("s4.yaml"), std::string::npos);
  EXPECT_NE(msg(writeTmp("s5.yaml", "name: [unclosed\n")).find("not valid YAML"), std::string::npos);
}
