// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/analytic.hpp"

#include <cmath>

namespace interlock::analytic {

// Ericson, Real-Time Collision Detection (2005), 5.1.5, with the Voronoi feature recorded.
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                            int& feature) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return feature = 2, a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return feature = 2, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return feature = 1, Vec3(a + d1 / (d1 - d3) * ab);
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return feature = 2, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return feature = 1, Vec3(a + d2 / (d2 - d6) * ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return feature = 1, Vec3(b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b));
  const double den = 1.0 / (va + vb + vc);
  feature = 0;
  return a + ab * (vb * den) + ac * (vc * den);
}

bool sphereTriangle(double r, const Vec3& c_W, const Triangle& t, const Pose& X_WT, Contact& c) {
  const Vec3 p = X_WT.toBody(c_W);
  int feature = 0;
  const Vec3 q = closestPointOnTriangle(p, t.v[0], t.v[1], t.v[2], feature);
  const Vec3 d = q - p;
  const double dist2 = d.squaredNorm();
  if (dist2 > r * r) return false;
  const double dist = std::sqrt(dist2);
  Vec3 n_B;
  if (dist > 0) {
    n_B = d / dist;
  } else {
    // Centre on the triangle: push the triangle towards its back (front normal is +n).
    n_B = -t.normal();
  }
  c.normal = X_WT.orientation * n_B;
  c.depth_m = r - dist;
  c.point_m = c_W + c.normal * (r - 0.5 * c.depth_m);
  c.feature_b = feature;
  return true;
}

bool spherePolyhedron(double r, const Vec3& c_W, const ConvexPolyhedron& P, const Pose& X_WP,
                      Contact& c) {
  const Vec3 p = X_WP.toBody(c_W);
  const auto& N = P.faceNormals();
  const auto& off = P.faceOffsets();
  const auto& V = P.vertices();
  int fmax = 0;
  double smax = -1e300;
  for (int f = 0; f < P.numFaces(); ++f) {
    const double s = N[f].dot(p) - off[f];
    if (s > smax) smax = s, fmax = f;
  }
  if (smax > r) return false;  // a face plane separates: cheap early out
  Vec3 n_B;                     // A -> B normal in the polyhedron's frame
  double depth;
  if (smax <= 0) {
    // Centre inside: the nearest face plane is the exit; B moves along -n_f to separate.
    n_B = -N[fmax];
    depth = r - smax;
  } else {
    // Centre outside: exact closest point on the boundary, over the faces that face the centre.
    double best2 = 1e300;
    Vec3 q_best = Vec3::Zero();
    const auto& fs = P.faceStart();
    const auto& fi = P.faceIndex();
    for (int f = 0; f < P.numFaces(); ++f) {
      const double s = N[f].dot(p) - off[f];
      if (s <= 0) continue;
      const Vec3 y = p - s * N[f];
      bool in = true;
      const int n = fs[f + 1] - fs[f];
      for (int k = 0; k < n && in; ++k) {
        const Vec3& a = V[fi[fs[f] + k]];
        const Vec3& b = V[fi[fs[f] + (k + 1) % n]];
        if ((b - a).cross(y - a).dot(N[f]) < 0) in = false;
      }
      if (in) {
        if (s * s < best2) best2 = s * s, q_best = y;
        continue;
      }
      for (int k = 0; k < n; ++k) {
        const Vec3& a = V[fi[fs[f] + k]];
        const Vec3& b = V[fi[fs[f] + (k + 1) % n]];
        const Vec3 ab = b - a;
        const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        const Vec3 q = a + t * ab;
        const double d2 = (q - p).squaredNorm();
        if (d2 < best2) best2 = d2, q_best = q;
      }
    }
    if (best2 > r * r) return false;
    const double dist = std::sqrt(best2);
    n_B = (q_best - p) / dist;
    depth = r - dist;
  }
  c.normal = X_WP.orientation * n_B;
  c.depth_m = depth;
  c.point_m = c_W + c.normal * (r - 0.5 * depth);
  return true;
}

bool polyhedronPlane(const ConvexPolyhedron& P, const Pose& X_WA, const Pose& X_WP, Contact& c) {
  const Vec3 n = X_WP.orientation * Vec3::UnitZ();
  const Mat3 R = X_WA.orientation.toRotationMatrix();
  const double h0 = n.dot(X_WA.position_m - X_WP.position_m);
  if (h0 > P.boundingRadius()) return false;
  const Vec3 n_A = R.transpose() * n;
  double hmin = 1e300;
  Vec3 wsum = Vec3::Zero();
  double w = 0;
  Vec3 deepest = Vec3::Zero();
  for (const auto& v : P.vertices()) {
    const double h = h0 + n_A.dot(v);
    if (h < hmin) hmin = h, deepest = v;
    if (h < 0) wsum += -h * v, w += -h;
  }
  if (hmin > 0) return false;
  // Point: penetration-weighted centroid of the submerged vertices (a face resting on the wall
  // gets its centroid, so a resting cube feels no spurious torque), moved to mid-overlap.
  const Vec3 x_A = w > 0 ? Vec3(wsum / w) : deepest;
  Vec3 x_W = X_WA.toWorld(x_A);
  const double hx = n.dot(x_W - X_WP.position_m);
  c.normal = -n;
  c.depth_m = -hmin;
  c.point_m = x_W + n * (-0.5 * c.depth_m - hx);
  return true;
}

bool ellipsoidTriangleOverlap(const Ellipsoid& E, const Pose& X_WA, const Triangle& T, const Pose& X_WT) {
  Vec3 v[3];
  for (int k = 0; k < 3; ++k) v[k] = X_WA.toBody(X_WT.toWorld(T.v[k])).cwiseQuotient(E.semi_axes_m);
  int feature = 0;
  return closestPointOnTriangle(Vec3::Zero(), v[0], v[1], v[2], feature).squaredNorm() <= 1.0;
}

bool ellipsoidPlane(const Ellipsoid& E, const Pose& X_WA, const Pose& X_WP, Contact& c) {
  const Vec3 n = X_WP.orientation * Vec3::UnitZ();
  const double h0 = n.dot(X_WA.position_m - X_WP.position_m);
  if (h0 > E.boundingRadius()) return false;
  const Vec3 n_A = X_WA.orientation.conjugate() * n;
  const Vec3 deepest_A = E.support(-n_A);
  const double h = h0 + n_A.dot(deepest_A);
  if (h > 0) return false;
  c.normal = -n;
  c.depth_m = -h;
  c.point_m = X_WA.toWorld(deepest_A) + n * (0.5 * c.depth_m);
  return true;
}

}  // namespace interlock::analytic
