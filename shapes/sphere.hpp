// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include "shapes/types.hpp"

namespace interlock {

/// Solid sphere centred on its body origin.
struct Sphere {
  double radius_m = 0;  ///< [m], > 0

  explicit Sphere(double r = 1e-3);
  /// Support point in the body frame: argmax_{x in shape} d.x (d need not be unit; d != 0).
  Vec3 support(const Vec3& d) const;
  double boundingRadius() const { return radius_m; }
  double volume() const;
  MassProperties massProperties(double density_kgm3) const;
};

}  // namespace interlock
