// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Exact volume and moments of a union of equal spheres whose centres lie in the plane z = 0.
///
/// Why: a tri-sphere's packing density is only as right as its solid volume, and three
/// overlapping spheres share lens and triple regions that a naive 3*(4/3)pi r^3 double-counts.
/// Method: slice normal to the plane of centres. Each slice is a union of equal discs whose area
/// and first/second moments are closed forms (inclusion-exclusion of discs, circular segments and
/// a curvilinear triangle). The remaining 1-D integral over z has integrands that are analytic
/// between the heights where lenses/triple regions appear, with square-root behaviour only at
/// those break points, so double-exponential (tanh-sinh) quadrature on each piece reaches
/// machine precision (verified against closed-form lens volumes and Monte Carlo in the tests).
#include <Eigen/Core>
#include <vector>

#include "shapes/types.hpp"

namespace interlock::detail {

using Vec2 = Eigen::Vector2d;

/// Area and first/second moments of a planar region about the origin [m^2, m^3, m^4].
struct Moments2 {
  double A = 0, Sx = 0, Sy = 0, Sxx = 0, Syy = 0, Sxy = 0;
  Moments2& operator+=(const Moments2& o);
  Moments2& operator-=(const Moments2& o);
};

Moments2 discMoments(const Vec2& c, double rho);
/// Circular segment {x : (x-c).u >= h, |x-c| <= rho}, u a unit vector, |h| < rho.
Moments2 segmentMoments(const Vec2& c, double rho, const Vec2& u, double h);
/// Simple polygon, vertices counter-clockwise.
Moments2 polygonMoments(const std::vector<Vec2>& ccw);
/// Intersection of two discs of radius rho (zero if disjoint).
Moments2 lensMoments(const Vec2& c1, const Vec2& c2, double rho);
/// Union of 1, 2 or 3 equal discs; three centres must form an equilateral triangle.
Moments2 equalDiscUnionMoments(const std::vector<Vec2>& centres, double rho);

/// Volume [m^3], first moment [m^4] and second moment tensor integral(x x^T) dV [m^5].
struct UnionMoments3 {
  double volume = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
};
/// Union of equal spheres of radius r centred at (c.x, c.y, 0); 1-2 spheres, or 3 equilateral.
UnionMoments3 coplanarEqualSphereUnion(const std::vector<Vec2>& centres, double r);

}  // namespace interlock::detail
