// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include "shapes/types.hpp"

namespace interlock {

/// Solid ellipsoid centred on its body origin with semi-axes a, b, c along the body x, y, z axes
/// (x^2/a^2 + y^2/b^2 + z^2/c^2 <= 1). The body axes are principal, so its inertia is diagonal.
/// A smooth convex grain: elongated and flattened like real sand, but still round, so it rolls
/// less than a sphere and cannot interlock like an angular grain.
struct Ellipsoid {
  Vec3 semi_axes_m = Vec3::Constant(1e-3);  ///< (a, b, c) [m], each > 0

  explicit Ellipsoid(const Vec3& semi_axes_m = Vec3::Constant(1e-3));
  /// The ellipsoid of volume-equivalent diameter d_eq [m] with axis ratios b/a = elongation and
  /// c/b = flatness (Zingg's ratios, each in (0, 1]; 1, 1 is the sphere).
  static Ellipsoid fromEquivalentDiameter(double d_eq_m, double elongation, double flatness);
  /// Support point in the body frame: argmax_{x in shape} d.x = A^2 d / |A d|, A = diag(a, b, c).
  Vec3 support(const Vec3& d) const;
  double boundingRadius() const { return semi_axes_m.maxCoeff(); }
  double volume() const;
  /// Radius of the sphere of the same volume, (abc)^(1/3) [m]: the Hertz radius (as for polyhedra).
  double volumeEquivalentRadius() const;
  bool contains(const Vec3& p_B) const;
  /// Where the line p_B + t u_B (u_B unit) leaves the ellipsoid: the largest t, or false if the
  /// line misses it.
  bool lineExit(const Vec3& p_B, const Vec3& u_B, double& t_exit) const;
  MassProperties massProperties(double density_kgm3) const;
};

}  // namespace interlock
