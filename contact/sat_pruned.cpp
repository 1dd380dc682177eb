// SPDX-License-Identifier: GPL-3.0-or-later
// Polyhedron-polyhedron contact by the separating-axis theorem: the production cell of the pair
// table (an analytic override of the generic GJK/EPA path, tested against it).
//
// Why: in a settled bed most listed polyhedron pairs are in contact and stay so, and each step
// libccd's EPA rebuilt a polytope for them (a heap allocation per vertex, edge and face): ~1.6 us
// of the ~2.6 us a contact cost (perf, quick polyhedral wheel bed, 2026-12-18).
//
// What: the exact SAT of sat.cpp -- the penetration depth is the minimum over the facet normals
// of the Minkowski difference A - B of the projected overlap h_A(n) + h_B(-n) -- done the way
// game engines do it for hulls (Gregorius, GDC 2013):
//  - Facets from faces: A's face normals, and B's reversed; overlap = face offset - the other
//    body's lowest vertex along it.
//  - Facets from edge pairs: only the pairs whose arcs on the Gauss map cross (A's edge between
//    its two face normals, B's between its two reversed) form a facet; for those the supporting
//    features are the two edges themselves, so the overlap along the axis is one dot product.
//  - Pruning, valid when the pair overlaps: with U the best face overlap and n* its axis, the
//    minimum, if it is an edge-edge facet, has points x_a on edge a and x_b on edge b with
//    |x_a - x_b| = depth <= U, x_a in A within U of B (so n*.x_a >= maxA(n*) - 2U) and x_b in B
//    within U of A (n*.x_b <= minB(n*) + 2U). Edges outside those slabs, and pairs whose
//    segments stay farther apart than U, are skipped: the minimum over the rest is the minimum.
//  - A contact is reported only with a certificate of overlap, a point inside both bodies within
//    1e-9 of the grain size (the contract's touching band): the contact point, or either body's
//    deepest vertex. Without one (a pair separated along an edge-edge axis can look like a
//    shallow contact to the pruned search; rare, counted as sat_fallbacks) every edge pair is
//    tested, which decides exactly.
// A separating axis, when found, is a certificate of separation and becomes next step's warm
// direction.
#include <cmath>
#include <limits>
#include <vector>

#include "contact/convex_body.hpp"

namespace interlock::detail {

namespace {
double minDot(const std::vector<Vec3>& v, const Vec3& n) {
  double m = n.dot(v[0]);
  for (size_t i = 1; i < v.size(); ++i) m = std::min(m, n.dot(v[i]));
  return m;
}

bool insideWithin(const std::vector<Vec3>& fn, const std::vector<double>& fd, const Vec3& x, double tol) {
  for (size_t f = 0; f < fn.size(); ++f)
    if (fn[f].dot(x) - fd[f] > tol) return false;
  return true;
}

// B's edge on the Gauss map of -B, placed in A's body frame: its face normals reversed.
struct PlacedEdge {
  Vec3 u, w, arc;
  double half;
  int edge;  // index into B's edgeGeom()
};
}  // namespace

Status satPolyhedra(const ConvexBody& A, const ConvexBody& B, Contact& c, bool& hit, Vec3* sep_W, const Vec3* guess_W) {
  hit = false;
  ++narrowphaseCounters().sat_queries;
  if (A.kind != ShapeKind::Polyhedron || B.kind != ShapeKind::Polyhedron) return Status::Unsupported;
  // Everything in A's body frame: A's data is used as stored, B's vertices and planes are placed
  // (R, t), and B's edges only where the pruning keeps them. Scratch per thread: this runs inside
  // the pair loop, and heap allocations were half of what EPA cost.
  const auto& SA = *static_cast<const ConvexPolyhedron*>(A.shape);
  const auto& SB = *static_cast<const ConvexPolyhedron*>(B.shape);
  const Mat3 RA_T = A.R.transpose();
  const Mat3 R = RA_T * B.R;
  const Vec3 t = RA_T * (B.p - A.p);
  if (!R.allFinite() || !t.allFinite()) return Status::NotFinite;
  const std::vector<Vec3>& vA = SA.vertices();
  const std::vector<Vec3>& nA = SA.faceNormals();
  const std::vector<double>& dA = SA.faceOffsets();
  const auto& eA = SA.edgeGeom();
  const auto& eB = SB.edgeGeom();
  thread_local std::vector<Vec3> vB, nB;
  thread_local std::vector<double> dB;
  vB.resize(SB.vertices().size());
  for (size_t i = 0; i < vB.size(); ++i) vB[i] = R * SB.vertices()[i] + t;
  nB.resize(SB.faceNormals().size());
  dB.resize(nB.size());
  for (size_t f = 0; f < nB.size(); ++f) nB[f] = R * SB.faceNormals()[f], dB[f] = SB.faceOffsets()[f] + nB[f].dot(t);

  double U = std::numeric_limits<double>::infinity();
  Vec3 best = Vec3::UnitZ();  // in A's frame, A -> B
  auto separated = [&](const Vec3& n_A) {
    if (sep_W) *sep_W = A.R * n_A;
    return Status::Ok;
  };
  // Face facets. A face can only improve on U if its lower bound d_f - n_f.b (any b in B, here
  // B's vertex deepest towards A) is below U: most faces face away and cost one dot product.
  // The faces best aligned with the guess direction go first, so U is small early.
  Vec3 d0 = t.normalized();  // A -> B: the centre line, or last step's direction when given
  if (guess_W && guess_W->squaredNorm() > 0) d0 = (RA_T * *guess_W).normalized();
  if (!d0.allFinite()) d0 = Vec3::UnitZ();
  auto argminDot = [](const std::vector<Vec3>& v, const Vec3& n) {
    int k = 0;
    double m = n.dot(v[0]);
    for (int i = 1; i < static_cast<int>(v.size()); ++i)
      if (const double h = n.dot(v[i]); h < m) m = h, k = i;
    return k;
  };
  const Vec3 bs = vB[argminDot(vB, d0)];   // B's vertex deepest towards A
  const Vec3 as = vA[argminDot(vA, -d0)];  // A's vertex deepest towards B
  int fa0 = 0, fb0 = 0;
  for (int f = 1; f < static_cast<int>(nA.size()); ++f)
    if (nA[f].dot(d0) > nA[fa0].dot(d0)) fa0 = f;
  for (int f = 1; f < static_cast<int>(nB.size()); ++f)
    if (nB[f].dot(d0) < nB[fb0].dot(d0)) fb0 = f;
  // Ties (the contract): the lowest face index of A, then of B, then edge pairs. Each axis has a
  // rank in that order; an equal overlap replaces the best only from a lower rank, so the order
  // in which the pruning visits the faces does not show in the answer.
  long best_rank = -1;
  const long nfa = static_cast<long>(nA.size()), nfb = static_cast<long>(nB.size());
  auto offer = [&](double ov, long rank, const Vec3& n) {
    if (ov < U || (ov == U && rank < best_rank)) U = ov, best = n, best_rank = rank;
  };
  auto faceA = [&](int f) {
    if (dA[f] - nA[f].dot(bs) > U) return false;  // (an equal bound may still tie at a lower rank)
    const double ov = dA[f] - minDot(vB, nA[f]);
    offer(ov, f, nA[f]);
    return ov < 0;
  };
  auto faceB = [&](int f) {  // A -> B along -n_B
    if (dB[f] - nB[f].dot(as) > U) return false;
    const double ov = dB[f] - minDot(vA, nB[f]);
    offer(ov, nfa + f, -nB[f]);
    return ov < 0;
  };
  if (faceA(fa0) || faceB(fb0)) return separated(best);
  for (int f = 0; f < static_cast<int>(nA.size()); ++f)
    if (f != fa0 && faceA(f)) return separated(best);
  for (int f = 0; f < static_cast<int>(nB.size()); ++f)
    if (f != fb0 && faceB(f)) return separated(best);
  thread_local std::vector<int> ca;
  thread_local std::vector<PlacedEdge> pb;
  // Edge-pair facets; prune: only those that can hold the minimum of an overlapping pair.
  // Returns true when a separating axis was found.
  auto edgePairs = [&](bool prune) -> bool {
    ca.clear(), pb.clear();
    const Vec3 ns = best;
    double amax = -1e300, bmin = 1e300;
    if (prune) {
      for (const auto& x : vA) amax = std::max(amax, ns.dot(x));
      for (const auto& x : vB) bmin = std::min(bmin, ns.dot(x));
    }
    const double U0 = U;
    for (int e = 0; e < static_cast<int>(eA.size()); ++e)
      if (!prune || ns.dot(eA[e].mid) + 0.5 * std::abs(ns.dot(eA[e].vec)) >= amax - 2 * U0) ca.push_back(e);
    const Vec3 ns_B = R.transpose() * ns;  // the slab test for B's edges in B's own frame
    const double ns_t = ns.dot(t);
    // Only the Gauss-map data of B's edges is placed here; midpoint and vector when a pair needs them.
    for (int e = 0; e < static_cast<int>(eB.size()); ++e) {
      const auto& g = eB[e];
      if (!prune || ns_B.dot(g.mid) + ns_t - 0.5 * std::abs(ns_B.dot(g.vec)) <= bmin + 2 * U0)
        pb.push_back({-(R * g.u), -(R * g.w), R * g.arc, g.half, e});
    }
    for (int a : ca) {
      const auto& ga = eA[a];
      for (const auto& gb : pb) {
        // Gauss-map arcs (u_a, w_a) and (u_b, w_b) (B's reversed) cross: a facet of A - B.
        const double cba = gb.u.dot(ga.arc), dba = gb.w.dot(ga.arc);
        if (cba * dba >= 0) continue;
        const double adc = ga.u.dot(gb.arc), bdc = ga.w.dot(gb.arc);
        if (adc * bdc >= 0 || cba * bdc <= 0) continue;
        const auto& gB = eB[gb.edge];
        const Vec3 mid_b = R * gB.mid + t;
        if (prune) {
          const double lim = ga.half + gb.half + U;
          if ((ga.mid - mid_b).squaredNorm() > lim * lim) continue;
        }
        const Vec3 vec_b = R * gB.vec;
        Vec3 n = ga.vec.cross(vec_b);
        const double l = n.norm();
        if (l <= 1e-12 * (2 * ga.half) * (2 * gb.half)) continue;  // parallel edges: no new facet
        n /= l;
        const Vec3& xa = vA[ga.v0];
        if (n.dot(xa) < 0) n = -n;  // outward from A (its origin, the centroid, is inside)
        const double ov = n.dot(xa - vB[gB.v0]);
        offer(ov, nfa + nfb + static_cast<long>(a) * static_cast<long>(eB.size()) + gb.edge, n);
        if (U < 0) return true;
      }
    }
    return false;
  };
  if (edgePairs(true)) return separated(best);

  // Certificate of overlap: a point inside both bodies, within the touching band.
  const double LA = SA.boundingRadius();
  const Vec3 p_A = polytopeContactPointOf(vA, vB, best, U, LA, Vec3::Zero());  // in A's frame
  const double tol = 1e-9 * std::max(LA, SB.boundingRadius());
  bool certified = insideWithin(nA, dA, p_A, tol) && insideWithin(nB, dB, p_A, tol);
  if (!certified) certified = insideWithin(nA, dA, vB[argminDot(vB, best)], tol);   // B's deepest vertex into A
  if (!certified) certified = insideWithin(nB, dB, vA[argminDot(vA, -best)], tol);  // A's deepest vertex into B
  if (!certified) {
    // Every edge pair: the exact decision (and the separating edge axis, if there is one).
    ++narrowphaseCounters().sat_fallbacks;
    if (edgePairs(false)) return separated(best);
  }
  hit = true;
  c.normal = A.R * best;
  c.depth_m = U;
  c.point_m = A.p + A.R * (certified ? p_A : polytopeContactPointOf(vA, vB, best, U, LA, Vec3::Zero()));
  return Status::Ok;
}

}  // namespace interlock::detail
