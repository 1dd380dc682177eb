// SPDX-License-Identifier: GPL-3.0-or-later
// Analytic overrides: checked against an independent exact characterisation (the depth is the
// minimum over directions of the projected overlap) and against the generic GJK/EPA path.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/analytic.hpp"
#include "contact/convex_body.hpp"
#include "contact/scenes.hpp"
#include "shapes/util/rng.hpp"

using namespace interlock;

namespace {
// (n, d) is the minimum-translation answer iff overlap(n) = d and overlap >= d in every
// direction; sampled globally and near n (where a wrong local minimum would show).
void expectMinimumTranslation(const scenes::PairCase& pc, const Contact& c, Rng& rng) {
  const detail::ConvexBody A(pc.a.ref(), pc.Xa), B(pc.b.ref(), pc.Xb);
  const double tol = 1e-12 * pc.size_m;
  EXPECT_NEAR(detail::projectedOverlap(A, B, c.normal), c.depth_m, tol);
  for (int k = 0; k < 400; ++k) {
    Vec3 d(rng.normal(), rng.normal(), rng.normal());
    if (k % 2) d = c.normal + 0.05 * d;  // near the claimed optimum
    d.normalize();
    EXPECT_GE(detail::projectedOverlap(A, B, d), c.depth_m - tol);
  }
}

Manifold query(const scenes::PairCase& pc, bool analytic) {
  NarrowphaseOptions o;
  o.analytic = analytic;
  Manifold m;
  EXPECT_EQ(collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, o, m), Status::Ok);
  return m;
}
}  // namespace

TEST(AnalyticSphereSphere, DepthNormalAndPointFollowFromTheCentres) {
  Contact c;
  ASSERT_TRUE(analytic::sphereSphere(1e-3, Vec3(0, 0, 0), 2e-3, Vec3(0, 2.9e-3, 0), c));
  EXPECT_NEAR(c.depth_m, 0.1e-3, 1e-18);
  EXPECT_NEAR(c.normal.y(), 1.0, 1e-15);
  EXPECT_NEAR(c.point_m.y(), 0.95e-3, 1e-18);  // midway through the overlap
  EXPECT_FALSE(analytic::sphereSphere(1e-3, Vec3(0, 0, 0), 2e-3, Vec3(0, 3.1e-3, 0), c));
  ASSERT_TRUE(analytic::sphereSphere(1e-3, Vec3(0, 0, 0), 2e-3, Vec3(0, 3e-3, 0), c));  // touching
  EXPECT_EQ(c.depth_m, 0.0);
}

TEST(AnalyticSpherePlane, DepthIsRadiusMinusHeightAlongTheTiltedNormal) {
  Pose Xp;
  Xp.orientation = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX()));
  Xp.position_m = Vec3(0, 0, 0.1);
  const Vec3 n = Xp.orientation * Vec3::UnitZ();
  Contact c;
  ASSERT_TRUE(analytic::spherePlane(2e-3, Xp.position_m + n * 1.5e-3 + Vec3(0.2, 0, 0), Xp, c));
  EXPECT_NEAR(c.depth_m, 0.5e-3, 1e-15);
  EXPECT_NEAR((c.normal + n).norm(), 0.0, 1e-15);
}

TEST(AnalyticPolyhedronPlane, RestingCubeGetsItsFaceCentroidAsContactPoint) {
  const auto cube = ConvexPolyhedron::box(Vec3(4e-3, 4e-3, 4e-3));
  Pose Xc;
  Xc.position_m = Vec3(0.1, 0.2, 2e-3 - 1e-6);
  Contact c;
  ASSERT_TRUE(analytic::polyhedronPlane(cube, Xc, Pose{}, c));
  EXPECT_NEAR(c.depth_m, 1e-6, 1e-15);
  EXPECT_NEAR(c.point_m.x(), 0.1, 1e-15);
  EXPECT_NEAR(c.point_m.y(), 0.2, 1e-15);
  EXPECT_NEAR(c.point_m.z(), -0.5e-6, 1e-15);
}

TEST(AnalyticSpherePolyhedron, IsTheMinimumTranslationAnswer) {
  scenes::RandomPairConfig rc;
  rc.seed = 31;
  Rng rng(2);
  int hits = 0;
  for (const auto& pc : scenes::randomPairs(scenes::PairType::SpherePoly, 300, rc)) {
    const Manifold m = query(pc, true);
    if (m.n) ++hits, expectMinimumTranslation(pc, m.c[0], rng);
  }
  EXPECT_GT(hits, 100);
}

TEST(AnalyticSphereTriangle, IsTheMinimumTranslationAnswer) {
  scenes::RandomPairConfig rc;
  rc.seed = 32;
  Rng rng(3);
  int hits = 0;
  for (const auto& pc : scenes::randomPairs(scenes::PairType::SphereTriangle, 300, rc)) {
    const Manifold m = query(pc, true);
    if (m.n) ++hits, expectMinimumTranslation(pc, m.c[0], rng);
  }
  EXPECT_GT(hits, 100);
}

TEST(AnalyticSpherePolyhedron, CentreInsideExitsThroughTheNearestFace) {
  const auto cube = ConvexPolyhedron::box(Vec3(4e-3, 4e-3, 4e-3));
  Contact c;
  ASSERT_TRUE(analytic::spherePolyhedron(1e-3, Vec3(1.5e-3, 0.2e-3, 0), cube, Pose{}, c));
  EXPECT_NEAR(c.depth_m, 1.5e-3, 1e-15);  // r + distance to the +x face (0.5 mm)
  EXPECT_NEAR(c.normal.x(), -1.0, 1e-15);  // B must move in -x for the sphere to exit at +x
}

// Each override against the generic GJK/EPA path. libccd's EPA is built for polytopes: on
// curved supports all support points of a sphere pair lie in one plane through the origin, and
// its polytope can stall, so a few generic answers are wrong. Agreement is required (depth
// within 2 % + 1e-4 of the grain size, normals within 2 degrees) except on pairs where the
// generic answer is provably wrong -- its own normal's projected overlap is not its depth --
// and those may be at most 1 % of the pairs.
class OverrideVsGeneric : public ::testing::TestWithParam<scenes::PairType> {};

TEST_P(OverrideVsGeneric, AgreesWithTheGenericPath) {
  scenes::RandomPairConfig rc;
  rc.seed = 41;
  int compared = 0, generic_wrong = 0;
  const auto cases = scenes::randomPairs(GetParam(), 500, rc);
  for (const auto& pc : cases) {
    const Manifold a = query(pc, true), g = query(pc, false);
    if (a.n != g.n) {
      // Only allowed right at touching.
      const double d = a.n ? a.c[0].depth_m : g.c[0].depth_m;
      EXPECT_LT(d, 1e-9 * pc.size_m) << pc.tag;
      continue;
    }
    for (int i = 0; i < a.n; ++i) {
      ++compared;
      const Contact &ca = a.c[i], &cg = g.c[i];
      const bool agree = std::abs(ca.depth_m - cg.depth_m) <= 0.02 * ca.depth_m + 1e-4 * pc.size_m &&
                         (ca.depth_m <= 1e-3 * pc.size_m ||
                          ca.normal.dot(cg.normal) > std::cos(2.0 * M_PI / 180));
      if (agree) continue;
      // Sub-sphere pairs of a tri-sphere are checked as spheres.
      scenes::PairCase sub = pc;
      if (pc.a.kind() == ShapeKind::TriSphere) {
        const auto& T = pc.a.ref().as<TriSphere>();
        sub.a = AnyShape(Sphere(T.subRadius()));
        sub.Xa.position_m = pc.Xa.toWorld(T.subCentre(ca.sub_a));
      }
      const detail::ConvexBody A(sub.a.ref(), sub.Xa), B(sub.b.ref(), sub.Xb);
      const double tol = 1e-9 * pc.size_m;
      EXPECT_NEAR(detail::projectedOverlap(A, B, ca.normal), ca.depth_m, tol) << "override inconsistent";
      const bool provably_wrong = std::abs(detail::projectedOverlap(A, B, cg.normal) - cg.depth_m) > tol;
      EXPECT_TRUE(provably_wrong) << pc.tag << ": analytic " << ca.depth_m << " generic " << cg.depth_m;
      ++generic_wrong;
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_LE(generic_wrong, static_cast<int>(cases.size()) / 100);
}

INSTANTIATE_TEST_SUITE_P(Overrides, OverrideVsGeneric,
                         ::testing::Values(scenes::PairType::SphereSphere, scenes::PairType::SpherePoly,
                                           scenes::PairType::SphereTriangle, scenes::PairType::TriSpherePoly,
                                           scenes::PairType::PolyPoly),
                         [](const auto& info) {
                           std::string s = scenes::pairTypeName(info.param);
                           for (auto& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });
