// SPDX-License-Identifier: GPL-3.0-or-later
// rotateFree: the splitting of the free rigid-body flow (Dullweber, Leimkuhler & McLachlan 1997)
// written out per principal axis, with its own small-angle sin and cos, agrees with the same
// splitting through Eigen's AngleAxis and libm to rounding, and converges at second order in the
// step; the small-angle sin and cos are within one ulp of the true values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "integrate/rotation.hpp"

using namespace interlock;

namespace {

/// The same splitting through Eigen::AngleAxisd and libm's sin and cos (the form rotateFree had
/// until 2026-12-21, to the bit).
Quat rotateFreeByAngleAxis(const Quat& q, const Vec3& L_W, const Vec3& inv_I, double h) {
  if (inv_I.x() == inv_I.y() && inv_I.y() == inv_I.z()) {  // a sphere: one exact rotation
    const Vec3 w = L_W * inv_I.x();
    const double a = w.norm() * h;
    if (a == 0) return q;
    return (Quat(Eigen::AngleAxisd(a, w / w.norm())) * q).normalized();
  }
  Quat qq = q;
  Vec3 Lb = q.conjugate() * L_W;
  auto sub = [&](int k, double t) {
    const double phi = t * Lb[k] * inv_I[k];
    if (phi == 0) return;
    const Eigen::AngleAxisd rot(phi, Vec3::Unit(k));
    qq = qq * Quat(rot);
    Lb = rot.inverse() * Lb;
  };
  sub(0, 0.5 * h);
  sub(1, 0.5 * h);
  sub(2, h);
  sub(1, 0.5 * h);
  sub(0, 0.5 * h);
  return qq.normalized();
}

/// One ulp of a value of magnitude |v| (the spacing of doubles there).
double ulp(double v) { return std::nextafter(std::abs(v), INFINITY) - std::abs(v); }

TEST(SinCosSmall, IsWithinOneUlpOfTheTrueSineAndCosineUpToItsPolynomialBound) {
  // Reference: the x87 long double sinl/cosl, 11 more bits than a double. Angles spread over
  // magnitudes 1e-9..1/16 rad (a grain's turn a step) and packed near the bound, where the
  // polynomials' omitted terms are largest.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), logu(-9, std::log10(0.0625));
  double worst_s = 0, worst_c = 0;
  for (int k = 0; k < 400000; ++k) {
    double x = (k % 4 == 0) ? 0.0625 * u(rng) : std::copysign(std::pow(10.0, logu(rng)), u(rng));
    if (k == 0) x = 0.0625;
    if (k == 1) x = -0.0625;
    const SinCos sc = sinCosSmall(x);
    const long double xs = sinl(static_cast<long double>(x)), xc = cosl(static_cast<long double>(x));
    worst_s = std::max(worst_s, static_cast<double>(std::abs(sc.s - xs)) / ulp(static_cast<double>(xs)));
    worst_c = std::max(worst_c, static_cast<double>(std::abs(sc.c - xc)) / ulp(static_cast<double>(xc)));
  }
  EXPECT_LT(worst_s, 1.0) << "sin: worst error in ulps";
  EXPECT_LT(worst_c, 1.0) << "cos: worst error in ulps";
  // Beyond the bound it is libm's, and NaN stays NaN.
  for (double x : {0.0625 * (1 + 1e-15), 0.5, -3.0, 100.0}) {
    EXPECT_EQ(sinCosSmall(x).s, std::sin(x)) << x;
    EXPECT_EQ(sinCosSmall(x).c, std::cos(x)) << x;
  }
  EXPECT_TRUE(std::isnan(sinCosSmall(NAN).s) && std::isnan(sinCosSmall(NAN).c));
}

TEST(RotateFree, AgreesWithEigensAngleAxisSplittingToRounding) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_real_distribution<double> logu(-6, 2);
  // Unit quaternions' components are <= 1: five sub-turns and a normalisation, each a few
  // roundings, stay within a few 1e-16 of the libm form; a wrong sign, axis or angle would be
  // off by the turn itself (>= 1e-12 here, the steps' smallest turns excepted).
  double worst = 0;
  int cases = 0, turned = 0;
  for (int k = 0; k < 200000; ++k) {
    const Quat q = Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    // Grain-like scales: angular momentum 1e-12..1e-4 kg m^2/s, inverse inertia 1e4..1e10.
    const Vec3 L = std::pow(10.0, -12 + 8 * (0.5 + 0.5 * u(rng))) * Vec3(u(rng), u(rng), u(rng));
    Vec3 inv_I(std::pow(10.0, 7 + 3 * u(rng)), std::pow(10.0, 7 + 3 * u(rng)), std::pow(10.0, 7 + 3 * u(rng)));
    if (k % 7 == 0) inv_I.y() = inv_I.x();  // two equal moments (a tri-sphere's)
    if (k % 11 == 0) inv_I.z() = inv_I.y() = inv_I.x();  // a sphere's: one exact rotation
    const double h = std::pow(10.0, logu(rng)) * 1e-5;
    // Components exactly zero now and then: the turns they skip must be skipped alike.
    Vec3 Lz = L;
    if (k % 5 == 0) Lz[k % 3] = 0;
    // A step that turns a grain by a radian or more is no DEM step (and there the five sub-turns
    // amplify a rounding difference in the angular momentum's body components without bound).
    if ((Lz.cwiseAbs().cwiseProduct(inv_I)).maxCoeff() * h > 1.0) continue;
    ++cases;
    const Quat a = rotateFree(q, Lz, inv_I, h), b = rotateFreeByAngleAxis(q, Lz, inv_I, h);
    worst = std::max(worst, (a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff());
    if ((b.coeffs() - q.coeffs()).cwiseAbs().maxCoeff() > 1e-12) ++turned;
  }
  EXPECT_LT(worst, 2e-15) << "largest component difference over " << cases << " random steps";
  EXPECT_GT(cases, 150000);
  EXPECT_GT(turned, cases / 2) << "most steps must turn the grain measurably for this to test anything";
}

TEST(RotateFree, TheAsymmetricTopsOrientationConvergesAtSecondOrderInTheStep) {
  // An asymmetric top (inverse inertia 1 : 2 : 3) spun about no principal axis for 1 s: the end
  // orientation's error against a fine-step reference falls as h^2 (halving h quarters it).
  const Vec3 inv_I(1.0, 2.0, 3.0), L(0.3, 1.0, 0.2);
  auto run = [&](int n) {
    Quat q = Quat::Identity();
    for (int s = 0; s < n; ++s) q = rotateFree(q, L, inv_I, 1.0 / n);
    return q;
  };
  const Quat ref = run(1 << 16);
  auto err = [&](int n) {
    const Quat q = run(n);
    return std::min((q.coeffs() - ref.coeffs()).norm(), (q.coeffs() + ref.coeffs()).norm());
  };
  const double e1 = err(256), e2 = err(512);
  EXPECT_GT(e1, 1e-9) << "the coarse step must show an error for its order to be measured";
  EXPECT_NEAR(e1 / e2, 4.0, 0.4) << e1 << " " << e2;
}

}  // namespace
