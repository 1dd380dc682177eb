// SPDX-License-Identifier: GPL-3.0-or-later
// The soils shipped in wheel/soils/, read through studies/config/soil_file (the YAML reader lives
// in studies/): the Wong-Reece model's claims on each of them, their provenance, and bad soil
// files named with the field and the fix. The closed-form checks of the model itself are in
// tests/unit/wheel/test_wong_reece.cpp, which needs no file.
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

std::string writeTmp(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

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
