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
//
// Coherence (Blaze-DEM keeps the face that decided a pair last step; here made exact): a contact
// held from last step most often keeps its minimum facet, so when the caller passes last step's
// normal, the facet it points at (a face of A or of B, or one crossing edge pair) is tried first
// and accepted only with a certificate that it is the minimum: the depth D of the Minkowski
// difference M = A - B is min over all directions n of h_M(n), so D <= U, the facet's overlap;
// and D >= U if the ball of radius U about the origin lies in M, which holds when it lies in the
// pyramid spanned by points of M -- the facet's base polygon (A's face minus B's deepest vertex,
// and so on) and M's extreme point on the far side. Each lateral plane of that pyramid keeping
// the origin more than U inside is a few cross products. The certified facet's overlap, normal
// and contact point are computed by the same expressions as in the full search, so the answer is
// the full search's to the bit unless another facet ties with it within rounding (the margin
// below excludes every facet more than ~1e-9 of the grain size away in overlap; a tie closer
// than that needs two facet normals within ~1e-9 rad). Uncertified: the full search, unchanged.
// Before last step's normal is matched to a facet, the facet itself is tried by its index when
// the caller keeps one (`facet`: its rank in the search's tie order, handed back with every
// contact). That skips the face alignment and, for edge contacts, the walk over the support
// vertices' edges: in the quick polyhedral wheel bed 98.9 % of the cell's queries were answered
// by the kept index (2026-12-22). On the same terms: certified, or passed over.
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

// The ball of radius r about the origin lies inside conv(base, z): base is a convex polygon (in
// cyclic order) on a plane at distance r from the origin, z is on the origin's side beyond it.
// Every lateral plane (z and one base edge) must keep the origin more than r + eps inside.
bool pyramidHoldsBall(const Vec3* base, int k, const Vec3& z, const Vec3& n, double r, double eps) {
  if (!(n.dot(z) < 0)) return false;  // z beyond the origin, seen from the base (M holds the origin)
  Vec3 c = Vec3::Zero();
  for (int i = 0; i < k; ++i) c += base[i];
  c /= k;
  const Vec3 cz = c - z;
  for (int i = 0; i < k; ++i) {
    Vec3 m = (base[i] - z).cross(base[(i + 1) % k] - z);
    const double l = m.norm();
    const double s = m.dot(cz);  // the base's centroid is inside: fixes the outward sense
    if (!(std::abs(s) > 1e-12 * l * cz.norm())) return false;  // a degenerate side
    if (s > 0) m = -m;
    if (!(m.dot(z) > (r + eps) * l)) return false;
  }
  return true;
}

// B's edge on the Gauss map of -B, placed in A's body frame: its face normals reversed.
struct PlacedEdge {
  Vec3 u, w, arc;
  double half;
  int edge;  // index into B's edgeGeom()
};
}  // namespace

Status satPolyhedra(const ConvexBody& A, const ConvexBody& B, Contact& c, bool& hit, Vec3* sep_W, const Vec3* guess_W,
                    bool coherent, int* facet) {
  hit = false;
  const int hint = facet ? *facet : 0;
  if (facet) *facet = 0;  // set again below when a contact is reported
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
  const double LA = SA.boundingRadius();
  const double tol = 1e-9 * std::max(LA, SB.boundingRadius());

  double U = std::numeric_limits<double>::infinity();
  Vec3 best = Vec3::UnitZ();  // in A's frame, A -> B
  auto separated = [&](const Vec3& n_A) {
    if (sep_W) *sep_W = A.R * n_A;
    return Status::Ok;
  };
  // The reported facet's rank in the full search's tie order (A's faces, B's faces, edge pairs),
  // handed back as next step's hint.
  long best_rank = -1;
  auto report = [&](const Vec3& p_A) {
    hit = true;
    if (facet) *facet = static_cast<int>(best_rank + 1);
    c.normal = A.R * best;
    c.depth_m = U;
    c.point_m = A.p + A.R * p_A;
    return Status::Ok;
  };
  // A -> B: the centre line, or last step's direction when given. Found after the hinted facet
  // is tried (below), which does not need it: two normalisations a pair, for nothing in the
  // 98.9 % of queries the hint answers.
  Vec3 d0;
  const bool guessed = guess_W && guess_W->squaredNorm() > 0;
  auto argminDot = [](const std::vector<Vec3>& v, const Vec3& n) {
    int k = 0;
    double m = n.dot(v[0]);
    for (int i = 1; i < static_cast<int>(v.size()); ++i)
      if (const double h = n.dot(v[i]); h < m) m = h, k = i;
    return k;
  };
  // The facets' overlaps, one expression each for the full search and the coherent path (the
  // same bits either way).
  auto placeFaceB = [&](int f, Vec3& n, double& d) {
    n = R * SB.faceNormals()[f];
    d = SB.faceOffsets()[f] + n.dot(t);
  };
  auto placeEdgeB = [&](int e) {
    const auto& g = eB[e];
    return PlacedEdge{-(R * g.u), -(R * g.w), R * g.arc, g.half, e};
  };
  // Gauss-map arcs (u_a, w_a) and (u_b, w_b) (B's reversed) cross: a facet of A - B. In two
  // halves: B's ends on either side of A's great circle (which needs no B arc normal), then A's
  // ends on either side of B's, on the same side as the crossing.
  auto bStraddlesA = [](const ConvexPolyhedron::EdgeGeom& ga, const PlacedEdge& gb, double& cba) {
    cba = gb.u.dot(ga.arc);
    return !(cba * gb.w.dot(ga.arc) >= 0);
  };
  auto aStraddlesB = [](const ConvexPolyhedron::EdgeGeom& ga, const PlacedEdge& gb, double cba) {
    const double adc = ga.u.dot(gb.arc), bdc = ga.w.dot(gb.arc);
    return !(adc * bdc >= 0 || cba * bdc <= 0);
  };
  auto arcsCross = [&](const ConvexPolyhedron::EdgeGeom& ga, const PlacedEdge& gb) {
    double cba;
    return bStraddlesA(ga, gb, cba) && aStraddlesB(ga, gb, cba);
  };
  // The edge pair's axis (outward from A) and overlap; false for parallel edges (no new facet).
  auto edgeFacet = [&](const ConvexPolyhedron::EdgeGeom& ga, const PlacedEdge& gb, Vec3& n, double& ov) {
    const auto& gB = eB[gb.edge];
    const Vec3 vec_b = R * gB.vec;
    n = ga.vec.cross(vec_b);
    const double l = n.norm();
    if (l <= 1e-12 * (2 * ga.half) * (2 * gb.half)) return false;
    n /= l;
    const Vec3& xa = vA[ga.v0];
    if (n.dot(xa) < 0) n = -n;  // outward from A (its origin, the centroid, is inside)
    ov = n.dot(xa - vB[gB.v0]);
    return true;
  };

  // Coherent path (see the top of the file): a facet certified minimal, or nothing. Each try
  // builds the facet's base polygon (points of M = A - B), computes its overlap and normal by the
  // full search's own expressions, and certifies: U, best and best_rank are set only on success.
  const long nfa_c = static_cast<long>(nA.size()), nfb_c = static_cast<long>(SB.faceNormals().size());
  const long neb_c = static_cast<long>(eB.size());
  thread_local std::vector<Vec3> base;
  // Every vertex's height along the facet's axis n: hgtA[i] = n.dot(vA[i]), hgtB[i] = n.dot(vB[i]).
  // Found once per facet tried, for its overlap, its certificate and (certified) its contact
  // point, which each found them anew before (60 dot products a face contact, now 24). The
  // extremes below are argminDot's to the index: argminDot(v, -n) compares (-n).dot(v[i]),
  // which is -(n.dot(v[i])) exactly (negation commutes with IEEE products and sums; only the
  // sign of a zero can differ, which no comparison sees).
  thread_local std::vector<double> hgtA, hgtB;
  hgtA.resize(vA.size()), hgtB.resize(vB.size());
  auto heights = [&](const Vec3& n) {
    for (size_t i = 0; i < vA.size(); ++i) hgtA[i] = n.dot(vA[i]);
    for (size_t i = 0; i < vB.size(); ++i) hgtB[i] = n.dot(vB[i]);
  };
  auto least = [](const std::vector<double>& h) {  // argminDot(v, n)
    int k = 0;
    double m = h[0];
    for (int i = 1; i < static_cast<int>(h.size()); ++i)
      if (h[i] < m) m = h[i], k = i;
    return k;
  };
  auto greatest = [](const std::vector<double>& h) {  // argminDot(v, -n)
    int k = 0;
    double m = -h[0];
    for (int i = 1; i < static_cast<int>(h.size()); ++i)
      if (-h[i] < m) m = -h[i], k = i;
    return k;
  };
  // With heights(n) found for this n.
  auto certify = [&](const Vec3& n, double ov, long rank) {
    if (!(ov > tol)) return false;  // touching or separated: the full search decides
    const Vec3 z = vA[least(hgtA)] - vB[greatest(hgtB)];  // M's extreme along -n
    if (!pyramidHoldsBall(base.data(), static_cast<int>(base.size()), z, n, ov, tol)) return false;
    U = ov, best = n, best_rank = rank;
    return true;
  };
  // A's face fa: base = that face - B's deepest vertex. ov: the face's overlap, which bounds
  // the depth from above (so ov <= tol means no contact to certify).
  auto tryFaceA = [&](int fa, double& ov) {
    const Vec3& n = nA[fa];
    heights(n);
    const int kb = least(hgtB);  // the minimum is minDot's to the bit: the same dots
    ov = dA[fa] - hgtB[kb];
    const Vec3 b = vB[kb];
    base.clear();
    for (int k = SA.faceStart()[fa]; k < SA.faceStart()[fa + 1]; ++k) base.push_back(vA[SA.faceIndex()[k]] - b);
    return certify(n, ov, fa);
  };
  // B's face fb: base = A's deepest vertex - that face; the axis A -> B is -n_B.
  auto tryFaceB = [&](int fb, double& ov) {
    Vec3 nb;
    double db;
    placeFaceB(fb, nb, db);
    const Vec3 n = -nb;
    heights(n);
    const int ka = greatest(hgtA);  // argminDot(vA, nb): nb.dot(vA[i]) is -hgtA[i]
    ov = db + hgtA[ka];             // db - nb.dot(vA[ka])
    const Vec3 a = vA[ka];
    base.clear();
    for (int k = SB.faceStart()[fb]; k < SB.faceStart()[fb + 1]; ++k) base.push_back(a - vB[SB.faceIndex()[k]]);
    return certify(n, ov, nfa_c + fb);
  };
  // A's edge ea and B's edge eb, given their facet axis n and overlap ov: base = the
  // parallelogram of their differences, in cyclic order.
  auto certifyEdgePair = [&](int ea, int eb, const Vec3& n, double ov) {
    const auto& EA = SA.edges();
    const auto& EB = SB.edges();
    const Vec3 &a0 = vA[EA[ea][0]], &a1 = vA[EA[ea][1]], &b0 = vB[EB[eb][0]], &b1 = vB[EB[eb][1]];
    base.clear();
    base.push_back(a0 - b0), base.push_back(a1 - b0), base.push_back(a1 - b1), base.push_back(a0 - b1);
    heights(n);
    return certify(n, ov, nfa_c + nfb_c + static_cast<long>(ea) * neb_c + eb);
  };

  // Last step's facet by its rank (the caller's hint), tried before any search: in a settled
  // bed most held contacts keep their minimum facet. The hint is only a guess (any value is
  // safe: out of range, or no longer a facet, it is passed over), so a certified answer is the
  // one the search below or the full search would give.
  auto hintedFacet = [&]() -> bool {
    const long h = static_cast<long>(hint) - 1;
    if (h < 0) return false;
    double ov;
    if (h < nfa_c) return tryFaceA(static_cast<int>(h), ov);
    if (h < nfa_c + nfb_c) return tryFaceB(static_cast<int>(h - nfa_c), ov);
    const long e = h - nfa_c - nfb_c;
    const long ea = e / neb_c, eb = e % neb_c;
    if (ea >= static_cast<long>(eA.size())) return false;
    const auto& ga = eA[ea];
    const PlacedEdge gb = placeEdgeB(static_cast<int>(eb));
    Vec3 n;
    if (!arcsCross(ga, gb) || !edgeFacet(ga, gb, n, ov)) return false;  // no longer a facet of M
    return certifyEdgePair(static_cast<int>(ea), static_cast<int>(eb), n, ov);
  };

  // Last step's normal d0: the face it points at, else an edge pair near it.
  auto coherentFacet = [&]() -> bool {
    int fa = 0, fb = 0;
    double align_a = nA[0].dot(d0);
    for (int f = 1; f < static_cast<int>(nA.size()); ++f)
      if (const double x = nA[f].dot(d0); x > align_a) align_a = x, fa = f;
    const Vec3 d0_B = R.transpose() * d0;  // B's faces are compared in B's own frame
    const auto& nB0 = SB.faceNormals();
    double align_b = -nB0[0].dot(d0_B);
    for (int f = 1; f < static_cast<int>(nB0.size()); ++f)
      if (const double x = -nB0[f].dot(d0_B); x > align_b) align_b = x, fb = f;
    // Last step's normal, if a face's, is that face's normal turned by one step's rotation
    // (~1e-4 rad in the wheel bed, where a step is 2e-5 s); closer than 2e-3 rad it is tried as a
    // face. A looser bound (0.014 rad) offered edge contacts near a face as faces, and 45 % of the
    // face offers failed before the edge pair was tried.
    constexpr double kAligned = 1 - 2e-6;  // cos of 2e-3 rad
    double ov;
    if (align_a >= align_b && align_a > kAligned) {
      if (tryFaceA(fa, ov)) return true;
      if (!(ov > tol)) return false;  // the depth is at most this face's overlap: no contact to certify
    } else if (align_b > kAligned) {
      if (tryFaceB(fb, ov)) return true;
      if (!(ov > tol)) return false;
    }
    // An edge pair at A's support vertex along d0 and B's along -d0: last step's, or (after a
    // face failed) the edge pair whose axis lies near that face's normal, as when an edge rests
    // on a face.
    const int ia = argminDot(vA, -d0), ib = argminDot(vB, d0);
    if (!(d0.dot(vA[ia]) - d0.dot(vB[ib]) > tol)) return false;  // overlap along d0 bounds the depth
    // B's edges at ib, their Gauss-map ends placed; the arc normal only when a pair needs it
    // (the same products as placeEdgeB, so the same crossing decisions as the full search).
    struct Inc {
      PlacedEdge g;
      bool arc_placed;
    };
    thread_local std::vector<Inc> inc;
    inc.clear();
    for (int k = SB.vertexEdgeStart()[ib]; k < SB.vertexEdgeStart()[ib + 1]; ++k) {
      const int e = SB.vertexEdges()[k];
      const auto& g = eB[e];
      inc.push_back({PlacedEdge{-(R * g.u), -(R * g.w), Vec3::Zero(), g.half, e}, false});
    }
    double al = -2, ove = 0;
    Vec3 n;
    int ba = -1, bb = -1;
    for (int k = SA.vertexEdgeStart()[ia]; k < SA.vertexEdgeStart()[ia + 1]; ++k) {
      const int e = SA.vertexEdges()[k];
      const auto& ga = eA[e];
      for (auto& ib_e : inc) {
        PlacedEdge& gb = ib_e.g;
        double cba;
        if (!bStraddlesA(ga, gb, cba)) continue;
        if (!ib_e.arc_placed) gb.arc = R * eB[gb.edge].arc, ib_e.arc_placed = true;
        Vec3 ne;
        double oe;
        if (!aStraddlesB(ga, gb, cba) || !edgeFacet(ga, gb, ne, oe)) continue;
        if (ne.dot(d0) > al) al = ne.dot(d0), ba = e, bb = gb.edge, n = ne, ove = oe;
      }
    }
    if (ba < 0) return false;
    return certifyEdgePair(ba, bb, n, ove);
  };
  const bool by_hint = coherent && hint > 0 && hintedFacet();
  if (!by_hint) {
    d0 = guessed ? Vec3((RA_T * *guess_W).normalized()) : Vec3(t.normalized());
    if (!d0.allFinite()) d0 = Vec3::UnitZ();
  }
  if (by_hint || (coherent && guessed && coherentFacet())) {
    // Overlap is certified (the ball of radius U > tol about the origin lies in A - B), so the
    // full search's point-in-both certificate would hold or its every-edge-pair fallback would
    // return this same facet: either way this point.
    ++narrowphaseCounters().sat_coherent;
    if (by_hint) ++narrowphaseCounters().sat_hinted;
    // The certificate's heights are best's: the last certify found them, and succeeded.
    return report(polytopeContactPointOf(vA, hgtA.data(), vB, hgtB.data(), best, U, LA, Vec3::Zero()));
  }

  nB.resize(SB.faceNormals().size());
  dB.resize(nB.size());
  for (size_t f = 0; f < nB.size(); ++f) placeFaceB(static_cast<int>(f), nB[f], dB[f]);
  // Face facets. A face can only improve on U if its lower bound d_f - n_f.b (any b in B, here
  // B's vertex deepest towards A) is below U: most faces face away and cost one dot product.
  // The faces best aligned with the guess direction go first, so U is small early.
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
        pb.push_back(placeEdgeB(e));
    }
    for (int a : ca) {
      const auto& ga = eA[a];
      for (const auto& gb : pb) {
        if (!arcsCross(ga, gb)) continue;
        if (prune) {
          const Vec3 mid_b = R * eB[gb.edge].mid + t;
          const double lim = ga.half + gb.half + U;
          if ((ga.mid - mid_b).squaredNorm() > lim * lim) continue;
        }
        Vec3 n;
        double ov;
        if (!edgeFacet(ga, gb, n, ov)) continue;
        offer(ov, nfa + nfb + static_cast<long>(a) * static_cast<long>(eB.size()) + gb.edge, n);
        if (U < 0) return true;
      }
    }
    return false;
  };
  if (edgePairs(true)) return separated(best);

  // Certificate of overlap: a point inside both bodies, within the touching band.
  const Vec3 p_A = polytopeContactPointOf(vA, vB, best, U, LA, Vec3::Zero());  // in A's frame
  bool certified = insideWithin(nA, dA, p_A, tol) && insideWithin(nB, dB, p_A, tol);
  if (!certified) certified = insideWithin(nA, dA, vB[argminDot(vB, best)], tol);   // B's deepest vertex into A
  if (!certified) certified = insideWithin(nB, dB, vA[argminDot(vA, -best)], tol);  // A's deepest vertex into B
  if (!certified) {
    // Every edge pair: the exact decision (and the separating edge axis, if there is one).
    ++narrowphaseCounters().sat_fallbacks;
    if (edgePairs(false)) return separated(best);
  }
  return report(certified ? p_A : polytopeContactPointOf(vA, vB, best, U, LA, Vec3::Zero()));
}

}  // namespace interlock::detail
