// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Free rigid-body rotation over one step by symmetric splitting of the kinetic energy
/// T = sum_k Lb_k^2 / (2 I_k) into rotations about the principal axes, in the order
/// x(h/2) y(h/2) z(h) y(h/2) x(h/2) (Dullweber, Leimkuhler & McLachlan 1997, J. Chem. Phys.
/// 107:5840). Each sub-flow is exact, so the map is symplectic and time-reversible, conserves |L|
/// exactly and energy to O(h^2) without drift -- what an asymmetric top needs.
#include <cmath>

#include "shapes/types.hpp"

namespace interlock {

/// sin and cos of one angle.
struct SinCos {
  double s, c;
};

/// sin x and cos x, by their Taylor polynomials where |x| <= 1/16 rad, by libm beyond.
///
/// Why not libm everywhere: the rotation's ten sin/cos a grain-step were 12.7 % of a paper-scale
/// step (docs/engine.md), each an out-of-line call the compiler cannot vectorise; and glibc picks
/// its sin/cos code by CPU (`__sin_fma` where the CPU has FMA), whose bits differ for
/// |x| >~ 1e-3, so one binary could turn grains differently on different x86-64 CPUs. A DEM
/// step turns a grain by far less than 1/16 rad, so in a stable run every angle takes the
/// polynomial: plain double adds and multiplies, inlined, the same bits on any x86-64 CPU.
///
/// Accuracy for |x| <= 1/16: the first omitted terms are x^11/11! (sin, relative to sin x:
/// <= x^10/11! = 2.3e-20) and x^10/10! (cos: 2.5e-19), far below half an ulp (1.1e-16). Each
/// result is the exact leading term (x or 1) plus a correction of relative size <= x^2/2 = 2e-3,
/// whose own rounding is that much smaller, so the one rounding that matters is the final add:
/// within one ulp of the true value (tests/unit/integrate/test_rotation.cpp measures it against
/// long double).
inline SinCos sinCosSmall(double x) {
  constexpr double kPolyMax = 0.0625;  // rad
  if (!(std::abs(x) <= kPolyMax)) return {std::sin(x), std::cos(x)};  // NaN goes here too
  const double x2 = x * x;
  const double s = x + x * x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 * (1.0 / 362880))));
  const double c = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320))));
  return {s, c};
}

/// Advances orientation q (body -> world) for step h under constant world angular momentum L_W.
inline Quat rotateFree(const Quat& q, const Vec3& L_W, const Vec3& inv_I, double h) {
  if (inv_I.x() == inv_I.y() && inv_I.y() == inv_I.z()) {
    // Isotropic body (sphere): omega = L / I is constant, the flow is one exact rotation, the
    // quaternion (cos(a/2), sin(a/2) w/|w|) that Eigen's AngleAxis would give.
    const Vec3 w = L_W * inv_I.x();
    const double wn = w.norm();  // rad/s
    const double a = wn * h;     // rad
    if (a == 0) return q;
    const SinCos half = sinCosSmall(0.5 * a);
    Quat dq;
    dq.w() = half.c;
    dq.vec() = half.s * (w / wn);
    return (dq * q).normalized();
  }
  Quat qq = q;
  Vec3 Lb = q.conjugate() * L_W;
  // Each sub-flow turns the body by phi about its principal axis k, written out rather than
  // through Eigen::AngleAxisd (a call, 30 flops and a 3 x 3 product, of which one axis is needed):
  //  - the turn's quaternion is dq = (cos(phi/2), sin(phi/2) e_k), and qq dq written out is
  //    (w c - s v_k, w s e_k + c v + s v x e_k): with a = k+1, b = k+2 (mod 3),
  //    (v x e_k) has v_b at a, -v_a at b and 0 at k;
  //  - the fixed world L seen from the turned body is R(-phi, e_k) Lb, with sin(-phi) and
  //    cos(-phi) evaluated at -phi, as libm's were. (From the half angle's by the double-angle
  //    formulas, 2 s c and 1 - 2 s^2, they would save one evaluation, but 2 s c is another double
  //    than sin(phi) in ~30 % of angles: bits moved in longer runs. Evaluated directly, they are
  //    glibc's own bits for every angle below 1e-3 rad sampled; docs/engine.md.)
  auto sub = [&](int k, double t) {
    const double phi = t * Lb[k] * inv_I[k];  // rad
    if (phi == 0) return;
    const SinCos half = sinCosSmall(0.5 * phi);
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const double w = qq.w(), vk = qq.vec()[k], va = qq.vec()[a], vb = qq.vec()[b];
    qq.w() = w * half.c - half.s * vk;
    qq.vec()[k] = half.c * vk + w * half.s;
    qq.vec()[a] = half.c * va + half.s * vb;
    qq.vec()[b] = half.c * vb - half.s * va;
    const SinCos turn = sinCosSmall(-phi);
    const double s = turn.s, c = turn.c;
    const double la = Lb[a], lb = Lb[b];
    Lb[a] = c * la - s * lb;
    Lb[b] = s * la + c * lb;
  };
  sub(0, 0.5 * h);
  sub(1, 0.5 * h);
  sub(2, h);
  sub(1, 0.5 * h);
  sub(0, 0.5 * h);
  return qq.normalized();
}

}  // namespace interlock
