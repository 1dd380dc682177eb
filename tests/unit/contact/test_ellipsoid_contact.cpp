// SPDX-License-Identifier: GPL-3.0-or-later
// Ellipsoid contacts: the analytic plane override against its closed form, a round ellipsoid
// against the sphere overrides, the certificate left by a separated query, and the pair table's
// completeness over every grain kind.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "contact/analytic.hpp"
#include "contact/convex_body.hpp"
#include "contact/scenes.hpp"
#include "shapes/util/rng.hpp"

using namespace interlock;

TEST(AnalyticEllipsoidPlane, DepthIsTheSupportHeightOfTheRotatedEllipsoid) {
  // An ellipsoid with centre at height h over the plane z = 0 reaches down to h - |A R^T z| (the
  // support value along -z of the rotated body, A = diag(a, b, c)).
  const Ellipsoid E(Vec3(3e-3, 2e-3, 1e-3));
  Rng rng(11);
  std::uint64_t st = 4;
  for (int k = 0; k < 200; ++k) {
    Pose X;
    X.orientation = scenes::randomRotation(st);
    const double reach = E.semi_axes_m.cwiseProduct(X.orientation.conjugate() * Vec3::UnitZ()).norm();
    X.position_m = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), reach * rng.uniform(0.8, 1.2));
    Contact c;
    const bool hit = analytic::ellipsoidPlane(E, X, Pose{}, c);
    const double depth = reach - X.position_m.z();
    ASSERT_EQ(hit, depth >= 0) << k;
    if (!hit) continue;
    EXPECT_NEAR(c.depth_m, depth, 1e-15);
    EXPECT_NEAR((c.normal + Vec3::UnitZ()).norm(), 0, 1e-15) << "normal from the grain into the wall";
    EXPECT_NEAR(c.point_m.z(), -0.5 * depth, 1e-15) << "contact point at mid-depth";
    // The deepest point is on the ellipsoid's surface.
    const Vec3 deepest_B = X.toBody(c.point_m - Vec3(0, 0, 0.5 * depth));
    EXPECT_NEAR(deepest_B.cwiseQuotient(E.semi_axes_m).norm(), 1, 1e-9);
  }
}

TEST(EllipsoidContact, RoundEllipsoidAgreesWithTheSphereOverrides) {
  // Semi-axes (r, r, r): the generic path on the ellipsoid's support function must give the
  // analytic sphere answers against a sphere, a polyhedron, a triangle and a plane.
  scenes::RandomPairConfig rc;
  rc.seed = 31;
  int compared = 0;
  for (auto t : {scenes::PairType::SphereSphere, scenes::PairType::SpherePoly, scenes::PairType::SphereTriangle}) {
    for (const auto& pc : scenes::randomPairs(t, 100, rc)) {
      const double r = pc.a.ref().as<Sphere>().radius_m;
      const Ellipsoid E(Vec3::Constant(r));
      Manifold ms, me;
      collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, {}, ms);
      collide(ShapeRef(E), pc.Xa, pc.b.ref(), pc.Xb, {}, me);
      ASSERT_EQ(ms.n, me.n) << scenes::pairTypeName(t) << " " << pc.tag;
      if (ms.n == 0) continue;
      ++compared;
      EXPECT_NEAR(me.c[0].depth_m, ms.c[0].depth_m, 1e-9 * r) << scenes::pairTypeName(t);
      EXPECT_GT(me.c[0].normal.dot(ms.c[0].normal), 1 - 1e-9) << scenes::pairTypeName(t);
      EXPECT_NEAR((me.c[0].point_m - ms.c[0].point_m).norm(), 0, 1e-6 * r) << scenes::pairTypeName(t);
    }
  }
  EXPECT_GT(compared, 100);
  Pose X;
  X.position_m = Vec3(0, 0, 0.9e-3);
  Manifold ms, me;
  collide(ShapeRef(Sphere(1e-3)), X, ShapeRef(Plane{}), Pose{}, {}, ms);
  collide(ShapeRef(Ellipsoid(Vec3::Constant(1e-3))), X, ShapeRef(Plane{}), Pose{}, {}, me);
  ASSERT_EQ(me.n, 1);
  EXPECT_NEAR(me.c[0].depth_m, ms.c[0].depth_m, 1e-18);
}

TEST(EllipsoidContact, SeparatedQueryLeavesASeparatingDirection) {
  // The warm start's early out needs a direction that proves separation; a separated ellipsoid
  // pair must leave one behind in warm_dir.
  scenes::RandomPairConfig rc;
  rc.seed = 8;
  int separated = 0;
  for (auto t : {scenes::PairType::EllipsoidEllipsoid, scenes::PairType::EllipsoidPoly, scenes::PairType::EllipsoidTriangle}) {
    for (const auto& pc : scenes::randomPairs(t, 80, rc)) {
      NarrowphaseOptions o;
      Vec3 warm = Vec3::Zero();
      o.warm_dir = &warm;
      Manifold m;
      ASSERT_EQ(collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, o, m), Status::Ok);
      if (m.n > 0) continue;
      ++separated;
      const detail::ConvexBody A(pc.a.ref(), pc.Xa), B(pc.b.ref(), pc.Xb);
      ASSERT_GT(warm.squaredNorm(), 0) << scenes::pairTypeName(t);
      // The warm direction is stored A -> B for the table's (A, B) order, whichever was called.
      EXPECT_LT(detail::projectedOverlap(A, B, warm.normalized()), 0) << scenes::pairTypeName(t);
    }
  }
  EXPECT_GT(separated, 30);
}

TEST(PairTableCompleteness, EveryGrainKindCollidesWithEveryKind) {
  // One shape of each kind; every pair but wall-wall must have a narrowphase (the table throws
  // at build time if a grain kind lacks one, so this fails for a new kind left unregistered).
  const Sphere s(1e-3);
  const TriSphere t = TriSphere::fromCircumscribedRadius(1.5e-3);
  const ConvexPolyhedron p = ConvexPolyhedron::box(Vec3::Constant(2e-3));
  const Ellipsoid e(Vec3(1.5e-3, 1e-3, 0.8e-3));
  const Plane pl;
  const Triangle tr{{Vec3(-5e-3, -5e-3, 0), Vec3(5e-3, -5e-3, 0), Vec3(0, 5e-3, 0)}};
  std::vector<ShapeRef> all{s, t, p, e, pl, tr};
  ASSERT_EQ(static_cast<int>(all.size()), kShapeKinds) << "add the new kind's sample shape here";
  Pose Xa, Xb;
  Xb.position_m = Vec3(0, 0, 1.5e-3);
  for (const auto& a : all)
    for (const auto& b : all) {
      if (!isGrainKind(a.kind) && !isGrainKind(b.kind)) continue;
      Manifold m;
      EXPECT_NO_THROW(collide(a, a.kind == ShapeKind::Plane ? Pose{} : Xa, b, Xb, {}, m))
          << shapeKindName(a.kind) << "-" << shapeKindName(b.kind);
    }
}
