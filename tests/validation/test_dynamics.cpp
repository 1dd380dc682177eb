// SPDX-License-Identifier: GPL-3.0-or-later
// Rigid-body and frictional dynamics against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "bed/scenes.hpp"
#include "integrate/world.hpp"

using namespace interlock;

namespace {
laws::Material rubberish(double mu, double e = 0.5) {
  laws::Material m;
  m.E_Pa = 1e7;
  m.nu = 0.3;
  m.density_kgm3 = 2500;
  m.restitution = e;
  m.friction = mu;
  return m;
}
PlaneWall floorAt(double z, int mat, double tilt_rad = 0) {
  PlaneWall p;
  p.X.position_m = Vec3(0, 0, z);
  p.X.orientation = Quat(Eigen::AngleAxisd(tilt_rad, Vec3::UnitY()));
  p.material = mat;
  return p;
}
}  // namespace

TEST(Rolling, SlidingSphereEndsRollingAtFiveSeventhsOfItsSpeed) {
  // Friction decelerates the centre and spins the sphere up until v = R w: v = 5/7 v0 for a
  // solid sphere (angular momentum about the contact point is conserved).
  World w;
  const int m = w.addMaterial(rubberish(0.3));
  const int s = w.addShape(Sphere(0.01));
  Pose X;
  X.position_m = Vec3(0, 0, 0.01 - 1.2e-5);  // near its static sinkage under gravity
  w.addParticle(s, m, X, Vec3(1.0, 0, 0));
  w.addPlane(floorAt(0, m));
  for (int k = 0; k < 20000; ++k) w.step();  // ~0.5 s; sliding stops after 2 v0 / (7 mu g)
  EXPECT_NEAR(w.state().v[0].x(), 5.0 / 7.0, 0.005);
  EXPECT_NEAR(w.state().omega(0).y() * 0.01, w.state().v[0].x(), 0.005);
}

TEST(Incline, CubeHoldsBelowTheFrictionAngleAndSlidesAbove) {
  const double mu = 0.5, g = 9.81;
  for (double deg : {20.0, 35.0}) {
    const double th = deg * M_PI / 180;
    World w;
    const int m = w.addMaterial(rubberish(mu, 0.3));
    const int s = w.addShape(ConvexPolyhedron::box(Vec3(0.02, 0.02, 0.02)));
    // Cube resting on the incline (plane through the origin, normal tilted by th about y).
    const Quat q(Eigen::AngleAxisd(th, Vec3::UnitY()));
    Pose X;
    X.orientation = q;
    X.position_m = q * Vec3(0, 0, 0.01 - 2e-6);
    w.addParticle(s, m, X);
    w.addPlane(floorAt(0, m, th));
    const Vec3 down = q * Vec3(1, 0, 0);  // along the incline
    // Settle the contact, then measure.
    for (int k = 0; k < 4000; ++k) w.step();
    const Vec3 x0 = w.state().x[0];
    const double v0 = w.state().v[0].dot(down);
    // A sliding cube rocks on its single face contact (friction at the base tips it), so the
    // normal force oscillates; average over many rocking periods.
    const double T = 1.0;
    const int n = static_cast<int>(T / w.dt());
    for (int k = 0; k < n; ++k) w.step();
    const double moved = (w.state().x[0] - x0).dot(down);
    if (std::tan(th) < mu) {
      EXPECT_LT(std::abs(moved), 1e-5) << deg;  // holds: no creep in a second
    } else {
      // Slides down (+x of the tilted frame points downhill for a tilt about +y? sign-free check)
      const double a = g * (std::sin(th) - mu * std::cos(th));
      EXPECT_NEAR(std::abs(moved), std::abs(v0) * T + 0.5 * a * T * T, 0.02 * 0.5 * a * T * T) << deg;
    }
  }
}

TEST(Resting, CubeOnItsFaceStaysAtRest) {
  World w;
  const int m = w.addMaterial(rubberish(0.5, 0.3));
  const int s = w.addShape(ConvexPolyhedron::box(Vec3(0.004, 0.004, 0.004)));
  Pose X;
  X.position_m = Vec3(0.1, 0.2, 0.002);
  w.addParticle(s, m, X);
  w.addPlane(floorAt(0, m));
  for (int k = 0; k < 20000; ++k) w.step();
  const Vec3 d = w.state().x[0] - Vec3(0.1, 0.2, 0.002);
  EXPECT_LT(std::hypot(d.x(), d.y()), 1e-9);              // no sideways drift
  EXPECT_LT(w.state().omega(0).norm(), 1e-6);             // no rocking
  EXPECT_LT(Quat(w.state().q[0]).angularDistance(Quat::Identity()), 1e-8);
}

TEST(FreeRigidBody, AsymmetricTopConservesEnergyAndAngularMomentum) {
  WorldConfig cfg;
  cfg.gravity = Vec3::Zero();
  World w(cfg);
  const int m = w.addMaterial(rubberish(0.5));
  const int s = w.addShape(ConvexPolyhedron::box(Vec3(0.03, 0.02, 0.01)));
  w.addParticle(s, m, Pose{}, Vec3::Zero(), Vec3(3.0, 40.0, 5.0));
  w.setTimeStep(1e-4);
  const double E0 = w.kineticEnergy();
  const Vec3 L0 = w.state().L[0];
  double emax = 0;
  for (int k = 0; k < 20000; ++k) {
    w.step();
    emax = std::max(emax, std::abs(w.kineticEnergy() - E0) / E0);
  }
  EXPECT_LT((w.state().L[0] - L0).norm(), 1e-14 * L0.norm());  // exact: no torque, L is the variable
  EXPECT_LT(emax, 1e-3);                                     // bounded O(h^2), no drift
}

TEST(FreeRigidBody, SpinAboutTheIntermediateAxisFlips) {
  // Dzhanibekov effect: rotation about the middle principal axis is unstable; the body-frame
  // component of omega along it reverses sign periodically.
  WorldConfig cfg;
  cfg.gravity = Vec3::Zero();
  World w(cfg);
  const int m = w.addMaterial(rubberish(0.5));
  const int s = w.addShape(ConvexPolyhedron::box(Vec3(0.03, 0.02, 0.01)));
  // Principal moments ascending in the body frame: axis 1 is the intermediate one.
  w.addParticle(s, m, Pose{}, Vec3::Zero(), Vec3(1e-3, 20.0, 1e-3));
  w.setTimeStep(2e-4);
  auto wb = [&]() { return (w.state().q[0].conjugate() * w.state().omega(0)).y(); };
  const double sign0 = wb() > 0 ? 1 : -1;
  bool flipped = false, returned = false;
  for (int k = 0; k < 50000 && !returned; ++k) {
    w.step();
    if (!flipped && sign0 * wb() < -0.9 * 20) flipped = true;
    if (flipped && sign0 * wb() > 0.9 * 20) returned = true;
  }
  EXPECT_TRUE(flipped);
  EXPECT_TRUE(returned);
}

TEST(Walls, PlaneAndLargeTriangleMeshGiveTheSameRebound) {
  auto run = [](bool mesh) {
    World w;
    const int m = w.addMaterial(rubberish(0.4, 0.6));
    const int s = w.addShape(Sphere(0.005));
    Pose X;
    X.position_m = Vec3(0.013, -0.021, 0.0051);  // off the mesh diagonal and vertices
    w.addParticle(s, m, X, Vec3(0.3, 0.1, -0.5), Vec3(0, 10, 0));
    if (mesh) {
      MeshWall mw;
      mw.mesh = std::make_shared<TriangleMesh>(
          std::vector<Vec3>{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}},
          std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}, "square");
      mw.material = m;
      w.addMesh(mw);
    } else {
      w.addPlane(floorAt(0, m));
    }
    for (int k = 0; k < 3000; ++k) w.step();
    return std::make_pair(w.state().v[0], w.state().omega(0));
  };
  const auto a = run(false), b = run(true);
  EXPECT_LT((a.first - b.first).norm(), 1e-9 * a.first.norm());
  EXPECT_LT((a.second - b.second).norm(), 1e-9 * a.second.norm());
}

std::string kindName(scenes::GrainKind k) { return shapeKindName(k); }

class SettledBed : public ::testing::TestWithParam<scenes::GrainKind> {};

TEST_P(SettledBed, ComesToRest) {
  scenes::SettleBoxParams p;
  p.kind = GetParam();
  // An ellipsoid grain-step costs ~4x a cube's (2x per contact, at twice the contacts: the curved
  // narrowphase refines each contact by descent): 64 keep the test near the polyhedra's time.
  p.particles = p.kind == scenes::GrainKind::Polyhedron ? 125 : p.kind == scenes::GrainKind::Ellipsoid ? 64 : 216;
  p.size_m = p.kind == scenes::GrainKind::Polyhedron ? 1.5e-3 : 2e-3;
  p.material.E_Pa = 5e7;
  p.material.restitution = 0.3;
  p.world.dt = 2e-5;
  auto w = scenes::makeSettleBox(p);
  double ke_peak = 0;
  for (int k = 0; k < 30; ++k) {
    w->step(1000);
    ke_peak = std::max(ke_peak, w->kineticEnergy());
  }
  // 0.6 s: the drop is over and the bed dissipates; kinetic energy falls by orders of magnitude.
  EXPECT_LT(w->kineticEnergy(), 1e-3 * ke_peak);
  EXPECT_GT(w->contactsPerParticle(), 2.0);
}

TEST_P(SettledBed, SameResultAtOneAndTwoThreads) {
  scenes::SettleBoxParams p;
  p.kind = GetParam();
  p.particles = 125;
  p.world.dt = 2e-5;
  p.material.E_Pa = 5e7;
  std::uint64_t h[2];
  for (int t = 1; t <= 2; ++t) {
    p.world.threads = t;
    auto w = scenes::makeSettleBox(p);
    w->step(3000);
    h[t - 1] = w->stateHash();
  }
  EXPECT_EQ(h[0], h[1]);
}

INSTANTIATE_TEST_SUITE_P(Shapes, SettledBed,
                         ::testing::ValuesIn(scenes::grainKinds()),
                         [](const auto& info) { return kindName(info.param); });

TEST(InstabilityGuard, TooLargeTimeStepStopsWithStepParticleAndAdvice) {
  scenes::SettleBoxParams p;
  p.particles = 27;
  p.world.dt = 5e-3;  // ~100 Rayleigh times: explodes
  auto w = scenes::makeSettleBox(p);
  try {
    w->step(2000);
    FAIL() << "no instability reported";
  } catch (const InstabilityError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step "), std::string::npos) << m;
    EXPECT_NE(m.find("particle "), std::string::npos) << m;
    EXPECT_NE(m.find("dt = "), std::string::npos) << m;
  }
}

TEST(HertzRadius, RestingCubeSinksAsAHertzContactOfItsVolumeEquivalentRadius) {
  // interlock's choice for polyhedra (as EDEM's polyhedral Hertz-Mindlin): R = volume-equivalent
  // radius. Static balance m g = 4/3 E* sqrt(R) delta^1.5 then fixes the resting overlap.
  World w;
  laws::Material m = rubberish(0.5, 0.2);
  m.E_Pa = 1e8;
  laws::Material rigid = m;
  rigid.E_Pa = 1e30;
  const int mi = w.addMaterial(m), wi = w.addMaterial(rigid);
  const auto cube = ConvexPolyhedron::box(Vec3(0.004, 0.004, 0.004));
  const int s = w.addShape(cube);
  Pose X;
  X.position_m = Vec3(0, 0, 0.002);
  w.addParticle(s, mi, X);
  w.addPlane(floorAt(0, wi));
  for (int k = 0; k < 40000; ++k) w.step();
  const double R = cube.volumeEquivalentRadius(), mass = w.state().mass[0];
  const double Estar = m.E_Pa / (1 - m.nu * m.nu);
  const double delta = std::pow(3 * mass * 9.81 / (4 * Estar * std::sqrt(R)), 2.0 / 3.0);
  EXPECT_NEAR(0.002 - w.state().x[0].z(), delta, 0.01 * delta);
}
