// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>

#include "shapes/util/rng.hpp"
#include "shapes/sphere_union.hpp"
#include "shapes/trisphere.hpp"

using namespace interlock;

namespace {
double sphereVolume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }
// Intersection of two balls of radius r at distance d (closed form).
double lensVolume(double r, double d) {
  return d >= 2 * r ? 0.0 : M_PI * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0;
}

// Monte Carlo estimate of the union's volume and second moments, with standard errors.
struct Mc {
  double V, V_se;
  Mat3 J;  // integral (r^2 I - x x^T) dV about the origin
  Mat3 J_se;
};
Mc monteCarlo(const TriSphere& t, int n, std::uint64_t seed) {
  Rng rng(seed);
  const double R = t.boundingRadius();
  const double box = 8 * R * R * R;
  double hits = 0;
  Mat3 S = Mat3::Zero(), S2 = Mat3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 x(rng.uniform(-R, R), rng.uniform(-R, R), rng.uniform(-R, R));
    bool in = false;
    for (int k = 0; k < 3 && !in; ++k)
      in = (x - t.subCentre(k)).squaredNorm() <= t.subRadius() * t.subRadius();
    if (!in) continue;
    hits += 1;
    const Mat3 j = Mat3::Identity() * x.squaredNorm() - x * x.transpose();
    S += j;
    S2 += j.cwiseProduct(j);
  }
  Mc m;
  const double p = hits / n;
  m.V = box * p;
  m.V_se = box * std::sqrt(p * (1 - p) / n);
  m.J = box * S / n;
  const Mat3 mean = S / n, mean2 = S2 / n;
  m.J_se = box * ((mean2 - mean.cwiseProduct(mean)) / n).cwiseSqrt();
  return m;
}
}  // namespace

TEST(Sphere, MassPropertiesMatchClosedForm) {
  const Sphere s(0.002);
  const MassProperties mp = s.massProperties(2875);
  EXPECT_DOUBLE_EQ(mp.volume_m3, sphereVolume(0.002));
  EXPECT_NEAR(mp.inertia_kgm2(0, 0), 0.4 * mp.mass_kg * 4e-6, 1e-24);
  EXPECT_THROW(Sphere(-1), ShapeError);
  EXPECT_THROW(Sphere(NAN), ShapeError);
}

TEST(SphereUnion, TwoSphereUnionVolumeIsTwoSpheresLessTheLens) {
  for (double d : {0.1, 0.5, 1.0, 1.5, 1.99}) {
    const double r = 1.0;
    const auto um = detail::coplanarEqualSphereUnion({{0, 0}, {d, 0}}, r);
    EXPECT_NEAR(um.volume, 2 * sphereVolume(r) - lensVolume(r, d), 1e-12) << "d = " << d;
    EXPECT_NEAR(um.first.x() / um.volume, d / 2, 1e-12);
  }
}

TEST(SphereUnion, DiscUnionAreaOfTwoDiscsMatchesLensFormula) {
  const double rho = 1.0, d = 1.2;
  const auto m = detail::equalDiscUnionMoments({{0, 0}, {d, 0}}, rho);
  const double lens = 2 * rho * rho * std::acos(d / (2 * rho)) - 0.5 * d * std::sqrt(4 * rho * rho - d * d);
  EXPECT_NEAR(m.A, 2 * M_PI - lens, 1e-13);
}

TEST(TriSphere, DisjointSpheresHaveThreeSphereVolumeAndParallelAxisInertia) {
  const double r = 1e-3, s = 2.5e-3;
  const TriSphere t(r, s);
  EXPECT_NEAR(t.volume(), 3 * sphereVolume(r), 1e-15 * 3 * sphereVolume(r) * 10);
  const MassProperties mp = t.massProperties(1.0);
  const double m1 = sphereVolume(r), a = s / std::sqrt(3.0);
  // About z: each sphere 2/5 m r^2 + m a^2; in-plane axes: 2/5 m r^2 + m a^2 / 2 (sum of 3).
  EXPECT_NEAR(mp.inertia_kgm2(2, 2), 3 * (0.4 * m1 * r * r + m1 * a * a), 1e-13 * mp.inertia_kgm2(2, 2));
  EXPECT_NEAR(mp.inertia_kgm2(0, 0), 3 * 0.4 * m1 * r * r + 1.5 * m1 * a * a, 1e-13 * mp.inertia_kgm2(0, 0));
  EXPECT_NEAR(mp.inertia_kgm2(0, 1), 0.0, 1e-12 * mp.inertia_kgm2(0, 0));
}

TEST(TriSphere, PairwiseOverlapWithoutTripleRegionMatchesLensClosedForm) {
  // sqrt(3) r <= s < 2 r: lenses overlap pairwise, the three never share a point.
  const double r = 1e-3;
  for (double s : {1.75e-3, 1.9e-3}) {
    const TriSphere t(r, s);
    const double exact = 3 * sphereVolume(r) - 3 * lensVolume(r, s);
    EXPECT_NEAR(t.volume(), exact, 1e-12 * exact) << "s = " << s;
  }
}

TEST(TriSphere, TripleOverlapVolumeAndInertiaAgreeWithMonteCarlo) {
  // The paper-like grain: spacing = sub-radius, so all three spheres share a core.
  const TriSphere t = TriSphere::fromCircumscribedRadius(3.9e-3, 1.0);
  const Mc mc = monteCarlo(t, 2'000'000, 7);
  EXPECT_NEAR(t.volume(), mc.V, 5 * mc.V_se);
  const MassProperties mp = t.massProperties(1.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mp.inertia_kgm2(i, i), mc.J(i, i), 5 * mc.J_se(i, i));
  // Inclusion-exclusion bounds: less than 3 spheres minus 3 lenses would be (triple added back).
  EXPECT_GT(t.volume(), 3 * sphereVolume(t.subRadius()) - 3 * lensVolume(t.subRadius(), t.spacing()));
  EXPECT_LT(t.volume(), 3 * sphereVolume(t.subRadius()));
}

TEST(TriSphere, VolumeIsContinuousAsTheTripleRegionAppears) {
  const double r = 1.0, s0 = std::sqrt(3.0) * r;
  const double below = TriSphere(r, s0 * (1 - 1e-7)).volume();
  const double above = TriSphere(r, s0 * (1 + 1e-7)).volume();
  EXPECT_NEAR(below, above, 1e-6 * below);
}

TEST(TriSphere, SmallSpacingTendsToOneSphere) {
  const double r = 1.0;
  EXPECT_NEAR(TriSphere(r, 1e-6).volume(), sphereVolume(r), 1e-5);
}

TEST(TriSphere, CircumscribedRadiusIsRespected) {
  const TriSphere t = TriSphere::fromCircumscribedRadius(3.9e-3, 1.0);
  EXPECT_NEAR(t.boundingRadius(), 3.9e-3, 1e-15);
  EXPECT_NEAR(t.spacing(), t.subRadius(), 1e-18);
  EXPECT_THROW(TriSphere(1e-3, 0), ShapeError);
}
