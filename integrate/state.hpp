// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Particle state as structure-of-arrays. Hot arrays (touched every step by the integrator and
/// the force loop) are apart from the cold per-particle properties. Shapes and materials are
/// referred to by index into the World's tables.
///
/// Rotation is carried as the world-frame angular momentum L (not omega): free flight then
/// conserves L exactly and the splitting rotation scheme below is time-reversible for any
/// inertia tensor. omega = R diag(1/I) R^T L.
#include <vector>

#include "shapes/types.hpp"

namespace interlock {

struct ParticleState {
  // hot: 5 x 24 B vectors + 32 B quaternion + 8 B = 160 B per particle
  std::vector<Vec3> x;      ///< centre of mass, world [m]
  std::vector<Quat> q;      ///< body (principal) -> world
  std::vector<Vec3> v;      ///< velocity [m/s]
  std::vector<Vec3> L;      ///< angular momentum, world [kg m^2/s]
  std::vector<Vec3> f;      ///< force [N]
  std::vector<Vec3> tau;    ///< torque about the COM [N m]
  std::vector<double> inv_mass;
  std::vector<Vec3> inv_inertia;  ///< body principal moments, inverted [1/(kg m^2)]
  // cold
  std::vector<int> shape, material;
  std::vector<double> mass, bound_r, hertz_r, inertia_mean;
  std::vector<Vec3> inertia;          ///< body principal moments [kg m^2]
  std::vector<unsigned char> fixed;  ///< 1: held in place (inverse mass and inertia zero)

  size_t size() const { return x.size(); }
  Vec3 omega(size_t i) const {
    const Vec3& J = inv_inertia[i];
    if (J.x() == J.y() && J.y() == J.z()) return L[i] * J.x();  // isotropic: no rotation needed
    return omega(i, q[i].toRotationMatrix());
  }
  /// The same with R = q[i].toRotationMatrix() already found (the pair loop keeps it per polyhedron).
  Vec3 omega(size_t i, const Mat3& R) const {
    const Vec3& J = inv_inertia[i];
    if (J.x() == J.y() && J.y() == J.z()) return L[i] * J.x();
    return R * J.cwiseProduct(R.transpose() * L[i]);
  }
};

}  // namespace interlock
