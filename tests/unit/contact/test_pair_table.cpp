// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>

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
