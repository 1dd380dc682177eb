// SPDX-License-Identifier: GPL-3.0-or-later
// The composed contact interaction (contact/interaction.hpp): its name tables, and the physics
// the composition must keep whatever sub-models it holds (expected values derived here from the
// closed forms, not from the sub-model functions).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <set>
#include <string>

#include "contact/interaction.hpp"

using namespace interlock;
using interaction::Body;
using interaction::History;
using interaction::interact;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

laws::Material glass() {
  laws::Material m;
  m.E_Pa = 4.8e10, m.nu = 0.2, m.density_kgm3 = 2800, m.restitution = 0.6, m.friction = 0.4;
  return m;
}

// Two spheres of radius r [m] and mass m [kg] touching along x with overlap delta [m].
Contact headOn(double r, double delta) {
  Contact c;
  c.normal = Vec3::UnitX();
  c.depth_m = delta;
  c.point_m = Vec3(r - 0.5 * delta, 0, 0);
  return c;
}
}  // namespace

TEST(InteractionNames, EveryNormalModelHasOneNameThatParsesBack) {
  std::set<std::string> seen;
  for (const auto& [k, name] : kNormalModelNames) {
    EXPECT_EQ(parseNormalModel(name), k);
    EXPECT_STREQ(normalModelName(k), name);
    EXPECT_TRUE(seen.insert(name).second) << name;
  }
  try {
    parseNormalModel("hooke");
    FAIL() << "an unknown name must be refused";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'hooke'"), std::string::npos) << what;
    for (const auto& [k, name] : kNormalModelNames) EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

TEST(InteractionNames, SubModelsHaveUniqueNamesAndEachItsOwnHeader) {
  std::set<std::string> names, headers;
  for (const auto& s : interaction::kSubModels) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_TRUE(headers.insert(s.header).second) << s.header;
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(INTERLOCK_SOURCE_DIR) / s.header)) << s.header;
  }
  // Every normal model the enum knows is a registered sub-model.
  for (const auto& [k, name] : kNormalModelNames) EXPECT_TRUE(names.count(name)) << name;
}

TEST(Interaction, HeadOnHertzContactIsTheHertzForcePlusTheRestitutionDashpot) {
  const auto mat = glass();
  const auto pp = laws::PairParams::mix(mat, mat);
  const double r = 5e-3, m = mat.density_kgm3 * 4.0 / 3.0 * M_PI * r * r * r, delta = 2e-6, v = 0.3;
  // A moves towards B at v: v_n = -v (approaching).
  const Body A{Vec3::Zero(), Vec3(v, 0, 0), Vec3::Zero(), m, 0.4 * m * r * r};
  const Body B{Vec3(2 * r - delta, 0, 0), Vec3::Zero(), Vec3::Zero(), m, 0.4 * m * r * r};
  const double R = r / 2, m_eff = m / 2;
  const double E_star = mat.E_Pa / (2 * (1 - mat.nu * mat.nu));
  const double S_n = 2 * E_star * std::sqrt(R * delta);
  const double expected = 4.0 / 3.0 * E_star * std::sqrt(R) * std::pow(delta, 1.5) +
                          2 * std::sqrt(5.0 / 6.0) * (-pp.beta) * std::sqrt(S_n * m_eff) * v;
  History h;
  const auto w = interact(headOn(r, delta), A, B, R, pp, ContactModel{}, 1e-7, h);
  EXPECT_NEAR(w.F_B.x(), expected, 1e-12 * expected);
  EXPECT_EQ(w.F_B.y(), 0.0);
  EXPECT_EQ(w.F_B.z(), 0.0);
  // The force acts along the line of centres: no torque on either sphere.
  EXPECT_LT(w.tau_A.norm() + w.tau_B.norm(), 1e-15 * expected * r);
  EXPECT_EQ(h.tangential.xi.norm(), 0.0);
}

TEST(Interaction, DashpotNeverPullsButCohesionDoes) {
  auto mat = glass();
  const double r = 5e-3, m = 1e-3, delta = 1e-8, v = 5.0;  // separating fast at a tiny overlap
  const Body A{Vec3::Zero(), Vec3(-v, 0, 0), Vec3::Zero(), m, 1e-9};
  const Body B{Vec3(2 * r - delta, 0, 0), Vec3::Zero(), Vec3::Zero(), m, 1e-9};
  History h;
  const auto dry = interact(headOn(r, delta), A, B, r / 2, laws::PairParams::mix(mat, mat), ContactModel{}, 1e-7, h);
  EXPECT_EQ(dry.F_B.x(), 0.0) << "the dashpot may only push apart";
  mat.cohesion_Jm3 = 2e5;
  const auto wet = interact(headOn(r, delta), A, B, r / 2, laws::PairParams::mix(mat, mat), ContactModel{}, 1e-7, h);
  // SJKR: k 2 pi R* delta, towards A (negative along n).
  EXPECT_NEAR(wet.F_B.x(), -2e5 * 2 * M_PI * (r / 2) * delta, 1e-20);
}

TEST(Interaction, LinearModelIsTheSpringDashpotOfItsCollisionTime) {
  const auto mat = glass();
  const auto pp = laws::PairParams::mix(mat, mat);
  ContactModel model;
  model.normal = NormalModel::Linear;
  model.linear_collision_time_s = 2e-5;
  const double r = 5e-3, m = 1e-3, delta = 3e-6, v = 0.2;
  const Body A{Vec3::Zero(), Vec3(v, 0, 0), Vec3::Zero(), m, 1e-9};
  const Body B{Vec3(2 * r - delta, 0, 0), Vec3::Zero(), Vec3::Zero(), m, 1e-9};
  // Damped oscillator of the effective mass with period 2 t_c and decay ln(1/e) per half period.
  const double m_eff = m / 2, l = -std::log(mat.restitution), tc = model.linear_collision_time_s;
  const double k = m_eff * (M_PI * M_PI + l * l) / (tc * tc), c = 2 * m_eff * l / tc;
  History h;
  const auto w = interact(headOn(r, delta), A, B, r / 2, pp, model, 1e-7, h);
  EXPECT_NEAR(w.F_B.x(), k * delta + c * v, 1e-12 * (k * delta));
}

TEST(Interaction, ForceAndTorqueConserveLinearAndAngularMomentum) {
  // Random oblique contacts with sliding, spin and rolling resistance on: the force on A is minus
  // that on B, and the torques about the origin sum to zero (the rolling couple cancels).
  auto mat = glass();
  mat.rolling_friction = 0.1, mat.cohesion_Jm3 = 1e4;
  const auto pp = laws::PairParams::mix(mat, mat);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto rv = [&](double s) -> Vec3 { return Vec3(u(rng), u(rng), u(rng)) * s; };  // a Vec3, not an Eigen expression of a temporary
  for (int trial = 0; trial < 200; ++trial) {
    const double r = 4e-3, m = 7e-4, I = 0.4 * m * r * r;
    const Vec3 n = rv(1).normalized();
    const double delta = 1e-6 * (1 + u(rng));
    const Vec3 xA = rv(0.1), xB = xA + (2 * r - delta) * n;
    const Body A{xA, rv(0.5), rv(50), m, I};
    const Body B{xB, rv(0.5), rv(50), m, I};
    Contact c;
    c.normal = n, c.depth_m = delta, c.point_m = xA + (r - 0.5 * delta) * n + rv(1e-4);
    History h;
    h.tangential.xi = rv(1e-7), h.rolling.M_spring = rv(1e-6);
    const auto w = interact(c, A, B, r / 2, pp, ContactModel{}, 2e-7, h);
    const Vec3 L = xA.cross(-w.F_B) + w.tau_A + xB.cross(w.F_B) + w.tau_B;
    const double scale = w.F_B.norm() * (xA.norm() + xB.norm() + r);
    EXPECT_LT(L.norm(), 1e-12 * scale) << "trial " << trial;
    // Coulomb: the tangential part never exceeds mu times the repulsive normal part.
    const double Fn = w.F_B.dot(n) + pp.k_coh * 2 * M_PI * (r / 2) * delta;
    const Vec3 Ft = w.F_B - w.F_B.dot(n) * n;
    EXPECT_LE(Ft.norm(), pp.mu * std::max(Fn, 0.0) * (1 + 1e-12) + 1e-18) << "trial " << trial;
  }
}

TEST(Interaction, RollingTorqueAppearsOnlyWithRollingFrictionAndIsCapped) {
  auto mat = glass();
  const double r = 5e-3, m = 1e-3, I = 0.4 * m * r * r, delta = 2e-6;
  // B rolls over A at 20 rad/s about z: a rolling rotation in the tangent plane of n = x.
  const Body A{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), m, I};
  const Body B{Vec3(2 * r - delta, 0, 0), Vec3::Zero(), Vec3(0, 0, 20), m, I};
  const Contact c = headOn(r, delta);
  const Vec3 rB = c.point_m - B.x;
  History h0;
  const auto off = interact(c, A, B, r / 2, laws::PairParams::mix(mat, mat), ContactModel{}, 1e-6, h0);
  EXPECT_LT((off.tau_B - rB.cross(off.F_B)).norm(), 1e-18) << "mu_r = 0: no rolling couple";
  mat.rolling_friction = 0.2;
  const auto pp = laws::PairParams::mix(mat, mat);
  History h;
  Vec3 Mr = Vec3::Zero();
  for (int k = 0; k < 2000; ++k) {  // the spring winds up until the couple reaches mu_r R F_n
    const auto on = interact(c, A, B, r / 2, pp, ContactModel{}, 1e-6, h);
    Mr = on.tau_B - rB.cross(on.F_B);
    ASSERT_LE(h.rolling.M_spring.norm(), pp.mu_r * (r / 2) * on.F_B.x() * (1 + 1e-12));
  }
  const double Fn = 4.0 / 3.0 * mat.E_Pa / (2 * (1 - mat.nu * mat.nu)) * std::sqrt(r / 2) * std::pow(delta, 1.5);
  EXPECT_NEAR(Mr.norm(), pp.mu_r * (r / 2) * Fn, 1e-9 * pp.mu_r * r * Fn);
  EXPECT_LT(Mr.z(), 0.0) << "the couple opposes B's rolling";
}

TEST(Interaction, WallOfInfiniteMassTakesTheGrainsMassForDamping) {
  // A grain on a wall damps as a grain of its own mass (m_eff -> m), the wall neither moves nor
  // sees a NaN from 1/inf.
  const auto mat = glass();
  const auto pp = laws::PairParams::mix(mat, mat);
  const double r = 5e-3, m = 1e-3, delta = 2e-6, v = 0.3;
  const Body G{Vec3::Zero(), Vec3(v, 0, 0), Vec3::Zero(), m, 1e-9};
  const Body W{Vec3(r - 0.5 * delta, 0, 0), Vec3::Zero(), Vec3::Zero(), kInf, kInf};
  History h;
  const auto w = interact(headOn(r, delta), G, W, r, pp, ContactModel{}, 1e-7, h);
  const double E_star = mat.E_Pa / (2 * (1 - mat.nu * mat.nu));
  const double S_n = 2 * E_star * std::sqrt(r * delta);
  const double expected = 4.0 / 3.0 * E_star * std::sqrt(r) * std::pow(delta, 1.5) +
                          2 * std::sqrt(5.0 / 6.0) * (-pp.beta) * std::sqrt(S_n * m) * v;
  EXPECT_NEAR(w.F_B.x(), expected, 1e-12 * expected);
  EXPECT_TRUE(w.tau_B.allFinite());
}

TEST(Interaction, HistorySavedAndLoadedKeepsEveryBit) {
  History h;
  h.tangential.xi = Vec3(1e-7, -3.3e-9, std::nextafter(2e-8, 1.0));
  h.rolling.M_spring = Vec3(-4e-6, 5e-7, 1e-300);
  binio::Writer w;
  h.save(w);
  binio::Reader r(w.bytes().data(), w.bytes().size(), "history");
  History back;
  back.load(r);
  EXPECT_EQ(back.tangential.xi, h.tangential.xi);
  EXPECT_EQ(back.rolling.M_spring, h.rolling.M_spring);
}
