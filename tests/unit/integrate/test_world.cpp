// SPDX-License-Identifier: GPL-3.0-or-later
// The integrator and the world's bookkeeping (integrate/world.hpp), each against a closed form or
// a brute-force count computed here.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "integrate/world.hpp"
#include "shapes/polyhedron.hpp"

using namespace interlock;

namespace {

laws::Material elastic(double E_Pa) {
  laws::Material m;
  m.E_Pa = E_Pa, m.nu = 0.3, m.density_kgm3 = 1000, m.restitution = 1.0, m.friction = 0.3;
  return m;
}

// A floor and four side walls of a side x side box with its corner at the origin.
void addOpenBox(World& w, int material, double side) {
  auto plane = [&](const char* name, const Vec3& p, const Vec3& up) {
    PlaneWall pw;
    pw.name = name, pw.material = material;
    pw.X.position_m = p;
    pw.X.orientation = Quat::FromTwoVectors(Vec3::UnitZ(), up);  // solid is z <= 0 in the wall frame: up points into the box
    w.addPlane(pw);
  };
  plane("floor", Vec3::Zero(), Vec3::UnitZ());
  plane("x0", Vec3::Zero(), Vec3::UnitX());
  plane("x1", Vec3(side, 0, 0), -Vec3::UnitX());
  plane("y0", Vec3::Zero(), Vec3::UnitY());
  plane("y1", Vec3(0, side, 0), -Vec3::UnitY());
}

// Relative energy error after each of `bounces` elastic bounces of a sphere (radius 10 mm) dropped
// from 2 mm onto a plane, stepping at dt = contact time / steps_per_contact. Between contacts the
// force is constant, which velocity Verlet integrates exactly: the error comes from the contacts.
std::vector<double> bounceEnergyErrors(int bounces, double steps_per_contact) {
  WorldConfig cfg;
  World w(cfg);
  const auto mat = elastic(1e7);
  const int m = w.addMaterial(mat);
  const double r = 0.01;
  const int s = w.addShape(Sphere(r));
  Pose X;
  X.position_m = Vec3(0, 0, r + 0.002);
  w.addParticle(s, m, X);
  PlaneWall floor;
  floor.name = "floor";
  floor.material = m;
  w.addPlane(floor);
  const double mass = mat.density_kgm3 * 4.0 / 3.0 * M_PI * r * r * r;
  const double E_star = mat.E_Pa / (2 * (1 - mat.nu * mat.nu));  // grain on a wall of its own material
  const double v_impact = std::sqrt(2 * 9.81 * 0.002);
  const double tc = laws::hertzCollisionTime(mass, r, E_star, v_impact);
  w.setTimeStep(tc / steps_per_contact);
  auto energy = [&] { return w.kineticEnergy() + w.potentialEnergy(); };
  const double E0 = energy();
  std::vector<double> err;
  bool in_contact = false;
  while (static_cast<int>(err.size()) < bounces) {
    w.step();
    const bool touching = w.state().x[0].z() < r;
    if (in_contact && !touching) err.push_back((energy() - E0) / E0);  // just left the floor
    in_contact = touching;
    if (w.stepCount() > 100000000) break;
  }
  return err;
}

}  // namespace

TEST(Integrator, EnergyErrorOfElasticBouncesStaysBoundedWithoutDrift) {
  // A symplectic integrator's energy error oscillates instead of accumulating: after 200 bounces
  // it is no larger than the largest error seen in the first 20.
  const auto err = bounceEnergyErrors(200, 40);
  double early = 0, late = 0;
  for (int k = 0; k < 20; ++k) early = std::max(early, std::abs(err[k]));
  for (int k = 180; k < 200; ++k) late = std::max(late, std::abs(err[k]));
  EXPECT_LT(early, 1e-2) << "the contact is resolved by 40 steps";
  EXPECT_LE(late, 1.5 * early) << "energy drifts: early " << early << ", late " << late;
}

TEST(Integrator, ContactEnergyErrorConvergesAtLeastAtSecondOrder) {
  // Velocity Verlet is second order, so halving dt must cut the energy error a contact leaves
  // behind at least about fourfold (measured here: ~7.7x from 80 to 160 steps per contact, as the
  // error out of contact comes only from the contact's onset and end). Coarser steps resolve the
  // contact too poorly for a clean ratio (20 -> 40 steps: 1.6x), so the test uses fine ones.
  auto rms = [](const std::vector<double>& e) {
    double s = 0;
    for (double x : e) s += x * x;
    return std::sqrt(s / e.size());
  };
  const double coarse = rms(bounceEnergyErrors(40, 80)), fine = rms(bounceEnergyErrors(40, 160));
  ASSERT_GT(fine, 0.0);
  EXPECT_GT(coarse / fine, 3.5) << coarse << " vs " << fine;
}

TEST(Integrator, TorqueFreeSymmetricTopPrecessesAtTheEulerRate) {
  // A square prism (I1 = I2 != I3) spinning off its symmetry axis: the symmetry axis sweeps a
  // cone about the fixed angular momentum L at Omega_p = |L| / I1 (world frame), and omega turns
  // about the symmetry axis at Omega_b = (I3 - I1) / I1 * omega_3 in the body frame (Euler).
  WorldConfig cfg;
  cfg.gravity = Vec3::Zero();
  World w(cfg);
  const int m = w.addMaterial(elastic(1e8));
  const int s = w.addShape(ConvexPolyhedron::box(Vec3(0.02, 0.02, 0.05)));
  Pose X;
  X.orientation = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));  // a full world inertia tensor
  w.addParticle(s, m, X, Vec3::Zero(), Vec3(4.0, -3.0, 12.0));
  const Vec3 I = w.state().inertia[0];
  // The axis whose moment differs from the other two is the symmetry axis.
  int k3 = 0;
  for (int k = 0; k < 3; ++k)
    if (std::abs(I[k] - I[(k + 1) % 3]) > 1e-6 * I[k] && std::abs(I[k] - I[(k + 2) % 3]) > 1e-6 * I[k]) k3 = k;
  const double I1 = I[(k3 + 1) % 3], I3 = I[k3];
  ASSERT_NEAR(I[(k3 + 1) % 3], I[(k3 + 2) % 3], 1e-12 * I1);
  const Vec3 L = w.state().L[0], Lhat = L.normalized();
  auto axis = [&] { return Vec3(w.state().q[0] * Vec3::Unit(k3)); };
  const double cone0 = axis().dot(Lhat);
  const Vec3 omega_b0 = w.state().q[0].conjugate() * w.state().omega(0);
  const double omega3 = omega_b0[k3];
  // Angles swept, unwrapped step by step.
  const Vec3 u = (axis() - cone0 * Lhat).normalized(), v = Lhat.cross(u);
  auto bodyPerp = [&](const Vec3& ob) {
    return std::atan2(ob[(k3 + 2) % 3], ob[(k3 + 1) % 3]);
  };
  double phi = 0, prev = 0, psi = 0, prev_b = bodyPerp(omega_b0), cone_err = 0;
  const double dt = 1e-4;
  w.setTimeStep(dt);
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    w.step();
    const Vec3 a = axis();
    cone_err = std::max(cone_err, std::abs(a.dot(Lhat) - cone0));
    const double ang = std::atan2(a.dot(v), a.dot(u));
    phi += std::remainder(ang - prev, 2 * M_PI), prev = ang;
    const double b = bodyPerp(w.state().q[0].conjugate() * w.state().omega(0));
    psi += std::remainder(b - prev_b, 2 * M_PI), prev_b = b;
  }
  const double T = n * dt;
  EXPECT_LT((w.state().L[0] - L).norm(), 1e-14 * L.norm());
  // The splitting's O((omega dt)^2) error (omega dt ~ 1.3e-3 here) bounds the wobble of the cone.
  EXPECT_LT(cone_err, 1e-6) << "the symmetry axis leaves its cone about L";
  EXPECT_NEAR(phi / T, L.norm() / I1, 1e-4 * L.norm() / I1);
  // Euler's equations with I1 = I2: d(omega_1, omega_2)/dt = Omega_b (-omega_2, omega_1), so the
  // body-frame omega_perp turns right-handed about the symmetry axis at Omega_b.
  const double Omega_b = (I3 - I1) / I1 * omega3;
  EXPECT_NEAR(psi / T, Omega_b, 1e-4 * std::abs(Omega_b));
}

TEST(WorldBookkeeping, VerletListFindsEveryContactABruteForceSearchFinds) {
  // 160 spheres of two sizes raining into a box: at every step the contacts the world counts (from its
  // neighbour list, rebuilt only when a grain has moved half the skin) equal the overlapping pairs
  // of an all-pairs search.
  WorldConfig cfg;
  cfg.skin_fraction = 0.1;
  World w(cfg);
  const int m = w.addMaterial(elastic(1e7));
  const int small = w.addShape(Sphere(0.004)), large = w.addShape(Sphere(0.007));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const double side = 0.06;
  // A jittered 4 x 4 lattice, 10 layers high, 15 mm apart: no two grains overlap at the start.
  for (int k = 0; k < 160; ++k) {
    Pose X;
    X.position_m = Vec3(0.0075 + 0.015 * (k % 4), 0.0075 + 0.015 * (k / 4 % 4), 0.01 + 0.015 * (k / 16)) +
                   Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 5e-4;
    w.addParticle(u(rng) < 0.5 ? small : large, m, X, Vec3(0.3 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5), -0.5));
  }
  addOpenBox(w, m, side);
  const int n = static_cast<int>(w.state().size());
  long checked = 0;
  for (int step = 0; step < 20000; ++step) {
    w.step();
    if (step % 50) continue;
    const auto counts = w.contactCounts();
    std::vector<int> brute(n, 0);
    const auto& s = w.state();
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const double ri = std::get<Sphere>(w.shape(s.shape[i]).v).radius_m;
        const double rj = std::get<Sphere>(w.shape(s.shape[j]).v).radius_m;
        if ((s.x[i] - s.x[j]).norm() < ri + rj) ++brute[i], ++brute[j];
      }
    for (int i = 0; i < n; ++i) ASSERT_EQ(counts[i], brute[i]) << "step " << step << " particle " << i;
    for (int c : brute) checked += c;
  }
  EXPECT_GT(checked, 1000) << "the grains must actually pile up for this to test anything";
  EXPECT_GT(w.neighbourRebuilds(), 5) << "the list must be rebuilt during the run";
}

TEST(WorldBookkeeping, NeighbourListHoldsExactlyThePairsWithinTheSkinInOrderAtAnyThreadCount) {
  // Spheres and tri-spheres of three sizes: most in a cloud, a few far out (so the cell grid is
  // coarsened), stepped under gravity through several list builds. The cloud's grains overlap as
  // placed, so the guard's overlap and speed limits are off: only the list is under test. After each
  // build the list must be every pair (i < j) whose bounding spheres come within the skin, sorted
  // by (i, j), and the same list at 1, 2 and 3 threads.
  auto make = [](int threads) {
    WorldConfig cfg;
    cfg.threads = threads;
    cfg.gravity = Vec3(0, 0, -9.81);
    cfg.max_overlap_fraction = std::numeric_limits<double>::infinity();
    cfg.max_speed_m_s = std::numeric_limits<double>::infinity();
    auto w = std::make_unique<World>(cfg);
    const int m = w->addMaterial(elastic(1e7));
    const int shapes[] = {w->addShape(Sphere(0.002)), w->addShape(Sphere(0.005)),
                          w->addShape(TriSphere(0.002, 0.002))};
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 400; ++k) {
      Pose X;
      X.position_m = Vec3(u(rng), u(rng), u(rng)) * 0.05;
      if (k % 97 == 0) X.position_m *= 20;  // far out: a grid of 4.4 mm cells would not be O(N)
      w->addParticle(shapes[k % 3], m, X, Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
    }
    return w;
  };
  auto brute = [](const World& w) {
    const auto& s = w.state();
    const int n = static_cast<int>(s.size());
    double rmax = 0;
    for (double r : s.bound_r) rmax = std::max(rmax, r);
    const double skin = WorldConfig{}.skin_fraction * rmax;
    std::vector<std::pair<int, int>> out;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const double rr = s.bound_r[i] + s.bound_r[j] + skin;
        if ((s.x[j] - s.x[i]).squaredNorm() < rr * rr) out.emplace_back(i, j);
      }
    return out;
  };
  auto w1 = make(1), w2 = make(2), w3 = make(3);
  int builds = 0;
  size_t most = 0;
  for (int step = 0; step < 3000; ++step) {
    const int before = w1->neighbourRebuilds();
    w1->step(), w2->step(), w3->step();
    if (step > 0 && w1->neighbourRebuilds() == before) continue;
    ++builds;
    const auto list = w1->neighbourPairs();
    most = std::max(most, list.size());
    ASSERT_EQ(list, brute(*w1)) << "step " << step;
    ASSERT_EQ(w2->neighbourPairs(), list) << "2 threads, step " << step;
    ASSERT_EQ(w3->neighbourPairs(), list) << "3 threads, step " << step;
    ASSERT_EQ(w2->stateHash(), w1->stateHash()) << "step " << step;
  }
  EXPECT_GT(builds, 5) << "the list must be rebuilt during the run";
  EXPECT_GT(most, 100u) << "the cloud must hold pairs for this to test anything";
}

TEST(WorldBookkeeping, EndedContactLeavesNoTangentialHistory) {
  // A sphere slid along a plane then lifted off and set down again: the tangential spring must
  // start from zero at the new contact (the old contact's history is dropped when it ends). On
  // touchdown with no sliding velocity the friction force is then exactly zero.
  WorldConfig cfg;
  cfg.gravity = Vec3::Zero();
  World w(cfg);
  const int m = w.addMaterial(elastic(1e7));
  const double r = 0.01;
  const int s = w.addShape(Sphere(r));
  Pose X;
  X.position_m = Vec3(0, 0, r - 1e-5);  // pressed 10 um into the floor
  w.addParticle(s, m, X, Vec3(0.01, 0, 0));
  PlaneWall floor;
  floor.name = "floor", floor.material = m;
  w.addPlane(floor);
  w.setTimeStep(1e-6);
  w.state().L[0].setZero();
  for (int k = 0; k < 20; ++k) {  // stick: the spring stretches along x
    w.state().x[0].z() = r - 1e-5, w.state().v[0] = Vec3(0.01, 0, 0);
    w.step();
  }
  ASSERT_GT(std::abs(w.planeLoad(0).force.x()), 0.0) << "the spring must be stretched";
  w.state().x[0].z() = r + 1e-3, w.state().v[0].setZero(), w.state().L[0].setZero();
  w.step();  // off the floor: the contact ends
  EXPECT_EQ(w.planeLoad(0).contacts, 0);
  w.state().x[0].z() = r - 1e-5, w.state().v[0].setZero(), w.state().L[0].setZero();
  w.step();  // back on, at rest
  EXPECT_EQ(w.planeLoad(0).contacts, 1);
  const double Fz = std::abs(w.planeLoad(0).force.z());
  EXPECT_GT(Fz, 0.0);
  EXPECT_LT(std::abs(w.planeLoad(0).force.x()), 1e-12 * Fz);
}

// Two held grains in contact keep that contact as it was, without evaluating it, and a held grain
// released is at rest. Three spheres on the x axis without gravity: A and B pressed together by
// delta, then both held while C slides along B's side (its friction torques B). While held, A
// and B do not move, A's contact count and contact force stay what they were when held (A touches
// only B), and when B is released it neither moves nor turns: the torque C applied during the
// hold must not come back as spin (it used to accumulate in B's angular momentum).
TEST(WorldBookkeeping, HeldGrainsKeepTheirContactAndAreReleasedAtRest) {
  WorldConfig cfg;
  cfg.gravity = Vec3::Zero();
  World w(cfg);
  const int m = w.addMaterial(elastic(1e7));
  const double r = 0.01, delta = 1e-5;
  const int s = w.addShape(Sphere(r));
  Pose X;
  X.position_m = Vec3(0, 0, 0);
  const int a = w.addParticle(s, m, X);
  X.position_m = Vec3(2 * r - delta, 0, 0);
  const int b = w.addParticle(s, m, X);
  // C grazes B's far side, moving along y.
  X.position_m = Vec3(4 * r - 2 * delta, 0, 0);
  const int c = w.addParticle(s, m, X, Vec3(0, 0.05, 0));
  w.setTimeStep(1e-6);
  w.step();  // the A-B contact forms
  ASSERT_EQ(w.contactCounts()[a], 1);
  w.setFixed(a), w.setFixed(b);
  const Vec3 xa = w.state().x[a], xb = w.state().x[b];
  w.step();
  const double Fa = w.contactForceMagnitudes()[a];
  EXPECT_GT(Fa, 0.0);
  for (int k = 0; k < 200; ++k) {
    w.step();
    ASSERT_EQ(w.contactCounts()[a], 1) << "step " << k;
    ASSERT_EQ(w.contactForceMagnitudes()[a], Fa) << "step " << k;
  }
  EXPECT_EQ(w.state().x[a], xa);
  EXPECT_EQ(w.state().x[b], xb);
  EXPECT_GT(w.contactCounts()[c], 0) << "C must have touched B while it was held";
  // A list rebuild while they are held (C sent far off) keeps their contact whole: a rebuild
  // clears every pair's stored force, so the held pair is computed once more.
  const int builds = w.neighbourRebuilds();
  w.state().x[c].x() += 0.05;
  w.step();
  ASSERT_GT(w.neighbourRebuilds(), builds);
  EXPECT_EQ(w.contactCounts()[a], 1);
  EXPECT_NEAR(w.contactForceMagnitudes()[a], Fa, 1e-12 * Fa);
  w.setFixed(b, false);
  EXPECT_EQ(w.state().v[b], Vec3::Zero());
  EXPECT_EQ(w.state().omega(b), Vec3::Zero());
}

// A grain keeps as many wall contacts as it has. A sphere squeezed into a cubic cage, the box's
// floor and four sides (planes) and a triangle-mesh lid, each face delta inside its surface,
// touches all six at once; the dense table that wall contacts lived in until 2026-12-21 held four
// per sub-body, and this run stopped at the guard on its first step. At rest each face pushes with
// the Hertz force of delta against a rigid flat, 4/3 E* sqrt(r) delta^1.5 with E* = E / (2 (1 -
// nu^2)) (a wall of the grain's own material), and the six cancel.
TEST(World, SphereSqueezedInACageFeelsAllSixWallsWithTheHertzForceOfItsOverlap) {
  WorldConfig cfg;
  cfg.gravity = Vec3::Zero();
  World w(cfg);
  const laws::Material mat = elastic(1e7);
  const int m = w.addMaterial(mat);
  const double r = 0.01, delta = 2e-5, side = 2 * (r - delta);
  const int s = w.addShape(Sphere(r));
  Pose X;
  X.position_m = Vec3::Constant(0.5 * side);
  w.addParticle(s, m, X);
  addOpenBox(w, m, side);
  // The lid at z = side, facing down into the cage (counter-clockwise seen from below).
  std::vector<Vec3> v = {Vec3(-side, -side, side), Vec3(2 * side, -side, side), Vec3(2 * side, 2 * side, side),
                         Vec3(-side, 2 * side, side)};
  std::vector<std::array<int, 3>> t = {{0, 2, 1}, {0, 3, 2}};
  MeshWall lid;
  lid.name = "lid", lid.material = m;
  lid.mesh = std::make_shared<TriangleMesh>(std::move(v), std::move(t), "lid");
  w.addMesh(lid);
  w.setTimeStep(1e-6);
  w.step(10);
  const double E_star = mat.E_Pa / (2 * (1 - mat.nu * mat.nu));
  const double F = 4.0 / 3.0 * E_star * std::sqrt(r) * std::pow(delta, 1.5);
  Vec3 sum = Vec3::Zero();
  for (int p = 0; p < w.numPlanes(); ++p) {
    EXPECT_EQ(w.planeLoad(p).contacts, 1) << w.plane(p).name;
    EXPECT_NEAR(w.planeLoad(p).force.norm(), F, 1e-6 * F) << w.plane(p).name;
    sum += w.planeLoad(p).force;
  }
  EXPECT_EQ(w.meshLoad(0).contacts, 1);
  EXPECT_NEAR(w.meshLoad(0).force.norm(), F, 1e-6 * F);
  sum += w.meshLoad(0).force;
  EXPECT_LT(sum.norm(), 1e-9 * F);
  EXPECT_LT((w.state().x[0] - X.position_m).norm(), 1e-9 * r);
}

// The per-particle loop skips a grain's plane tests while a certificate from the last list build
// proves it far from every plane (integrate/world.cpp, Impl::plane_gap). A plane moved, turned or
// added between steps, with the grain at rest and the list unchanged, must still be felt at once,
// with the Hertz force of the overlap it made.
TEST(World, PlaneMovedTurnedOrAddedSinceTheListWasBuiltIsFeltAtOnce) {
  const double r = 0.01, delta = 1e-5, z = 0.05;
  const laws::Material mat = elastic(1e7);
  const double E_star = mat.E_Pa / (2 * (1 - mat.nu * mat.nu));
  const double F = 4.0 / 3.0 * E_star * std::sqrt(r) * std::pow(delta, 1.5);
  for (const char* change : {"moved", "turned", "added"}) {
    WorldConfig cfg;
    cfg.gravity = Vec3::Zero();
    World w(cfg);
    const int m = w.addMaterial(mat);
    const int s = w.addShape(Sphere(r));
    Pose X;
    X.position_m = Vec3(r - delta, 0, z);  // 50 mm above the floor, r - delta from the plane x = 0
    w.addParticle(s, m, X);
    PlaneWall floor;
    floor.name = "floor", floor.material = m;
    w.addPlane(floor);
    w.setTimeStep(1e-6);
    w.step(3);
    ASSERT_EQ(w.planeLoad(0).contacts, 0) << change;
    int p = 0;
    if (std::string(change) == "moved") {
      w.plane(0).X.position_m.z() = z - r + delta;  // offset changed, normal kept
    } else if (std::string(change) == "turned") {
      w.plane(0).X.orientation = Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX());  // offset kept (0)
    } else {
      PlaneWall lid = floor;
      lid.name = "second floor";
      lid.X.position_m.z() = z - r + delta;
      p = w.addPlane(lid);
    }
    w.step();
    EXPECT_EQ(w.planeLoad(p).contacts, 1) << "plane " << change << " since the list was built";
    EXPECT_NEAR(w.planeLoad(p).force.norm(), F, 1e-6 * F) << change;
  }
}

// Tri-sphere pairs are computed in the pair loop itself, from sub-sphere centres placed once per
// grain and step, not through the pair table. Tri-spheres of two sizes raining into a box: at every
// 50th step the pairs the world holds in contact are those the pair table (collide) finds over all
// pairs at the same poses; a grain moved from outside between steps (state() is writable) is seen
// at its new pose; and a non-finite orientation stops the run as the table's NotFinite does.
TEST(World, TriSpherePairsInContactAreThoseThePairTableFinds) {
  WorldConfig cfg;
  cfg.skin_fraction = 0.1;
  World w(cfg);
  const int m = w.addMaterial(elastic(1e7));
  const int small = w.addShape(TriSphere::fromCircumscribedRadius(0.004));
  const int large = w.addShape(TriSphere::fromCircumscribedRadius(0.006));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const double side = 0.06;
  for (int k = 0; k < 120; ++k) {  // a jittered 4 x 4 lattice, 15 mm apart, in random orientations
    Pose X;
    X.position_m = Vec3(0.0075 + 0.015 * (k % 4), 0.0075 + 0.015 * (k / 4 % 4), 0.01 + 0.015 * (k / 16)) +
                   Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 5e-4;
    X.orientation = Quat(Eigen::AngleAxisd(6 * u(rng), Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized()));
    w.addParticle(u(rng) < 0.5 ? small : large, m, X, Vec3(0.3 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5), -0.5));
  }
  addOpenBox(w, m, side);
  const int n = static_cast<int>(w.state().size());
  auto tableCounts = [&] {
    std::vector<int> c(n, 0);
    const auto& s = w.state();
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        Pose Xi, Xj;
        Xi.position_m = s.x[i], Xi.orientation = s.q[i];
        Xj.position_m = s.x[j], Xj.orientation = s.q[j];
        Manifold mf;
        EXPECT_EQ(collide(w.shape(s.shape[i]).ref(), Xi, w.shape(s.shape[j]).ref(), Xj, cfg.narrowphase, mf), Status::Ok);
        if (mf.n > 0) ++c[i], ++c[j];
      }
    return c;
  };
  long checked = 0;
  int top = 0, top_sub = 0, moved = -1;
  for (int step = 0; step < 12000; ++step) {
    if (step == 11000) {
      // A grain moved and turned from outside onto the pile's highest sub-sphere, overlapping it
      // by 0.1 mm straight above (its own other two sub-spheres point up, away): the loop must
      // place the centres from the new pose.
      auto& s = w.state();
      auto sub = [&](int k, int c) { return Vec3(s.x[k] + s.q[k] * std::get<TriSphere>(w.shape(s.shape[k]).v).subCentre(c)); };
      for (int k = 0; k < n; ++k)
        for (int c = 0; c < 3; ++c)
          if (sub(k, c).z() > sub(top, top_sub).z()) top = k, top_sub = c;
      moved = (top + 1) % n;
      const auto& Tm = std::get<TriSphere>(w.shape(s.shape[moved]).v);
      const auto& Tt = std::get<TriSphere>(w.shape(s.shape[top]).v);
      s.q[moved] = Quat::FromTwoVectors(Tm.subCentre(0), -Vec3::UnitZ());
      s.x[moved] = sub(top, top_sub) + Vec3::UnitZ() * (Tm.subRadius() + Tt.subRadius() - 1e-4) - s.q[moved] * Tm.subCentre(0);
      s.v[moved].setZero(), s.L[moved].setZero();
    }
    w.step();
    if (step % 50 && step != 11000) continue;
    const auto counts = w.contactCounts();
    const auto brute = tableCounts();
    for (int i = 0; i < n; ++i) ASSERT_EQ(counts[i], brute[i]) << "step " << step << " particle " << i;
    for (int c : brute) checked += c;
    if (step == 11000) EXPECT_GT(counts[moved], 0) << "the moved grain must be seen at its new pose";
  }
  EXPECT_GT(checked, 1000) << "the grains must actually pile up for this to test anything";
  w.state().q[3].w() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.step(), InstabilityError);
}

// Polyhedron pairs found apart along their warm direction are skipped while both grains' travel
// stays below the gap (a speed-only cache). A grain moved from outside between steps (state() is
// writable) escapes that travel, so the cache must not hide the contact it makes; and grains that
// drift into contact under their own motion must be found too.
TEST(World, PolyhedronPairsKeptApartByTheGapCacheStillMeetWhenMovedOrDrifting) {
  const double a = 0.01;
  for (bool teleport : {true, false}) {
    WorldConfig cfg;
    cfg.gravity = Vec3::Zero();
    World w(cfg);
    const int m = w.addMaterial(elastic(1e7));
    const int s = w.addShape(ConvexPolyhedron::box(Vec3::Constant(a)));
    Pose X;
    w.addParticle(s, m, X);
    X.position_m = Vec3(a + 2e-4, 0, 0);  // 0.2 mm gap along x: listed (skin), apart
    w.addParticle(s, m, X, teleport ? Vec3::Zero() : Vec3(-0.1, 0, 0));
    w.setTimeStep(1e-5);
    w.step(3);  // the early out finds the gap along x and caches it
    ASSERT_EQ(w.contactCounts()[1], 0);
    if (teleport) {
      w.state().x[1].x() = a - 1e-5;  // 10 um into the first box
      w.step();
      EXPECT_EQ(w.contactCounts()[1], 1) << "a grain moved between steps must be found in contact";
    } else {
      int k = 0;
      while (w.contactCounts()[1] == 0 && k < 400) w.step(), ++k;  // 0.1 m/s closes 0.2 mm in ~200 steps
      const double overlap = a - (w.state().x[1].x() - w.state().x[0].x());
      EXPECT_EQ(w.contactCounts()[1], 1);
      EXPECT_LT(overlap, 2 * 0.1 * 1e-5) << "contact found late, " << k << " steps";
    }
  }
}

// The polyhedron caches (the gap per pair, the travel per grain) are not checkpointed: a pile of
// angular grains resumed from a checkpoint, or stepped on another number of threads (from the
// start or changed between steps), must still reach the uninterrupted run's state bit for bit.
TEST(World, AngularPileResumedOrThreadedMatchesTheUninterruptedRunBitForBit) {
  auto build = [](int threads, bool coherent = true) {
    WorldConfig cfg;
    cfg.threads = threads;
    cfg.narrowphase.sat_coherent = coherent;
    auto w = std::make_unique<World>(cfg);
    laws::Material mat = elastic(5e7);
    mat.restitution = 0.5, mat.friction = 0.5;
    const int m = w->addMaterial(mat);
    std::vector<int> shapes;
    for (std::uint64_t t = 1; t <= 4; ++t) {
      AngularGrainParams g;
      g.equivalent_diameter_m = 0.004, g.elongation = 0.8, g.flatness = 0.8, g.seed = t;
      shapes.push_back(w->addShape(generateAngularGrain(g)));
    }
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 64; ++k) {  // a 4 x 4 x 4 lattice at 5.5 mm, thrown at each other in a box
      Pose X;
      X.position_m = Vec3(0.0055 * (k % 4), 0.0055 * (k / 4 % 4), 0.003 + 0.0055 * (k / 16));
      X.orientation = Quat(Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
      w->addParticle(shapes[k % 4], m, X, 0.3 * Vec3(u(rng), u(rng), u(rng)));
    }
    PlaneWall floor;
    floor.name = "floor", floor.material = m;
    w->addPlane(floor);
    // Side walls 3 mm outside the lattice (solid beyond, z <= 0 in each wall's frame).
    const double lo = -0.003, hi = 3 * 0.0055 + 0.003;
    for (int side = 0; side < 4; ++side) {
      PlaneWall wall;
      wall.name = "side", wall.material = m;
      const Vec3 inward[4] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)};
      const Vec3 at[4] = {Vec3(lo, 0, 0), Vec3(hi, 0, 0), Vec3(0, lo, 0), Vec3(0, hi, 0)};
      wall.X.orientation = Quat::FromTwoVectors(Vec3::UnitZ(), inward[side]);
      wall.X.position_m = at[side];
      w->addPlane(wall);
    }
    w->setTimeStep(5e-6);
    return w;
  };
  auto w = build(1);
  w->step(8000);  // 40 ms: the first grains have landed
  double settled_contacts = 0;
  const std::uint64_t straight = [&] {
    auto x = build(1);
    x->step(16000);
    settled_contacts = x->contactsPerParticle();
    return x->stateHash();
  }();
  binio::Writer wr;
  w->save(wr);
  const std::string bytes = wr.bytes();
  for (int threads : {1, 2}) {
    binio::Reader r(bytes.data(), bytes.size(), "pile checkpoint");
    auto resumed = World::load(r, threads);
    resumed->step(8000);
    EXPECT_EQ(resumed->stateHash(), straight) << threads << " thread(s)";
  }
  auto two = build(2);
  two->step(16000);
  EXPECT_EQ(two->stateHash(), straight);
  // The thread count changed between steps (as a sweep's farm does for its last cases).
  auto alternating = build(1);
  for (int block = 0; block < 16; ++block) {
    alternating->setThreads(1 + block % 2);
    alternating->step(1000);
  }
  EXPECT_EQ(alternating->stateHash(), straight);
  // Every query searched in full: last step's facet (by its normal, or by the index each pair
  // keeps and carries over a list rebuild, but never saves) only saves the search. The resumed
  // runs above start without those indices.
  auto searched = build(2, false);
  searched->step(16000);
  EXPECT_EQ(searched->stateHash(), straight);
  EXPECT_GT(settled_contacts, 1.0) << "the pile must be in contact for this to test anything";
}
