// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Internal: a placed convex body (sphere, polyhedron or triangle) for the generic backends.
#include "contact/narrowphase.hpp"

namespace interlock::detail {

struct ConvexBody {
  ShapeKind kind;
  const void* shape;
  Mat3 R;  ///< body -> world rotation
  Vec3 p;  ///< body origin in world [m]
  ConvexBody(const ShapeRef& s, const Pose& X)
      : kind(s.kind), shape(s.ptr), R(X.orientation.toRotationMatrix()), p(X.position_m) {}
  /// Support point in world coordinates, relative to `origin`.
  Vec3 support(const Vec3& d_W, const Vec3& origin) const {
    const Vec3 d_B = R.transpose() * d_W;
    Vec3 x_B;
    switch (kind) {
      case ShapeKind::Sphere: x_B = static_cast<const Sphere*>(shape)->support(d_B); break;
      case ShapeKind::Polyhedron:
        x_B = static_cast<const ConvexPolyhedron*>(shape)->support(d_B);
        break;
      default: x_B = static_cast<const Triangle*>(shape)->support(d_B); break;
    }
    return R * x_B + (p - origin);
  }
  double boundingRadius() const { return ShapeRef(*this).boundingRadius(); }
  operator ShapeRef() const;
};

/// Generic convex query through one of the GJK-family backends (not Sat).
Status genericConvex(const ConvexBody& A, const ConvexBody& B, const NarrowphaseOptions& opt,
                     Contact& c, bool& hit);

/// The self-check of a backend's answer (n, d) for polytopes: true when d is contradicted, i.e.
/// differs from the projected overlap along n, or exceeds the overlap along a witness direction
/// (the centre line, last step's normal `prev_dir` if non-zero, a triangle's normal either way).
/// The depth is the minimum projected overlap over all directions, so any witness bounds it.
bool depthContradicted(const ConvexBody& A, const ConvexBody& B, const Contact& c, const Vec3& prev_dir);

/// Exact separating-axis query for polyhedra and triangles (Unsupported for spheres).
Status satConvex(const ConvexBody& A, const ConvexBody& B, Contact& c, bool& hit);

/// Contact point of two overlapping polytopes (polyhedra/triangles) given the A->B normal.
Vec3 polytopeContactPoint(const ConvexBody& A, const ConvexBody& B, const Vec3& n, double depth);

/// Overlap of the projections of A and B along unit n (A->B): h_A(n) + h_B(-n) [m]. The
/// penetration depth is the minimum of this over all directions; a backend's normal is a valid
/// minimum-translation direction iff its overlap equals the exact depth.
double projectedOverlap(const ConvexBody& A, const ConvexBody& B, const Vec3& n);

}  // namespace interlock::detail
