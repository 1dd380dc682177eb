// SPDX-License-Identifier: GPL-3.0-or-later
// Contact point of two overlapping polytopes, shared by every backend so that the contract's
// point does not depend on which algorithm found the normal.
//
// Why not the backend's own point: EPA returns some point of the overlap (for a face resting
// on a face, often a corner), which puts a spurious torque on a resting grain. Here the point is
// the centroid of the overlap of the two contact features seen along the normal: face-face gives
// the centroid of the clipped polygon, edge-edge the crossing, vertex-face the vertex; the point
// sits at mid-depth.
#include <algorithm>
#include <cmath>

#include "contact/convex_body.hpp"
#include "shapes/hull2d.hpp"

namespace interlock::detail {

namespace {
void worldVertices(const ConvexBody& b, const Vec3& origin, std::vector<Vec3>& out) {
  if (b.kind == ShapeKind::Polyhedron) {
    for (const auto& x : static_cast<const ConvexPolyhedron*>(b.shape)->vertices())
      out.push_back(b.R * x + (b.p - origin));
  } else {
    for (const auto& x : static_cast<const Triangle*>(b.shape)->v)
      out.push_back(b.R * x + (b.p - origin));
  }
}
}  // namespace

Vec3 polytopeContactPoint(const ConvexBody& A, const ConvexBody& B, const Vec3& n, double depth) {
  const Vec3 origin = A.p;
  thread_local std::vector<Vec3> VA, VB;  // no heap allocation per contact once warm
  VA.clear(), VB.clear();
  worldVertices(A, origin, VA);
  worldVertices(B, origin, VB);
  return polytopeContactPointOf(VA, VB, n, depth, A.boundingRadius(), origin);
}

Vec3 polytopeContactPointOf(const std::vector<Vec3>& VA, const std::vector<Vec3>& VB, const Vec3& n, double depth,
                            double L, const Vec3& origin) {
  // Each vertex's height along n, found once: the slab selects by the same values.
  thread_local std::vector<double> hVA, hVB;
  hVA.resize(VA.size()), hVB.resize(VB.size());
  for (size_t i = 0; i < VA.size(); ++i) hVA[i] = n.dot(VA[i]);
  for (size_t i = 0; i < VB.size(); ++i) hVB[i] = n.dot(VB[i]);
  return polytopeContactPointOf(VA, hVA.data(), VB, hVB.data(), n, depth, L, origin);
}

Vec3 polytopeContactPointOf(const std::vector<Vec3>& VA, const double* hVA, const std::vector<Vec3>& VB,
                            const double* hVB, const Vec3& n, double depth, double L, const Vec3& origin) {
  using geom2::Vec2;
  double hA = -1e300, hB = 1e300;
  for (size_t i = 0; i < VA.size(); ++i) hA = std::max(hA, hVA[i]);
  for (size_t i = 0; i < VB.size(); ++i) hB = std::min(hB, hVB[i]);
  const double tol = 1e-9 * L + 1e-6 * std::max(depth, 0.0);
  const Vec3 e1 = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  const Vec3 e2 = n.cross(e1);
  // Feature of each body inside the overlap slab hB <= n.x <= hA, projected on the plane.
  // Per-thread buffers: this runs for every contact in the pair loop, where allocations cost
  // more than the geometry.
  thread_local std::vector<Vec2> qA, qB, FA, FB, clipped, clip_scratch;
  thread_local std::vector<int> hull_idx, hull_scratch;
  auto slab = [&](const std::vector<Vec3>& V, const double* hV, bool isA, std::vector<Vec2>& q) {
    q.clear();
    for (size_t i = 0; i < V.size(); ++i) {
      const double h = hV[i];
      if (isA ? h >= hB - tol : h <= hA + tol) q.emplace_back(e1.dot(V[i]), e2.dot(V[i]));
    }
  };
  auto hullOf = [&](const std::vector<Vec2>& q, std::vector<Vec2>& hull) {
    hull.clear();
    geom2::convexHull(q, 1e-12 * L * L, hull_idx, hull_scratch);
    for (int i : hull_idx) hull.push_back(q[i]);
    if (hull.empty() && !q.empty()) hull.push_back(q[0]);
  };
  slab(VA, hVA, true, qA);
  slab(VB, hVB, false, qB);
  // A feature's hull is one point exactly when its slab holds one point (the hull of two or more
  // keeps two at least), so a vertex against anything needs no hull: the most common contact.
  Vec2 c2;
  if (qA.size() == 1) {
    c2 = qA[0];
  } else if (qB.size() == 1) {
    c2 = qB[0];
  } else {
    hullOf(qA, FA);
    hullOf(qB, FB);
    if (FA.size() == 2 && FB.size() == 2) {
      // Edge-edge: crossing point of the two projected edges (parallel: middle of the four).
      const Vec2 p = FA[0], r = FA[1] - FA[0], q = FB[0], s = FB[1] - FB[0];
      const double den = r.x() * s.y() - r.y() * s.x();
      if (std::abs(den) > 1e-12 * r.norm() * s.norm()) {
        const double t = ((q - p).x() * s.y() - (q - p).y() * s.x()) / den;
        c2 = p + std::clamp(t, 0.0, 1.0) * r;
      } else {
        c2 = 0.25 * (FA[0] + FA[1] + FB[0] + FB[1]);
      }
    } else {
      if (FB.size() >= 3)
        geom2::clipConvex(FA, FB, clipped, clip_scratch);
      else
        geom2::clipConvex(FB, FA, clipped, clip_scratch);
      if (!clipped.empty())
        c2 = geom2::centroid(clipped);
      else
        c2 = 0.5 * (geom2::centroid(FA) + geom2::centroid(FB));
    }
  }
  return origin + e1 * c2.x() + e2 * c2.y() + n * (0.5 * (hA + hB));
}

}  // namespace interlock::detail
