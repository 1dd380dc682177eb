// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Wall primitives. They take part in the pair table as the B side of grain-wall pairs.
#include <array>

#include "shapes/types.hpp"

namespace interlock {

/// Half-space wall. Body frame: the solid is z <= 0, the outward normal is +z.
struct Plane {};

/// One triangle of a wall mesh (body-frame vertices, counter-clockwise about its front normal).
/// In the narrowphase it is a thin two-sided convex body; one-sidedness is the mesh layer's job.
struct Triangle {
  std::array<Vec3, 3> v;
  Vec3 support(const Vec3& d) const {
    const double a = d.dot(v[0]), b = d.dot(v[1]), c = d.dot(v[2]);
    return a >= b ? (a >= c ? v[0] : v[2]) : (b >= c ? v[1] : v[2]);
  }
  Vec3 normal() const { return (v[1] - v[0]).cross(v[2] - v[0]).normalized(); }
  double boundingRadius() const {
    const Vec3 c = (v[0] + v[1] + v[2]) / 3.0;
    return std::max({(v[0] - c).norm(), (v[1] - c).norm(), (v[2] - c).norm()});
  }
};

}  // namespace interlock
