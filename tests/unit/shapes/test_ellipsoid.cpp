// SPDX-License-Identifier: GPL-3.0-or-later
// The ellipsoid grain: exact mass properties, its support function and line exit against closed
// forms and sampling, and its refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shapes/ellipsoid.hpp"
#include "shapes/shape.hpp"

using namespace interlock;

TEST(Ellipsoid, MassPropertiesMatchClosedFormsAndMonteCarlo) {
  const Ellipsoid E(Vec3(3e-3, 2e-3, 1e-3));
  const double rho = 2650;
  const auto mp = E.massProperties(rho);
  const double V = 4.0 / 3.0 * M_PI * 6e-9;
  EXPECT_NEAR(mp.volume_m3, V, 1e-15 * V);
  EXPECT_NEAR(mp.mass_kg, rho * V, 1e-12 * rho * V);
  // Monte Carlo over the bounding box: volume and the second moments, within 4 standard errors.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 400000;
  double in = 0, Ixx = 0, Iyy = 0, Izz = 0;
  for (int k = 0; k < n; ++k) {
    const Vec3 p(3e-3 * u(rng), 2e-3 * u(rng), 1e-3 * u(rng));
    if (!E.contains(p)) continue;
    ++in;
    Ixx += p.y() * p.y() + p.z() * p.z(), Iyy += p.x() * p.x() + p.z() * p.z(), Izz += p.x() * p.x() + p.y() * p.y();
  }
  const double box = 8 * 6e-9, frac = in / n, se = std::sqrt(frac * (1 - frac) / n);
  EXPECT_NEAR(mp.volume_m3, box * frac, 4 * box * se);
  const Vec3 Imc = Vec3(Ixx, Iyy, Izz) / in * mp.mass_kg;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mp.inertia_kgm2(k, k), Imc[k], 0.01 * Imc[k]) << k;
  EXPECT_EQ(mp.inertia_kgm2(0, 1), 0.0);
  // I_zz = m (a^2 + b^2) / 5 about the shortest axis: the largest moment.
  EXPECT_NEAR(mp.inertia_kgm2(2, 2), mp.mass_kg / 5 * (9e-6 + 4e-6), 1e-12 * mp.inertia_kgm2(2, 2));
}

TEST(Ellipsoid, SupportPointLiesOnTheSurfaceAndMaximisesTheProjection) {
  const Ellipsoid E(Vec3(3e-3, 2e-3, 1e-3));
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g;
  for (int k = 0; k < 500; ++k) {
    const Vec3 d(g(rng), g(rng), g(rng));
    const Vec3 s = E.support(d);
    EXPECT_NEAR(s.cwiseQuotient(E.semi_axes_m).squaredNorm(), 1.0, 1e-12);
    // The support value of an ellipsoid is |A d| (A = diag(a, b, c)).
    EXPECT_NEAR(d.dot(s), E.semi_axes_m.cwiseProduct(d).norm(), 1e-15);
    // No sampled surface point projects further.
    for (int j = 0; j < 20; ++j) {
      const Vec3 p = E.semi_axes_m.cwiseProduct(Vec3(g(rng), g(rng), g(rng)).normalized());
      EXPECT_LE(d.dot(p), d.dot(s) + 1e-15);
    }
  }
  EXPECT_DOUBLE_EQ(E.boundingRadius(), 3e-3);
}

TEST(Ellipsoid, EquivalentDiameterAndZinggRatiosAreKept) {
  const auto E = Ellipsoid::fromEquivalentDiameter(6e-3, 0.7, 0.5);
  EXPECT_NEAR(2 * E.volumeEquivalentRadius(), 6e-3, 1e-15);
  EXPECT_NEAR(E.semi_axes_m.y() / E.semi_axes_m.x(), 0.7, 1e-14);
  EXPECT_NEAR(E.semi_axes_m.z() / E.semi_axes_m.y(), 0.5, 1e-14);
  const auto S = Ellipsoid::fromEquivalentDiameter(6e-3, 1, 1);
  EXPECT_NEAR((S.semi_axes_m - Vec3::Constant(3e-3)).norm(), 0, 1e-18) << "1, 1 is the sphere";
}

TEST(Ellipsoid, VerticalLineExitsAtTheSurfaceHeight) {
  const Ellipsoid E(Vec3(3e-3, 2e-3, 1e-3));
  double t = 0;
  // Through the centre along z: exits at c.
  ASSERT_TRUE(E.lineExit(Vec3(0, 0, -5e-3), Vec3::UnitZ(), t));
  EXPECT_NEAR(t, 5e-3 + 1e-3, 1e-18);
  // Off-centre: z = c sqrt(1 - x^2/a^2 - y^2/b^2).
  ASSERT_TRUE(E.lineExit(Vec3(1e-3, 1e-3, 0), Vec3::UnitZ(), t));
  EXPECT_NEAR(t, 1e-3 * std::sqrt(1 - 1.0 / 9 - 1.0 / 4), 1e-18);
  EXPECT_FALSE(E.lineExit(Vec3(3.1e-3, 0, 0), Vec3::UnitZ(), t));
}

TEST(Ellipsoid, NonPositiveOrNonFiniteSizesAreRefusedWithTheAxis) {
  try {
    Ellipsoid(Vec3(1e-3, -1e-3, 1e-3));
    FAIL() << "a negative semi-axis must be refused";
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("semi-axis b"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Ellipsoid(Vec3(1e-3, 1e-3, NAN)), ShapeError);
  EXPECT_THROW(Ellipsoid::fromEquivalentDiameter(1e-3, 1.2, 0.5), ShapeError);
}

TEST(ShapeKinds, EveryKindHasOneNameThatParsesBack) {
  for (int k = 0; k < kShapeKinds; ++k) {
    const auto kind = static_cast<ShapeKind>(k);
    EXPECT_EQ(shapeKindFromName(shapeKindName(kind)), kind);
  }
  EXPECT_THROW(shapeKindFromName("cube"), std::invalid_argument);
  // AnyShape's alternatives are in ShapeKind's order.
  EXPECT_EQ(AnyShape(Ellipsoid(Vec3::Constant(1e-3))).kind(), ShapeKind::Ellipsoid);
  EXPECT_EQ(static_cast<int>(AnyShape(Ellipsoid(Vec3::Constant(1e-3))).v.index()), static_cast<int>(ShapeKind::Ellipsoid));
}
