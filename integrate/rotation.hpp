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

/// Advances orientation q (body -> world) for step h under constant world angular momentum L_W.
inline Quat rotateFree(const Quat& q, const Vec3& L_W, const Vec3& inv_I, double h) {
  if (inv_I.x() == inv_I.y() && inv_I.y() == inv_I.z()) {
    // Isotropic body (sphere): omega = L / I is constant, the flow is one exact rotation.
    const Vec3 w = L_W * inv_I.x();
    const double a = w.norm() * h;
    if (a == 0) return q;
    return (Quat(Eigen::AngleAxisd(a, w / w.norm())) * q).normalized();
  }
  Quat qq = q;
  Vec3 Lb = q.conjugate() * L_W;
  // Each sub-flow turns the body by phi about its axis k. Written out rather than through
  // Eigen::AngleAxisd, whose rotation matrix (a call, 30 flops and a 3 x 3 product, 4 % of a
  // tri-sphere wheel step) is needed here only for one axis; the values are Eigen's to the bit:
  //  - the quaternion is Eigen's (cos(phi/2), sin(phi/2) e_k), so the product is unchanged;
  //  - Eigen's matrix of the turn by -phi about e_k has (1 - c) + c on the diagonal at k, c at the
  //    other two, -s and s off it (s, c: sin and cos of -phi), and signed zeros elsewhere. A row
  //    times Lb then has at most two non-zero terms, and adding a signed zero to a non-zero value
  //    is exact, so each component below is the product Eigen forms. (Where a component is zero
  //    its sign may differ; a zero component turns nothing and only ever multiplies into zeros.)
  auto sub = [&](int k, double t) {
    const double phi = t * Lb[k] * inv_I[k];
    if (phi == 0) return;
    const double ha = 0.5 * phi;
    Quat dq;
    dq.w() = std::cos(ha);
    dq.vec() = std::sin(ha) * Vec3::Unit(k);
    qq = qq * dq;
    // Body components of the fixed world L, seen from the turned body: R(-phi, e_k) Lb.
    const double s = std::sin(-phi), c = std::cos(-phi);
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const double la = Lb[a], lb = Lb[b];
    Lb[k] = ((1 - c) + c) * Lb[k];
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
