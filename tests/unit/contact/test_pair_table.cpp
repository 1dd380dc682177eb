// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "contact/convex_body.hpp"
#include "contact/scenes.hpp"

using namespace interlock;

namespace {
Manifold run(const scenes::PairCase& pc, bool swap, NarrowphaseOptions o = {}) {
  Manifold m;
  const Status s = swap ? collide(pc.b.ref(), pc.Xb, pc.a.ref(), pc.Xa, o, m)
                        : collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, o, m);
  EXPECT_EQ(s, Status::Ok);
  return m;
}
}  // namespace

TEST(PairTable, SwappingAandBFlipsTheNormalAndKeepsDepth) {
  scenes::RandomPairConfig rc;
  rc.seed = 21;
  for (auto t : scenes::allPairTypes()) {
    for (const auto& pc : scenes::randomPairs(t, 60, rc)) {
      const Manifold ab = run(pc, false), ba = run(pc, true);
      ASSERT_EQ(ab.n, ba.n) << scenes::pairTypeName(t);
      for (int i = 0; i < ab.n; ++i) {
        // Find the matching sub-contact (sub indices swap).
        const Contact* m = nullptr;
        for (int k = 0; k < ba.n; ++k)
          if (ba.c[k].sub_a == ab.c[i].sub_b && ba.c[k].sub_b == ab.c[i].sub_a) m = &ba.c[k];
        ASSERT_NE(m, nullptr);
        EXPECT_NEAR(ab.c[i].depth_m, m->depth_m, 1e-9 * pc.size_m) << scenes::pairTypeName(t);
        EXPECT_GT(-ab.c[i].normal.dot(m->normal), 1 - 1e-9) << scenes::pairTypeName(t);
      }
    }
  }
}

TEST(PairTable, WallsDoNotCollideWithWalls) {
  const Plane p;
  const Triangle t{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}};
  Manifold m;
  EXPECT_THROW(collide(ShapeRef(p), Pose{}, ShapeRef(t), Pose{}, {}, m), std::logic_error);
  EXPECT_THROW(collide(ShapeRef(p), Pose{}, ShapeRef(p), Pose{}, {}, m), std::logic_error);
}

TEST(PairTable, BackendNamesRoundTrip) {
  for (Backend b : allBackends()) EXPECT_EQ(backendFromName(backendName(b)), b);
  EXPECT_FALSE(backendFromName("gjk").has_value());
}

TEST(NarrowphaseContract, TranslatingBByDepthAlongNormalBringsTouching) {
  // Exactly what the contract promises, checked with the exact projected overlap.
  scenes::RandomPairConfig rc;
  rc.seed = 5;
  for (auto t : {scenes::PairType::PolyPoly, scenes::PairType::PolyTriangle, scenes::PairType::SpherePoly,
                 scenes::PairType::SphereTriangle}) {
    for (const auto& pc : scenes::randomPairs(t, 200, rc)) {
      const Manifold m = run(pc, false);
      if (m.n == 0) continue;
      Pose Xb = pc.Xb;
      Xb.position_m += m.c[0].depth_m * m.c[0].normal;
      const detail::ConvexBody A(pc.a.ref(), pc.Xa), B(pc.b.ref(), Xb);
      EXPECT_NEAR(detail::projectedOverlap(A, B, m.c[0].normal), 0.0, 1e-9 * pc.size_m)
          << scenes::pairTypeName(t);
      // ... and the pair then no longer overlaps deeper than the band.
      Manifold after;
      collide(pc.a.ref(), pc.Xa, pc.b.ref(), Xb, {}, after);
      if (after.n) EXPECT_LT(after.c[0].depth_m, 1e-8 * pc.size_m) << scenes::pairTypeName(t);
    }
  }
}

TEST(NarrowphaseContract, NonFinitePoseIsReportedNotSwallowed) {
  const Sphere s(1e-3);
  Pose bad;
  bad.position_m = Vec3(NAN, 0, 0);
  Manifold m;
  EXPECT_EQ(collide(ShapeRef(s), bad, ShapeRef(s), Pose{}, {}, m), Status::NotFinite);
  const auto cube = ConvexPolyhedron::box(Vec3(1e-3, 1e-3, 1e-3));
  EXPECT_EQ(collide(ShapeRef(cube), Pose{}, ShapeRef(cube), bad, {}, m), Status::NotFinite);
}

TEST(NarrowphaseContract, WarmStartGivesTheColdAnswer) {
  scenes::RandomPairConfig rc;
  rc.seed = 9;
  for (const auto& pc : scenes::randomPairs(scenes::PairType::PolyPoly, 200, rc)) {
    const Manifold cold = run(pc, false);
    Vec3 w = (pc.Xb.position_m - pc.Xa.position_m).normalized();
    NarrowphaseOptions o;
    o.warm_dir = &w;
    const Manifold warm = run(pc, false, o);
    ASSERT_EQ(cold.n, warm.n);
    if (cold.n) EXPECT_NEAR(cold.c[0].depth_m, warm.c[0].depth_m, 1e-9 * pc.size_m);
  }
}

TEST(TriSphereCompound, ContactIsPerSubSphereNeverTheHull) {
  const TriSphere t(1e-3, 1.5e-3);  // spheres overlap; the waist between them is concave
  // A small sphere in the waist: inside the convex hull of the three spheres, outside all of
  // them. A hull-based contact would report overlap; the compound must not.
  // Spheres 1 and 2 sit at 120 and 240 degrees; their union's surface crosses the -x axis at
  // a/2 + sqrt(r^2 - s^2/4) = 1.094 mm, their hull at a/2 + r = 1.433 mm.
  const double a = t.spacing() / std::sqrt(3.0);
  const Sphere probe(0.1e-3);
  Pose Xp;
  Xp.position_m = Vec3(-1.27e-3, 0, 0);
  double gap = 1e9;
  for (int i = 0; i < 3; ++i)
    gap = std::min(gap, (Xp.position_m - t.subCentre(i)).norm() - t.subRadius() - probe.radius_m);
  ASSERT_GT(gap, 0);                                             // outside every sphere
  ASSERT_LT(1.27e-3 + probe.radius_m, 0.5 * a + t.subRadius());  // inside the hull
  Manifold m;
  collide(ShapeRef(t), Pose{}, ShapeRef(probe), Xp, {}, m);
  EXPECT_EQ(m.n, 0);
}

// The tri-sphere-tri-sphere cell computes the nine sub-pairs in one place; it must give the
// compound forwarding's answer bit for bit (sphere A_i against tri-sphere B goes through the
// forwarding), in its order, or tri-sphere beds would change from one build to the next.
TEST(TriSphereCompound, PairCellGivesTheForwardingsContactsBitForBit) {
  std::uint64_t st = 3;
  int contacts = 0, pairs_touching = 0;
  for (int k = 0; k < 2000; ++k) {
    const TriSphere ta(1e-3 * (1 + 0.5 * (k % 3)), 1.7e-3), tb(1.2e-3, 2.1e-3 * (1 + 0.2 * (k % 2)));
    Pose Xa, Xb;
    Xa.orientation = scenes::randomRotation(st);
    Xb.orientation = scenes::randomRotation(st);
    Xa.position_m = Vec3(0.3, -0.2, 0.1);
    // Centres 0.4 to 1.1 of the sum of the bounding radii apart: from deep overlap to apart.
    const double reach = ta.boundingRadius() + tb.boundingRadius();
    Xb.position_m = Xa.position_m + (0.4 + 0.7 * (k % 97) / 96.0) * reach * (scenes::randomRotation(st) * Vec3::UnitX());
    Manifold cell;
    ASSERT_EQ(collide(ShapeRef(ta), Xa, ShapeRef(tb), Xb, {}, cell), Status::Ok);
    Manifold fwd;
    for (int i = 0; i < 3; ++i) {
      const Sphere si(ta.subRadius());
      Pose Xs = Xa;
      Xs.position_m = Xa.toWorld(ta.subCentre(i));
      Manifold m;
      ASSERT_EQ(collide(ShapeRef(si), Xs, ShapeRef(tb), Xb, {}, m), Status::Ok);
      for (int c = 0; c < m.n; ++c) m.c[c].sub_a = i, fwd.push(m.c[c]);
    }
    ASSERT_EQ(cell.n, fwd.n) << k;
    pairs_touching += cell.n > 0;
    for (int c = 0; c < cell.n; ++c, ++contacts) {
      EXPECT_EQ(cell.c[c].sub_a, fwd.c[c].sub_a);
      EXPECT_EQ(cell.c[c].sub_b, fwd.c[c].sub_b);
      EXPECT_EQ(std::memcmp(&cell.c[c].normal, &fwd.c[c].normal, sizeof(Vec3)), 0) << k;
      EXPECT_EQ(std::memcmp(&cell.c[c].depth_m, &fwd.c[c].depth_m, sizeof(double)), 0) << k;
      EXPECT_EQ(std::memcmp(&cell.c[c].point_m, &fwd.c[c].point_m, sizeof(Vec3)), 0) << k;
    }
  }
  EXPECT_GT(pairs_touching, 400);
  EXPECT_GT(contacts, 1000);
}

TEST(TriSphereCompound, LyingFlatOnAPlaneTouchesWithAllThreeSpheres) {
  const TriSphere t = TriSphere::fromCircumscribedRadius(3.9e-3);
  const Plane floor;
  Pose Xt;
  Xt.position_m = Vec3(0.3, 0.1, t.subRadius() - 1e-5);
  Manifold m;
  collide(ShapeRef(t), Xt, ShapeRef(floor), Pose{}, {}, m);
  ASSERT_EQ(m.n, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.c[i].depth_m, 1e-5, 1e-15);
    EXPECT_EQ(m.c[i].sub_a, i);
    EXPECT_NEAR(m.c[i].normal.z(), -1.0, 1e-15);
  }
}

// Regression: a polyhedral grain beside a wheel cleat's corner edge, just touching the cleat's
// outer face (geometry from the quick polyhedron bed at the step where the run failed: the
// grain's body vertices and pose, the cleat triangle in the mesh frame and the mesh's pose).
// There libccd's EPA answered with a "depth" of 17.5 mm along n_mesh = (0.921, -0.017, -0.390)
// through the triangle, which fired the grain off at 70 m/s. That answer is self-consistent
// (its projected overlap along n is its depth) and the centre line did not contradict it; the
// triangle's normal does, so the exact SAT answer is used. Rebuilt here, EPA itself happens to
// answer correctly (the hull's vertex order differs from the run's), so the test pins both the
// check on the recorded answer and the depth the narrowphase returns.
TEST(PolyhedronTriangle, GrainTouchingACleatCornerGetsTheMinimumDepthNotOneThroughTheTriangle) {
  const std::vector<Vec3> body = {
      {0.0048791800952939354, 0.0021557001917926893, 0.0067611607623245433},
      {0.0035914899514241697, -0.0091996880204519328, 0.0023819658701404929},
      {0.010864044138232392, -0.0015935316432009305, -0.00097460653171216024},
      {-0.0081874427761000432, -0.0029910241832071913, -0.0048475482954211651},
      {-0.0026953995864641639, 0.0074612725079871382, -0.0033340303763336951},
      {0.0022265683747958076, 0.0039301741417162419, -0.0064636773661804698},
      {-0.011021197124656759, 0.00046479789707847837, 0.0029390648424574982},
      {-0.0034324735529614476, -0.008434438530465025, -0.0029234336326988161},
      {0.0072797334959154563, 0.0066686842036357283, 0.0012161037432575771},
      {0.0076591512496278014, -0.00029892111381418497, -0.0050639692728390749},
      {-0.0067339950374008814, 0.0064905714712026061, 0.00059694294850903926},
      {-0.0064285759686905355, 0.0015724390877937494, 0.0063428040276828652}};
  const Quat q(-0.3937887406801554, 0.7416073553830077, 0.52765800486844738, 0.12855344434751012);
  const Vec3 pos{0.19463010943302483, 0.065490556306814371, 0.066622223427990554};
  // The run's body-frame vertices are already centred and principal: the hull keeps them
  // (inputFromBody ~ identity), and the grain is placed by the run's pose.
  const ConvexPolyhedron P = ConvexPolyhedron::fromPoints(body, "cleat corner grain");
  Pose XP;
  XP.orientation = (q * P.inputFromBody().orientation).normalized();
  XP.position_m = q * P.inputFromBody().position_m + pos;
  const Triangle T{{Vec3{0.0053400853845186752, -0.080000000000000002, -0.13491300212608359},
                    Vec3{0.0083362349060318326, 0.080000000000000002, -0.13476105461956744},
                    Vec3{0.0083362349060318326, -0.080000000000000002, -0.13476105461956744}}};
  Pose XT;
  XT.position_m = Vec3(0.21077764001081373, 0.11, 0.20413826721894074);
  XT.orientation = Quat(0.99300179369105712, 0, 0.11809927064272319, 0);
  const detail::ConvexBody A(ShapeRef(P), XP), B(ShapeRef(T), XT);
  // EPA's recorded answer, made exactly self-consistent: depth = overlap along its normal.
  Contact bad;
  bad.normal = (XT.orientation * Vec3(0.921, -0.017, -0.390)).normalized();
  bad.depth_m = detail::projectedOverlap(A, B, bad.normal);
  const double R = P.boundingRadius();
  EXPECT_GT(bad.depth_m, R) << "the recorded answer goes through the triangle";
  const double tol = 1e-5 * R + 1e-2 * bad.depth_m;  // the check's tolerance
  EXPECT_GE(detail::projectedOverlap(A, B, (B.p - A.p).normalized()), bad.depth_m - tol)
      << "the centre line alone does not contradict it";
  EXPECT_TRUE(detail::depthContradicted(A, B, bad, Vec3::Zero()));
  // And what the pair table returns there: the minimum translation (SAT's answer), ~touching.
  Manifold m, ms;
  ASSERT_EQ(collide(ShapeRef(P), XP, ShapeRef(T), XT, NarrowphaseOptions{}, m), Status::Ok);
  NarrowphaseOptions sat;
  sat.backend = Backend::Sat;
  ASSERT_EQ(collide(ShapeRef(P), XP, ShapeRef(T), XT, sat, ms), Status::Ok);
  ASSERT_EQ(m.n, ms.n);
  for (int k = 0; k < m.n; ++k) {
    EXPECT_LT(m.c[k].depth_m, 1e-2 * R);
    EXPECT_NEAR(m.c[k].depth_m, ms.c[k].depth_m, 1e-6 * R);
    EXPECT_FALSE(detail::depthContradicted(A, B, ms.c[k], Vec3::Zero())) << "the exact answer passes its own check";
  }
}
