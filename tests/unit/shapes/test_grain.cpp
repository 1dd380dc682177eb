// SPDX-License-Identifier: GPL-3.0-or-later
// shapes/grain.hpp: what a placed grain answers, checked the same way for every grain shape
// through visitGrain, so a new shape gets these checks by being added to kGrains.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "shapes/grain.hpp"
#include "shapes/util/rng.hpp"

using namespace interlock;

namespace {
std::vector<AnyShape> grains() {
  AngularGrainParams ap;
  ap.n_vertices = 14, ap.elongation = 0.8, ap.flatness = 0.7, ap.equivalent_diameter_m = 6e-3, ap.seed = 3;
  return {Sphere(3e-3), TriSphere(2e-3, 2.4e-3), generateAngularGrain(ap), Ellipsoid(Vec3(4e-3, 2.5e-3, 1.5e-3))};
}
Quat randomRotation(Rng& g) {
  return Quat(g.normal(), g.normal(), g.normal(), g.normal()).normalized();
}
}  // namespace

TEST(Grain, WallsAreNotGrains) {
  EXPECT_EQ(visitGrain(AnyShape(Plane{}), -1, [](const auto&) { return 1; }), -1);
  EXPECT_EQ(visitGrain(AnyShape(Triangle{}), -1, [](const auto&) { return 1; }), -1);
  for (const auto& g : grains()) EXPECT_EQ(visitGrain(g, -1, [](const auto&) { return 1; }), 1) << shapeKindName(g.kind());
}

// The highest point on a vertical line is on the surface: a point a hair below it is inside the
// grain, a hair above is not; over a grid of lines the highest of them approaches the grain's top.
TEST(Grain, TopOnALineIsTheSurfaceAndItsMaximumIsTheTop) {
  Rng rng(11);
  for (const auto& sh : grains()) {
    for (int trial = 0; trial < 5; ++trial) {
      const Vec3 x(0.01 * rng.uniform(), 0.01 * rng.uniform(), 0.05);
      const Quat q = randomRotation(rng);
      const double top = visitGrain(sh, 0.0, [&](const auto& g) { return topZ(g, x, q); });
      const double R = sh.ref().boundingRadius();
      double best = -std::numeric_limits<double>::infinity();
      int hits = 0;
      for (int a = -40; a <= 40; ++a)
        for (int b = -40; b <= 40; ++b) {
          // 0.999: no line of the grid grazes a sphere exactly at its rim (a tangent line has no inside).
          const double px = x.x() + 0.999 * R * a / 40, py = x.y() + 0.999 * R * b / 40;
          const double z = visitGrain(sh, 0.0, [&](const auto& g) { return topZAt(g, x, q, px, py); });
          if (!std::isfinite(z)) continue;
          ++hits, best = std::max(best, z);
          EXPECT_LE(z, top + 1e-12) << shapeKindName(sh.kind());
          const bool below = visitGrain(sh, false, [&](const auto& g) { return holds(g, Vec3(px, py, z - 1e-9) - x, q); });
          const bool above = visitGrain(sh, false, [&](const auto& g) { return holds(g, Vec3(px, py, z + 1e-9) - x, q); });
          EXPECT_TRUE(below) << shapeKindName(sh.kind()) << " at " << a << "," << b;
          EXPECT_FALSE(above) << shapeKindName(sh.kind()) << " at " << a << "," << b;
        }
      EXPECT_GT(hits, 100) << shapeKindName(sh.kind());
      // A grid of spacing R/40 finds the top within the sag of the flattest cap over half a cell.
      EXPECT_NEAR(best, top, 0.02 * R) << shapeKindName(sh.kind());
    }
  }
}

TEST(Grain, SavedGrainsLoadBackTheSame) {
  for (const auto& sh : grains()) {
    binio::Writer w;
    visitGrain(sh, 0, [&](const auto& g) {
      saveGrain(g, w);
      return 0;
    });
    binio::Reader r(w.bytes().data(), w.bytes().size(), "test");
    const AnyShape back = loadGrain(sh.kind(), r);
    ASSERT_EQ(back.kind(), sh.kind());
    binio::Writer w2;
    visitGrain(back, 0, [&](const auto& g) {
      saveGrain(g, w2);
      return 0;
    });
    EXPECT_EQ(w.bytes(), w2.bytes()) << shapeKindName(sh.kind());
    EXPECT_EQ(back.ref().boundingRadius(), sh.ref().boundingRadius());
  }
  binio::Writer bad;
  bad.pod(-1.0);
  binio::Reader r(bad.bytes().data(), bad.bytes().size(), "bad.ilbed");
  EXPECT_THROW(loadGrain(ShapeKind::Sphere, r), binio::FormatError);
}

TEST(Grain, DrawingsLieOnTheSurface) {
  Rng rng(5);
  for (const auto& sh : grains()) {
    const Vec3 x(0.1, 0.2, 0.3);
    const Quat q = randomRotation(rng);
    Surface S;
    visitGrain(sh, 0, [&](const auto& g) {
      drawGrain(g, x, q, 7, S);
      return 0;
    });
    for (const auto& b : S.balls) {
      EXPECT_EQ(b.grain, 7);
      // A ball's top is a surface point: inside a hair below, outside a hair above.
      const Vec3 top = b.centre_m + Vec3(0, 0, b.radius_m);
      EXPECT_TRUE(visitGrain(sh, false, [&](const auto& g) { return holds(g, top - Vec3(0, 0, 1e-9) - x, q); }));
    }
    for (const auto& v : S.vertices_m) {
      // Each drawn vertex is on the surface: the grain holds the point pulled 0.1 % towards its
      // centre and not the one pushed 0.1 % out.
      EXPECT_TRUE(visitGrain(sh, false, [&](const auto& g) { return holds(g, 0.999 * (v - x), q); }));
      EXPECT_FALSE(visitGrain(sh, false, [&](const auto& g) { return holds(g, 1.001 * (v - x), q); }));
    }
    EXPECT_EQ(S.faces.size(), S.face_grain.size());
    const bool round = sh.kind() == ShapeKind::Sphere || sh.kind() == ShapeKind::TriSphere;
    EXPECT_EQ(S.balls.empty(), !round);
    EXPECT_EQ(S.faces.empty(), round);
  }
}

TEST(Grain, TimeStepRadiusIsTheHertzRadiusExceptAnEllipsoidsSmallestSemiAxis) {
  for (const auto& sh : grains()) {
    const double h = visitGrain(sh, 0.0, [](const auto& g) { return hertzRadius(g); });
    const double t = visitGrain(sh, 0.0, [](const auto& g) { return timeStepRadius(g); });
    if (sh.kind() == ShapeKind::Ellipsoid)
      EXPECT_EQ(t, 1.5e-3);
    else
      EXPECT_EQ(t, h);
    EXPECT_GT(h, 0);
  }
  EXPECT_EQ(hertzRadius(TriSphere(2e-3, 2.4e-3)), 2e-3);  // each sub-contact is a sphere contact
}
