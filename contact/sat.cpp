// SPDX-License-Identifier: GPL-3.0-or-later
// Exact separating-axis reference for convex polytopes (polyhedra and triangles).
//
// The Minkowski difference of two convex polytopes is a polytope whose face normals are among
// the face normals of A and B and the cross products of an edge of A with an edge of B. The
// penetration depth (minimum translation distance) is therefore the minimum, over those axes
// taken in both senses, of the projected overlap h_A(n) + h_B(-n); the pair is separated iff some
// axis has negative overlap. This is exact up to rounding and costs O((F + E_A E_B) V).
#include <cmath>
#include <vector>

#include "contact/convex_body.hpp"

namespace interlock::detail {

namespace {
struct Polytope {
  std::vector<Vec3> v;                   // world, relative to the query origin
  std::vector<Vec3> faces;               // outward normals (a triangle contributes +-n)
  std::vector<Vec3> edges;               // edge directions
};

bool toPolytope(const ConvexBody& b, const Vec3& origin, Polytope& out) {
  if (b.kind == ShapeKind::Polyhedron) {
    const auto* P = static_cast<const ConvexPolyhedron*>(b.shape);
    for (const auto& x : P->vertices()) out.v.push_back(b.R * x + (b.p - origin));
    for (const auto& n : P->faceNormals()) out.faces.push_back(b.R * n);
    for (const auto& e : P->edges())
      out.edges.push_back(b.R * (P->vertices()[e[1]] - P->vertices()[e[0]]));
    return true;
  }
  if (b.kind == ShapeKind::Triangle) {
    const auto* t = static_cast<const Triangle*>(b.shape);
    for (const auto& x : t->v) out.v.push_back(b.R * x + (b.p - origin));
    const Vec3 n = (out.v[1] - out.v[0]).cross(out.v[2] - out.v[0]).normalized();
    out.faces.push_back(n);
    out.faces.push_back(-n);
    for (int k = 0; k < 3; ++k) out.edges.push_back(out.v[(k + 1) % 3] - out.v[k]);
    return true;
  }
  return false;
}

double hmax(const Polytope& P, const Vec3& n) {
  double m = -1e300;
  for (const auto& x : P.v) m = std::max(m, n.dot(x));
  return m;
}
double hmin(const Polytope& P, const Vec3& n) {
  double m = 1e300;
  for (const auto& x : P.v) m = std::min(m, n.dot(x));
  return m;
}
}  // namespace

double projectedOverlap(const ConvexBody& A, const ConvexBody& B, const Vec3& n) {
  const Vec3 o = A.p;
  return n.dot(A.support(n, o)) - n.dot(B.support(-n, o));
}

bool warmDirSeparates(const ConvexBody& A, const ConvexBody& B, const Vec3* warm, double* gap) {
  if (!warm || !(warm->squaredNorm() > 0)) return false;
  const double ov = projectedOverlap(A, B, warm->normalized());
  if (!(ov < 0)) return false;
  if (gap) *gap = -ov;
  return true;
}

Status satConvex(const ConvexBody& A, const ConvexBody& B, Contact& c, bool& hit) {
  hit = false;
  const Vec3 origin = A.p;
  Polytope PA, PB;
  if (!toPolytope(A, origin, PA) || !toPolytope(B, origin, PB)) return Status::Unsupported;
  double best = 1e300;
  Vec3 best_n = Vec3::UnitZ();
  auto test = [&](const Vec3& axis) {
    for (int s = 0; s < 2; ++s) {
      const Vec3 n = s ? Vec3(-axis) : axis;
      const double ov = hmax(PA, n) - hmin(PB, n);
      if (ov < best) best = ov, best_n = n;
    }
  };
  for (const auto& n : PA.faces) test(n);
  for (const auto& n : PB.faces) test(n);
  for (const auto& ea : PA.edges)
    for (const auto& eb : PB.edges) {
      Vec3 ax = ea.cross(eb);
      const double l = ax.norm();
      if (l <= 1e-12 * ea.norm() * eb.norm()) continue;  // parallel edges add no new axis
      test(ax / l);
    }
  if (!std::isfinite(best)) return Status::NotFinite;
  if (best < 0) return Status::Ok;
  hit = true;
  c.normal = best_n;
  c.depth_m = best;
  c.point_m = polytopeContactPoint(A, B, best_n, best);
  return Status::Ok;
}

}  // namespace interlock::detail
