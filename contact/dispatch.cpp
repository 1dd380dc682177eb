// SPDX-License-Identifier: GPL-3.0-or-later
// The pair table: one cell per (kind A, kind B), filled in registerContactFns() only.
#include <cmath>
#include <stdexcept>

#include "contact/analytic.hpp"
#include "contact/convex_body.hpp"

namespace interlock {

void Manifold::flip() {
  for (int i = 0; i < n; ++i) {
    c[i].normal = -c[i].normal;
    std::swap(c[i].sub_a, c[i].sub_b);
  }
}

const char* backendName(Backend b) {
  switch (b) {
    case Backend::CcdGjkEpa: return "ccd-gjk-epa";
    case Backend::CcdMpr: return "ccd-mpr";
    case Backend::FclLibccd: return "fcl-libccd";
    case Backend::FclIndep: return "fcl-indep";
    case Backend::Sat: return "sat";
    case Backend::CcdGjkEpaRaw: return "ccd-gjk-epa-raw";
    default: return "?";
  }
}
std::vector<Backend> allBackends() {
  std::vector<Backend> v;
  for (int i = 0; i < static_cast<int>(Backend::Count); ++i) v.push_back(static_cast<Backend>(i));
  return v;
}
std::optional<Backend> backendFromName(const std::string& s) {
  for (Backend b : allBackends())
    if (s == backendName(b)) return b;
  return std::nullopt;
}
const char* statusName(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::NoConvergence: return "no-convergence";
    case Status::NotFinite: return "not-finite";
    case Status::Exception: return "exception";
    case Status::Unsupported: return "unsupported";
    case Status::BadOutput: return "bad-output";
  }
  return "?";
}

NarrowphaseCounters& narrowphaseCounters() {
  thread_local NarrowphaseCounters c;
  return c;
}

namespace {
using PairFn = Status (*)(const ShapeRef&, const Pose&, const ShapeRef&, const Pose&,
                          const NarrowphaseOptions&, Manifold&);

struct Table {
  PairFn fn[kShapeKinds][kShapeKinds] = {};
};

template <PairFn F>
Status swapped(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
               const NarrowphaseOptions& opt, Manifold& out) {
  Manifold m;
  // Warm direction is stored A->B; the swapped call sees B->A.
  Vec3 w;
  NarrowphaseOptions o2 = opt;
  if (opt.warm_dir) w = -*opt.warm_dir, o2.warm_dir = &w;
  o2.sat_facet = nullptr;  // coded in A's and B's order, which the swap reverses
  const Status s = F(b, Xb, a, Xa, o2, m);
  if (opt.warm_dir) *opt.warm_dir = -w;
  m.flip();
  for (int i = 0; i < m.n; ++i) out.push(m.c[i]);
  return s;
}

Status generic(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
               const NarrowphaseOptions& opt, Manifold& out) {
  Contact c;
  bool hit = false;
  const Status s = detail::genericConvex(detail::ConvexBody(a, Xa), detail::ConvexBody(b, Xb),
                                         opt, c, hit);
  if (s == Status::Ok && hit) out.push(c);
  return s;
}

// Spheres are placed by their pose's position; the orientation does not matter.
Status sphereSphere(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
                    const NarrowphaseOptions& opt, Manifold& out) {
  if (!opt.analytic) return generic(a, Xa, b, Xb, opt, out);
  Contact c;
  if (analytic::sphereSphere(a.as<Sphere>().radius_m, Xa.position_m, b.as<Sphere>().radius_m,
                             Xb.position_m, c))
    out.push(c);
  return Status::Ok;
}
Status spherePoly(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
                  const NarrowphaseOptions& opt, Manifold& out) {
  if (!opt.analytic) return generic(a, Xa, b, Xb, opt, out);
  Contact c;
  if (analytic::spherePolyhedron(a.as<Sphere>().radius_m, Xa.position_m,
                                 b.as<ConvexPolyhedron>(), Xb, c))
    out.push(c);
  return Status::Ok;
}
Status spherePlane(const ShapeRef& a, const Pose& Xa, const ShapeRef&, const Pose& Xb,
                   const NarrowphaseOptions&, Manifold& out) {
  Contact c;
  if (analytic::spherePlane(a.as<Sphere>().radius_m, Xa.position_m, Xb, c)) out.push(c);
  return Status::Ok;
}
Status sphereTriangle(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
                      const NarrowphaseOptions& opt, Manifold& out) {
  if (!opt.analytic) return generic(a, Xa, b, Xb, opt, out);
  Contact c;
  if (analytic::sphereTriangle(a.as<Sphere>().radius_m, Xa.position_m, b.as<Triangle>(), Xb, c))
    out.push(c);
  return Status::Ok;
}
// Polyhedron pairs: the exact SAT with pruning (sat_pruned.cpp), after the same exact warm-start
// early out as the generic path (last step's separating direction or normal). The early out goes
// first for pairs that were apart: in the quick wheel bed 73 % of the listed polyhedron pairs are
// apart and it settles them (asking the coherent path first measured 0.83x, 2026-12-20). A pair
// that held a contact last step (it holds that contact's facet) goes straight to the cell: its
// facet is most often still the minimum, and last step's normal is not a separating direction
// while it is. Either order gives the same contacts (both tests are exact); only the warm
// direction left behind by a pair that has just come apart differs (the cell's separating axis,
// not last step's normal), and that orders searches without changing an answer.
Status polyPoly(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
                const NarrowphaseOptions& opt, Manifold& out) {
  if (!opt.analytic) return generic(a, Xa, b, Xb, opt, out);
  const detail::ConvexBody A(a, Xa, opt.rot_a), B(b, Xb, opt.rot_b);
  const bool held = opt.sat_coherent && opt.sat_facet && *opt.sat_facet > 0;
  if (!held && detail::warmDirSeparates(A, B, opt.warm_dir, opt.warm_gap)) {
    if (opt.sat_facet) *opt.sat_facet = 0;
    return Status::Ok;
  }
  Contact c;
  bool hit = false;
  Vec3 sep;
  const Status s = detail::satPolyhedra(A, B, c, hit, &sep, opt.warm_dir, opt.sat_coherent, opt.sat_facet);
  if (s != Status::Ok) return s;
  if (hit) {
    c.sub_a = c.sub_b = c.feature_b = 0;
    out.push(c);
    if (opt.warm_dir) *opt.warm_dir = c.normal;
  } else if (opt.warm_dir) {
    *opt.warm_dir = sep;
  }
  return Status::Ok;
}
Status polyPlane(const ShapeRef& a, const Pose& Xa, const ShapeRef&, const Pose& Xb,
                 const NarrowphaseOptions&, Manifold& out) {
  Contact c;
  if (analytic::polyhedronPlane(a.as<ConvexPolyhedron>(), Xa, Xb, c)) out.push(c);
  return Status::Ok;
}

Status ellipsoidPlane(const ShapeRef& a, const Pose& Xa, const ShapeRef&, const Pose& Xb,
                      const NarrowphaseOptions&, Manifold& out) {
  Contact c;
  if (analytic::ellipsoidPlane(a.as<Ellipsoid>(), Xa, Xb, c)) out.push(c);
  return Status::Ok;
}

const Table& table();

// Compound A: each sub-sphere goes back through the table against B.
Status trisphereAny(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
                    const NarrowphaseOptions& opt, Manifold& out) {
  const auto& T = a.as<TriSphere>();
  const Sphere s(T.subRadius());
  const ShapeRef sr(s);
  const PairFn f = table().fn[static_cast<int>(ShapeKind::Sphere)][static_cast<int>(b.kind)];
  NarrowphaseOptions o = opt;
  o.warm_dir = nullptr;  // one direction cannot warm-start three sub-pairs
  for (int i = 0; i < 3; ++i) {
    Pose Xs = Xa;
    Xs.position_m = Xa.toWorld(T.subCentre(i));
    Manifold m;
    const Status st = f(sr, Xs, b, Xb, o, m);
    if (st != Status::Ok) return st;
    for (int k = 0; k < m.n; ++k) {
      m.c[k].sub_a = i;
      out.push(m.c[k]);
    }
  }
  return Status::Ok;
}

// Tri-sphere pairs (most of a tri-sphere bed): the nine sub-sphere pairs directly, each computed
// exactly as the compound forwarding above computes it (sphere B_j against sphere A_i, then
// flipped), in its order, so the contacts are the same bits; it saves the nested dispatch, the
// twelve sub-centre placements and the manifold copies (47 % of a quick tri-sphere wheel step
// went there, perf 2026-12-18). Pairs whose bounding spheres are apart (most of a neighbour list)
// stop at one distance: a sub-sphere contact needs the centres within the sum of the bounding
// radii, and the 1e-9 margin is far above rounding, so no contact is ever skipped.
Status trisphereTrisphere(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
                          const NarrowphaseOptions& opt, Manifold& out) {
  if (!opt.analytic) return trisphereAny(a, Xa, b, Xb, opt, out);
  const auto& TA = a.as<TriSphere>();
  const auto& TB = b.as<TriSphere>();
  const double reach = TA.boundingRadius() + TB.boundingRadius();
  if ((Xb.position_m - Xa.position_m).squaredNorm() > reach * reach * (1 + 1e-9)) return Status::Ok;
  const double ra = TA.subRadius(), rb = TB.subRadius();
  Vec3 xa[3], xb[3];
  for (int i = 0; i < 3; ++i) xa[i] = Xa.toWorld(TA.subCentre(i)), xb[i] = Xb.toWorld(TB.subCentre(i));
  analytic::trisphereTrisphere(ra, xa, rb, xb, out);
  return Status::Ok;
}

Table build() {
  Table t;
  auto reg = [&](ShapeKind a, ShapeKind b, PairFn f, PairFn fswap) {
    t.fn[static_cast<int>(a)][static_cast<int>(b)] = f;
    if (a != b) t.fn[static_cast<int>(b)][static_cast<int>(a)] = fswap;
  };
  using K = ShapeKind;
#define REG(A, B, F) reg(K::A, K::B, F, swapped<F>)
  REG(Sphere, Sphere, sphereSphere);
  REG(Sphere, Polyhedron, spherePoly);
  REG(Sphere, Plane, spherePlane);
  REG(Sphere, Triangle, sphereTriangle);
  REG(TriSphere, Sphere, trisphereAny);
  REG(TriSphere, TriSphere, trisphereTrisphere);
  REG(TriSphere, Polyhedron, trisphereAny);
  REG(TriSphere, Plane, trisphereAny);
  REG(TriSphere, Triangle, trisphereAny);
  REG(Polyhedron, Polyhedron, polyPoly);
  REG(Polyhedron, Plane, polyPlane);
  REG(Polyhedron, Triangle, generic);
  // Ellipsoids: generic GJK/EPA on their support function, exact analytic against planes.
  REG(Sphere, Ellipsoid, generic);
  REG(TriSphere, Ellipsoid, trisphereAny);
  REG(Ellipsoid, Polyhedron, generic);
  REG(Ellipsoid, Ellipsoid, generic);
  REG(Ellipsoid, Plane, ellipsoidPlane);
  REG(Ellipsoid, Triangle, generic);
#undef REG
  // Plane-plane, plane-triangle, triangle-triangle stay empty: walls do not collide. Every other
  // cell must be filled: a grain kind added to ShapeKind without its registrations stops here.
  for (int a = 0; a < kShapeKinds; ++a)
    for (int b = 0; b < kShapeKinds; ++b)
      if (!t.fn[a][b] && (isGrainKind(static_cast<K>(a)) || isGrainKind(static_cast<K>(b))))
        throw std::logic_error(std::string("pair table: no narrowphase for ") + shapeKindName(static_cast<K>(a)) +
                               "-" + shapeKindName(static_cast<K>(b)) + " (register it in contact/dispatch.cpp build())");
  return t;
}

const Table& table() {
  static const Table t = build();
  return t;
}
}  // namespace

Status collide(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
               const NarrowphaseOptions& opt, Manifold& out) {
  // A NaN pose would make GJK answer 'separated' and hide the blow-up: report it instead.
  if (!Xa.position_m.allFinite() || !Xa.orientation.coeffs().allFinite() ||
      !Xb.position_m.allFinite() || !Xb.orientation.coeffs().allFinite())
    return Status::NotFinite;
  const PairFn f = table().fn[static_cast<int>(a.kind)][static_cast<int>(b.kind)];
  if (!f)
    throw std::logic_error(std::string("narrowphase: no pair function for ") +
                           shapeKindName(a.kind) + "-" + shapeKindName(b.kind) +
                           " (walls do not collide with walls)");
  return f(a, Xa, b, Xb, opt, out);
}

bool touching(const ShapeRef& a, const Pose& Xa, const ShapeRef& b, const Pose& Xb,
              const NarrowphaseOptions& opt) {
  Manifold m;
  collide(a, Xa, b, Xb, opt, m);
  return m.n > 0;
}

}  // namespace interlock
