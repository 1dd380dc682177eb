// SPDX-License-Identifier: GPL-3.0-or-later
// rotateFree: the splitting of the free rigid-body flow (Dullweber, Leimkuhler & McLachlan 1997)
// written out per principal axis gives Eigen's AngleAxis arithmetic to the bit, and converges at
// second order in the step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "integrate/rotation.hpp"

using namespace interlock;

namespace {

/// The same splitting through Eigen::AngleAxisd (the form rotateFree had until 2026-12-21).
Quat rotateFreeByAngleAxis(const Quat& q, const Vec3& L_W, const Vec3& inv_I, double h) {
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

bool sameBits(const Quat& a, const Quat& b) { return std::memcmp(a.coeffs().data(), b.coeffs().data(), 4 * sizeof(double)) == 0; }

TEST(RotateFree, WrittenOutPerAxisItIsEigensAngleAxisSplittingBitForBit) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_real_distribution<double> logu(-6, 2);
  int differ = 0, cases = 0;
  for (int k = 0; k < 200000; ++k) {
    const Quat q = Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
    // Grain-like scales: angular momentum 1e-12..1e-4 kg m^2/s, inverse inertia 1e4..1e10.
    const Vec3 L = std::pow(10.0, -12 + 8 * (0.5 + 0.5 * u(rng))) * Vec3(u(rng), u(rng), u(rng));
    Vec3 inv_I(std::pow(10.0, 7 + 3 * u(rng)), std::pow(10.0, 7 + 3 * u(rng)), std::pow(10.0, 7 + 3 * u(rng)));
    if (k % 7 == 0) inv_I.y() = inv_I.x();  // two equal moments (a tri-sphere's)
    const double h = std::pow(10.0, logu(rng)) * 1e-5;
    // Components exactly zero now and then: the turns they skip must be skipped alike.
    Vec3 Lz = L;
    if (k % 5 == 0) Lz[k % 3] = 0;
    ++cases;
    if (!sameBits(rotateFree(q, Lz, inv_I, h), rotateFreeByAngleAxis(q, Lz, inv_I, h))) ++differ;
  }
  EXPECT_EQ(differ, 0) << "of " << cases << " random steps";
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
