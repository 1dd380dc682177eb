// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Closed-form narrowphase overrides. Same contract as narrowphase.hpp; A is the first argument.
#include <cmath>

#include "contact/narrowphase.hpp"

namespace interlock::analytic {

/// Inline: the pair loop of a sphere bed calls these once per listed pair or grain and wall.
inline bool sphereSphere(double ra, const Vec3& ca, double rb, const Vec3& cb, Contact& c) {
  const Vec3 d = cb - ca;
  const double dist2 = d.squaredNorm(), rs = ra + rb;
  if (dist2 > rs * rs) return false;
  const double dist = std::sqrt(dist2);
  c.normal = dist > 0 ? Vec3(d / dist) : Vec3::UnitZ();  // concentric tie: +z (contract)
  c.depth_m = rs - dist;
  c.point_m = ca + c.normal * (ra - 0.5 * c.depth_m);
  return true;
}
/// Tri-sphere A (sub-spheres of radius ra at world centres xa[0..2]) against tri-sphere B (rb,
/// xb[0..2]): the nine sub-sphere pairs, each computed as sphere B_j against sphere A_i and then
/// flipped (the compound forwarding's arithmetic and order), pushed with sub_a = i, sub_b = j.
/// The centres are the caller's: the pair table places them per pair, the world's pair loop
/// once per grain and step, with the same expression, so both give the same bits.
inline void trisphereTrisphere(double ra, const Vec3* xa, double rb, const Vec3* xb, Manifold& out) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Contact c;
      if (!sphereSphere(rb, xb[j], ra, xa[i], c)) continue;
      c.normal = -c.normal;
      c.sub_a = i, c.sub_b = j, c.feature_b = 0;
      out.push(c);
    }
}
inline bool spherePlane(double r, const Vec3& c_W, const Pose& X_WP, Contact& c) {
  const Vec3 n = X_WP.orientation * Vec3::UnitZ();  // outward wall normal
  const double h = n.dot(c_W - X_WP.position_m);    // height of the centre above the wall
  if (h > r) return false;
  c.normal = -n;
  c.depth_m = r - h;
  c.point_m = c_W - n * (0.5 * (r + h));
  return true;
}
/// Closest point of triangle (a, b, c) to p; `feature` 0 interior, 1 edge, 2 vertex.
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                            int& feature);
bool sphereTriangle(double r, const Vec3& c_W, const Triangle& t, const Pose& X_WT, Contact& c);
bool spherePolyhedron(double r, const Vec3& c_W, const ConvexPolyhedron& P, const Pose& X_WP,
                      Contact& c);
bool polyhedronPlane(const ConvexPolyhedron& P, const Pose& X_WA, const Pose& X_WP, Contact& c);

/// Ellipsoid A against the plane wall B: exact. The deepest point is A's support point along the
/// inward wall normal; depth its depth below the wall (touching counts), normal -n (A -> B), point
/// at mid-depth above it.
bool ellipsoidPlane(const Ellipsoid& E, const Pose& X_WA, const Pose& X_WP, Contact& c);

/// Exact overlap decision of an ellipsoid and a triangle (touching counts): in the ellipsoid's
/// body frame scaled by its semi-axes the ellipsoid is the unit ball and the triangle another
/// triangle, so they overlap iff that triangle's closest point to the origin is within 1. The
/// decision only (no depth: the penetration depth is not affine-invariant).
bool ellipsoidTriangleOverlap(const Ellipsoid& E, const Pose& X_WA, const Triangle& T, const Pose& X_WT);

}  // namespace interlock::analytic
