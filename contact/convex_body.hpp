// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Internal: a placed convex body (sphere, polyhedron, ellipsoid or triangle) for the generic
/// backends. Tri-spheres never get here: the pair table splits them into their spheres.
#include "contact/narrowphase.hpp"

namespace interlock::detail {

struct ConvexBody {
  ShapeKind kind;
  const void* shape;
  Mat3 R;  ///< body -> world rotation
  Vec3 p;  ///< body origin in world [m]
  ConvexBody(const ShapeRef& s, const Pose& X)
      : kind(s.kind), shape(s.ptr), R(X.orientation.toRotationMatrix()), p(X.position_m) {}
  /// With the rotation matrix known (R_known: X.orientation.toRotationMatrix() to the bit), or
  /// found from X when null.
  ConvexBody(const ShapeRef& s, const Pose& X, const Mat3* R_known)
      : kind(s.kind), shape(s.ptr), R(R_known ? *R_known : X.orientation.toRotationMatrix()), p(X.position_m) {}
  /// Support point in world coordinates, relative to `origin`.
  Vec3 support(const Vec3& d_W, const Vec3& origin) const {
    const Vec3 d_B = R.transpose() * d_W;
    Vec3 x_B;
    switch (kind) {
      case ShapeKind::Sphere: x_B = static_cast<const Sphere*>(shape)->support(d_B); break;
      case ShapeKind::Polyhedron:
        x_B = static_cast<const ConvexPolyhedron*>(shape)->support(d_B);
        break;
      case ShapeKind::Ellipsoid: x_B = static_cast<const Ellipsoid*>(shape)->support(d_B); break;
      case ShapeKind::Triangle: x_B = static_cast<const Triangle*>(shape)->support(d_B); break;
      case ShapeKind::TriSphere:
      case ShapeKind::Plane:
      case ShapeKind::Count: throw std::logic_error("ConvexBody: a tri-sphere or plane has no single support function here");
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

/// Exact SAT for two polyhedra with the edge pairs skipped that provably cannot hold the minimum
/// (sat_pruned.cpp): the same answer as satConvex at a fraction of the cost. Separated: hit is
/// false and *sep_W (if given) a separating axis, world, A -> B. guess_W (optional, e.g. last
/// step's normal) only orders the search: the answer does not depend on it beyond rounding ties.
/// coherent: first try the facet guess_W points at, accepted only when certified minimal (the
/// same answer, counted as sat_coherent); otherwise, and when false, the full search.
/// facet (optional, in/out): in, last step's facet as 1 + its rank in the search's tie order
/// (A's faces, then B's, then edge pairs a * |B's edges| + b), 0 for none; with coherent, tried
/// first, on the same terms as guess_W's facet (any value is safe: only a certified facet is
/// taken). Out: the reported contact's facet so coded, or 0 when none is reported.
Status satPolyhedra(const ConvexBody& A, const ConvexBody& B, Contact& c, bool& hit, Vec3* sep_W,
                    const Vec3* guess_W = nullptr, bool coherent = false, int* facet = nullptr);

/// Contact point of two overlapping polytopes (polyhedra/triangles) given the A->B normal.
Vec3 polytopeContactPoint(const ConvexBody& A, const ConvexBody& B, const Vec3& n, double depth);
/// The same from the two vertex sets in one frame, relative to `origin` (normal in that frame);
/// L is A's size for the tolerances. Returns origin + the point.
Vec3 polytopeContactPointOf(const std::vector<Vec3>& VA, const std::vector<Vec3>& VB, const Vec3& n, double depth,
                            double L, const Vec3& origin);
/// The same with each vertex's height along n already found: hVA[i] must be n.dot(VA[i]) and
/// hVB[i] n.dot(VB[i]), to the bit (the SAT cell has them from certifying its facet, and the
/// point is then the one the overload above returns).
Vec3 polytopeContactPointOf(const std::vector<Vec3>& VA, const double* hVA, const std::vector<Vec3>& VB,
                            const double* hVB, const Vec3& n, double depth, double L, const Vec3& origin);

/// The warm start's exact early out: last step's direction `warm` (A -> B, any length; null or
/// zero: none) proves the pair separated when the projections along it do not overlap. Then
/// *gap (if given) is the gap between them along it [m].
bool warmDirSeparates(const ConvexBody& A, const ConvexBody& B, const Vec3* warm, double* gap = nullptr);

/// Overlap of the projections of A and B along unit n (A->B): h_A(n) + h_B(-n) [m]. The
/// penetration depth is the minimum of this over all directions; a backend's normal is a valid
/// minimum-translation direction iff its overlap equals the exact depth.
double projectedOverlap(const ConvexBody& A, const ConvexBody& B, const Vec3& n);

/// The reference for pairs with a curved body (ellipsoids), where no exact SAT exists: the
/// minimum over unit n of projectedOverlap, found by sampling 600 directions (a Fibonacci sphere
/// and the centre line) and refining the best six by pattern search on the sphere down to 1e-12
/// rad. overlap > 0: the pair overlaps by that depth along n (A -> B); < 0: separated (a
/// separating direction was found, and the search stopped there).
/// Curved pairs (an ellipsoid with anything but a plane): libccd's EPA stops on a face of its
/// polytope approximation of the Minkowski difference, which against a polytope misses the depth
/// by up to ~90 % on a few pairs in a hundred (interlock scorecard). The answer c is refined to
/// the nearest local minimum of the projected overlap, by projected gradient descent on the sphere
/// from the best of EPA's normal, the centre line, prev_dir (if non-zero) and the polytopes' face
/// normals; the point is put at mid-depth from the deepest point of the strictly convex side. Returns false when one
/// of those directions separates the pair (then there is no contact, and c.normal is that
/// separating direction: a certificate).
bool refineCurvedContact(const ConvexBody& A, const ConvexBody& B, const Vec3& prev_dir, Contact& c);

/// A cheap certificate of separation: the first of the centre line, prev_dir (if non-zero) and
/// the polytopes' face normals along which the projected overlap is negative.
bool findSeparatingDirection(const ConvexBody& A, const ConvexBody& B, const Vec3& prev_dir, Vec3& n);

struct OverlapMinimum {
  double overlap;
  Vec3 n;
};
OverlapMinimum minimumProjectedOverlap(const ConvexBody& A, const ConvexBody& B);

}  // namespace interlock::detail
