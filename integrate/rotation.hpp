// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Free rigid-body rotation over one step by symmetric splitting of the kinetic energy
/// T = sum_k Lb_k^2 / (2 I_k) into rotations about the principal axes, in the order
/// x(h/2) y(h/2) z(h) y(h/2) x(h/2) (Dullweber, Leimkuhler & McLachlan 1997, J. Chem. Phys.
/// 107:5840). Each sub-flow is exact, so the map is symplectic and time-reversible, conserves |L|
/// exactly and energy to O(h^2) without drift -- what an asymmetric top needs.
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
  auto sub = [&](int k, double t) {
    const double phi = t * Lb[k] * inv_I[k];
    if (phi == 0) return;
    const Eigen::AngleAxisd rot(phi, Vec3::Unit(k));
    qq = qq * Quat(rot);
    Lb = rot.inverse() * Lb;  // body components of the fixed world L, seen from the turned body
  };
  sub(0, 0.5 * h);
  sub(1, 0.5 * h);
  sub(2, h);
  sub(1, 0.5 * h);
  sub(0, 0.5 * h);
  return qq.normalized();
}

}  // namespace interlock
