// SPDX-License-Identifier: GPL-3.0-or-later
// Generic convex backends: libccd (GJK+EPA, MPR) and FCL (libccd and independent solvers).
#include <ccd/ccd.h>
#include <ccd/vec3.h>

#include <cmath>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/geometry/shape/triangle_p.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <memory>
#include <unordered_map>

#include "contact/analytic.hpp"
#include "contact/convex_body.hpp"

static_assert(sizeof(ccd_real_t) == sizeof(double), "libccd must be the double-precision build");

namespace interlock::detail {

ConvexBody::operator ShapeRef() const {
  switch (kind) {
    case ShapeKind::Sphere: return ShapeRef(*static_cast<const Sphere*>(shape));
    case ShapeKind::Polyhedron: return ShapeRef(*static_cast<const ConvexPolyhedron*>(shape));
    case ShapeKind::Ellipsoid: return ShapeRef(*static_cast<const Ellipsoid*>(shape));
    case ShapeKind::Triangle: return ShapeRef(*static_cast<const Triangle*>(shape));
    case ShapeKind::TriSphere:
    case ShapeKind::Plane:
    case ShapeKind::Count: break;
  }
  throw std::logic_error("ConvexBody: not a convex body kind");
}

namespace {

// libccd object: the body seen in a local frame x_L = (x_W - origin) * inv_scale.
struct CcdObj {
  const ConvexBody* body;
  Vec3 origin;
  double inv_scale;
};

void ccdSupport(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* o = static_cast<const CcdObj*>(obj);
  const Vec3 d(dir->v[0], dir->v[1], dir->v[2]);
  const Vec3 x = o->body->support(d, o->origin) * o->inv_scale;
  ccdVec3Set(out, x.x(), x.y(), x.z());
}

void ccdCenter(const void* obj, ccd_vec3_t* out) {
  const auto* o = static_cast<const CcdObj*>(obj);
  Vec3 c = o->body->p;
  if (o->body->kind == ShapeKind::Triangle) {
    const auto* t = static_cast<const Triangle*>(o->body->shape);
    c = o->body->R * ((t->v[0] + t->v[1] + t->v[2]) / 3.0) + o->body->p;
  }
  c = (c - o->origin) * o->inv_scale;
  ccdVec3Set(out, c.x(), c.y(), c.z());
}

// libccd's GJK first search direction. Seeding it with last step's normal was measured (see
// README benchmark notes): it does not shorten GJK on polyhedra and makes EPA slower on curved
// supports, so the warm start is used only for the exact separation early-out.
void ccdFirstDir(const void*, const void*, ccd_vec3_t* dir) { ccdVec3Set(dir, 1, 0, 0); }

Status ccdQuery(const ConvexBody& A, const ConvexBody& B, const NarrowphaseOptions& opt,
                Contact& c, bool& hit) {
  const bool raw = opt.backend == Backend::CcdGjkEpaRaw;
  const double L = raw ? 1.0 : A.boundingRadius();
  const Vec3 origin = raw ? Vec3::Zero() : A.p;
  CcdObj oa{&A, origin, 1.0 / L}, ob{&B, origin, 1.0 / L};
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = ccdSupport;
  ccd.support2 = ccdSupport;
  ccd.center1 = ccdCenter;
  ccd.center2 = ccdCenter;
  ccd.first_dir = ccdFirstDir;
  ccd.max_iterations = 500;
  if (!raw) {
    ccd.epa_tolerance = opt.rel_tol;
    ccd.mpr_tolerance = opt.rel_tol;
    ccd.dist_tolerance = opt.rel_tol;
  }
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  int r;
  ++narrowphaseCounters().queries;
  if (opt.backend == Backend::CcdMpr)
    r = ccdMPRPenetration(&oa, &ob, &ccd, &depth, &dir, &pos);
  else
    r = ccdGJKPenetration(&oa, &ob, &ccd, &depth, &dir, &pos);
  if (r == -2) return Status::Exception;  // libccd: memory allocation failure
  if (r != 0) {
    hit = false;
    return Status::Ok;
  }
  auto finite = [&]() {
    return std::isfinite(depth) && std::isfinite(dir.v[0]) && std::isfinite(dir.v[1]) &&
           std::isfinite(dir.v[2]) && std::isfinite(pos.v[0]) && std::isfinite(pos.v[1]) &&
           std::isfinite(pos.v[2]);
  };
  const bool curved = !isPolytopeKind(A.kind) || !isPolytopeKind(B.kind);  // a sphere or an ellipsoid
  if (opt.backend != Backend::CcdMpr && !curved && !finite()) {
    // libccd's EPA returns NaN when the origin lies on the boundary of the Minkowski difference
    // (exact touching of two polytopes). The exact separating-axis test answers instead.
    ++narrowphaseCounters().epa_fallbacks;
    return satConvex(A, B, c, hit);
  }
  if (opt.backend != Backend::CcdMpr && curved && (!finite() || depth <= 1e3 * opt.rel_tol)) {
    // With a sphere, every support point of the pair lies in one plane through the origin, and
    // libccd's EPA can report 'touching' (depth ~ 0) for a deep overlap, or NaN. MPR does not
    // share that failure mode (and is exact for sphere-sphere): take its answer when it sees
    // more overlap, and count the event.
    ccd_real_t d2 = 0;
    ccd_vec3_t dir2, pos2;
    const int r2 = ccdMPRPenetration(&oa, &ob, &ccd, &d2, &dir2, &pos2);
    if (r2 == 0 && std::isfinite(d2) && (!finite() || d2 > depth + 1e3 * opt.rel_tol)) {
      ++narrowphaseCounters().epa_fallbacks;
      depth = d2;
      dir = dir2;
      pos = pos2;
    } else if (r2 != 0 && !finite()) {
      hit = false;  // both agree there is (at most) touching contact: report none
      ++narrowphaseCounters().epa_fallbacks;
      return Status::Ok;
    }
  }
  // libccd: translating obj2 by depth * dir separates the pair, i.e. dir points A -> B.
  Vec3 n(dir.v[0], dir.v[1], dir.v[2]);
  const Vec3 p(pos.v[0], pos.v[1], pos.v[2]);
  if (!finite()) return Status::NotFinite;
  const double nn = n.norm();
  if (!(nn > 0)) {
    // Exact touching at the origin of the Minkowski difference: EPA has no direction.
    if (depth > opt.rel_tol) return Status::NoConvergence;
    n = (B.p - A.p).normalized();
    if (!n.allFinite()) n = Vec3::UnitZ();
  } else {
    n /= nn;
  }
  hit = true;
  c.normal = n;
  c.depth_m = std::max(0.0, static_cast<double>(depth)) * L;
  c.point_m = p * L + origin;
  if (opt.warm_dir) *opt.warm_dir = n;
  return Status::Ok;
}

// FCL geometry cache per thread. Polyhedra are cached in their body frame (metres); the entry
// is checked against the shape's vertex data so that a reused address is never served stale.
struct FclEntry {
  std::shared_ptr<fcl::Convexd> geom;
  size_t nv;
  Vec3 v0;
};
std::shared_ptr<fcl::CollisionGeometryd> fclGeometry(const ConvexBody& b) {
  thread_local std::unordered_map<const void*, FclEntry> cache;
  switch (b.kind) {
    case ShapeKind::Sphere:
      return std::make_shared<fcl::Sphered>(static_cast<const Sphere*>(b.shape)->radius_m);
    case ShapeKind::Ellipsoid: {
      const Vec3& s = static_cast<const Ellipsoid*>(b.shape)->semi_axes_m;
      return std::make_shared<fcl::Ellipsoidd>(s.x(), s.y(), s.z());
    }
    case ShapeKind::TriSphere:
    case ShapeKind::Plane:
    case ShapeKind::Count: throw std::logic_error("fclGeometry: not a convex body kind");
    case ShapeKind::Triangle: {
      // FCL 0.7 has no convex-TriangleP or sphere-TriangleP test (it warns and reports no
      // contact), so a triangle goes to FCL as a flat two-faced Convex.
      const auto* t = static_cast<const Triangle*>(b.shape);
      auto verts = std::make_shared<std::vector<fcl::Vector3d>>(t->v.begin(), t->v.end());
      auto faces = std::make_shared<std::vector<int>>(std::vector<int>{3, 0, 1, 2, 3, 0, 2, 1});
      return std::make_shared<fcl::Convexd>(verts, 2, faces);
    }
    case ShapeKind::Polyhedron: {
      const auto* P = static_cast<const ConvexPolyhedron*>(b.shape);
      auto it = cache.find(b.shape);
      if (it != cache.end() && it->second.nv == P->vertices().size() &&
          it->second.v0 == P->vertices()[0])
        return it->second.geom;
      auto verts = std::make_shared<std::vector<fcl::Vector3d>>(P->vertices().begin(),
                                                                 P->vertices().end());
      auto faces = std::make_shared<std::vector<int>>();
      for (int f = 0; f < P->numFaces(); ++f) {
        const auto fv = P->faceVertices(f);
        faces->push_back(static_cast<int>(fv.size()));
        faces->insert(faces->end(), fv.begin(), fv.end());
      }
      auto g = std::make_shared<fcl::Convexd>(verts, P->numFaces(), faces);
      cache[b.shape] = {g, P->vertices().size(), P->vertices()[0]};
      return g;
    }
  }
  throw std::logic_error("fclGeometry: not a shape kind");
}

Status fclQuery(const ConvexBody& A, const ConvexBody& B, const NarrowphaseOptions& opt,
                Contact& c, bool& hit) {
  try {
    const Vec3 origin = A.p;
    fcl::Transform3d Ta = fcl::Transform3d::Identity(), Tb = fcl::Transform3d::Identity();
    Ta.linear() = A.R;
    Tb.linear() = B.R;
    Tb.translation() = B.p - origin;
    fcl::CollisionObjectd oa(fclGeometry(A), Ta), ob(fclGeometry(B), Tb);
    fcl::CollisionRequestd req(1, true);
    req.gjk_solver_type = opt.backend == Backend::FclIndep ? fcl::GST_INDEP : fcl::GST_LIBCCD;
    req.gjk_tolerance = opt.rel_tol * A.boundingRadius();
    fcl::CollisionResultd res;
    fcl::collide(&oa, &ob, req, res);
    if (!res.isCollision()) {
      hit = false;
      return Status::Ok;
    }
    const auto& k = res.getContact(0);
    if (!std::isfinite(k.penetration_depth) || !k.normal.allFinite() || !k.pos.allFinite())
      return Status::NotFinite;
    // FCL 0.7's independent solver returns negative depths (and unrelated normals) for
    // convex pairs; a negative depth breaks the contract, so it is a failure, not a contact.
    if (k.penetration_depth < 0) return Status::BadOutput;
    hit = true;
    c.normal = k.normal.normalized();  // FCL >= 0.6: from o1 to o2
    c.depth_m = k.penetration_depth;
    c.point_m = k.pos + origin;
    if (opt.warm_dir) *opt.warm_dir = c.normal;
    return Status::Ok;
  } catch (const std::exception&) {
    return Status::Exception;
  }
}

// After a 'separated' answer, remember a direction that proves it, for next step's early out.
// Candidates (three, so a pair without one pays ~0.1 us, not a full search): the centre line,
// and the face normal of each body that best faces the other.
void storeSeparatingAxis(const ConvexBody& A, const ConvexBody& B, Vec3& warm) {
  const Vec3 d = (B.p - A.p).normalized();
  if (!d.allFinite()) return;
  Vec3 cand[3] = {d, d, d};
  int nc = 1;
  auto bestFace = [&](const ConvexBody& X, double sign) {
    Vec3 best = Vec3::Zero();
    double bd = -2;
    if (X.kind == ShapeKind::Polyhedron) {
      for (const auto& n : static_cast<const ConvexPolyhedron*>(X.shape)->faceNormals()) {
        const Vec3 w = sign * (X.R * n);
        if (w.dot(d) > bd) bd = w.dot(d), best = w;
      }
    } else if (X.kind == ShapeKind::Triangle) {
      const Vec3 n = X.R * static_cast<const Triangle*>(X.shape)->normal();
      best = n.dot(d) >= 0 ? n : Vec3(-n);
    }
    if (best.squaredNorm() > 0) cand[nc++] = best;
  };
  bestFace(A, 1.0);
  bestFace(B, -1.0);
  for (int i = 0; i < nc; ++i)
    if (projectedOverlap(A, B, cand[i]) < 0) {
      warm = cand[i];
      return;
    }
}

}  // namespace

bool depthContradicted(const ConvexBody& A, const ConvexBody& B, const Contact& c, const Vec3& prev_dir) {
  const double tol = 1e-5 * A.boundingRadius() + 1e-2 * c.depth_m;
  bool bad = std::abs(projectedOverlap(A, B, c.normal) - c.depth_m) > tol;
  const Vec3 d = (B.p - A.p).normalized();
  if (!bad && d.allFinite()) bad = projectedOverlap(A, B, d) < c.depth_m - tol;
  if (!bad && prev_dir.squaredNorm() > 0) bad = projectedOverlap(A, B, prev_dir.normalized()) < c.depth_m - tol;
  // A triangle's own normal, both ways, is a witness too: mesh contacts carry no warm
  // direction, and EPA has answered a grain just touching a cleat's corner edge with a
  // "depth" of 1.5 grain radii through the triangle (quick polyhedron bed under the wheel).
  for (const ConvexBody* T : {&A, &B}) {
    if (bad || T->kind != ShapeKind::Triangle) continue;
    const auto& v = static_cast<const Triangle*>(T->shape)->v;
    const Vec3 nt = (T->R * (v[1] - v[0]).cross(v[2] - v[0])).normalized();
    if (nt.allFinite())
      bad = projectedOverlap(A, B, nt) < c.depth_m - tol || projectedOverlap(A, B, -nt) < c.depth_m - tol;
  }
  return bad;
}

// Ellipsoid pairs on the production backend. libccd's EPA on a curved support is slow (it
// refines its polytope for up to 500 iterations) and, against a polytope, stops on a face of that
// approximation: up to ~90 % off the depth on a few pairs in a hundred (scorecard). So: a cheap
// certificate of separation first; else the overlap decision (exact for a triangle, libccd's MPR
// otherwise); then the minimum translation by descent on the projected overlap, from last
// step's normal.
Status ellipsoidQuery(const ConvexBody& A, const ConvexBody& B, const NarrowphaseOptions& opt, const Vec3& prev_dir,
                      Contact& c, bool& hit) {
  ++narrowphaseCounters().queries;
  hit = false;
  Vec3 sep;
  if (findSeparatingDirection(A, B, prev_dir, sep)) {
    if (opt.warm_dir) *opt.warm_dir = sep;
    return Status::Ok;
  }
  // MPR's penetration: the decision (bar a triangle's, which is exact) and a direction in the
  // right region to start the descent from (its depth is not the minimum).
  const double L = A.boundingRadius();
  CcdObj oa{&A, A.p, 1.0 / L}, ob{&B, A.p, 1.0 / L};
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = ccdSupport, ccd.support2 = ccdSupport, ccd.center1 = ccdCenter, ccd.center2 = ccdCenter;
  ccd.max_iterations = 500;
  ccd.mpr_tolerance = opt.rel_tol;
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  bool overlap = ccdMPRPenetration(&oa, &ob, &ccd, &depth, &dir, &pos) == 0;
  const Vec3 mpr_dir(dir.v[0], dir.v[1], dir.v[2]);
  const ConvexBody* E = A.kind == ShapeKind::Ellipsoid ? &A : &B;
  const ConvexBody* T = A.kind == ShapeKind::Triangle ? &A : B.kind == ShapeKind::Triangle ? &B : nullptr;
  if (T)
    overlap = analytic::ellipsoidTriangleOverlap(*static_cast<const Ellipsoid*>(E->shape), Pose{E->p, Quat(E->R)},
                                                 *static_cast<const Triangle*>(T->shape), Pose{T->p, Quat(T->R)});
  if (overlap && mpr_dir.allFinite() && mpr_dir.norm() > 0) c.normal = mpr_dir.normalized();
  else if (prev_dir.squaredNorm() > 0) c.normal = prev_dir.normalized();
  else c.normal = (B.p - A.p).normalized();
  if (!c.normal.allFinite()) c.normal = Vec3::UnitZ();
  if (overlap && (isPolytopeKind(A.kind) || isPolytopeKind(B.kind))) {
    // Against a polytope the overlap is kinked along its edges, and a descent from MPR's
    // direction stalls short of the minimum on ~1 pair in 30 (measured); EPA's normal, though
    // its depth may be far off, starts in the right valley. Two smooth bodies need no EPA.
    NarrowphaseOptions epa = opt;
    epa.warm_dir = nullptr;
    Contact ce;
    bool he = false;
    if (ccdQuery(A, B, epa, ce, he) == Status::Ok && he &&
        projectedOverlap(A, B, ce.normal) < projectedOverlap(A, B, c.normal))
      c.normal = ce.normal;
  }
  const bool found = refineCurvedContact(A, B, prev_dir, c);
  if (!found) {  // the descent reached a separating direction: a certificate, whatever MPR said
    if (opt.warm_dir) *opt.warm_dir = c.normal;
    return Status::Ok;
  }
  if (overlap) {
    hit = true;
    if (opt.warm_dir) *opt.warm_dir = c.normal;
    return Status::Ok;
  }
  // Separated by the decision, but the descent stalled at a positive local minimum (a kink of a
  // polytope's support): the global search finds the separating direction for the early out.
  const auto mo = minimumProjectedOverlap(A, B);
  if (opt.warm_dir && mo.overlap < 0) *opt.warm_dir = mo.n;
  return Status::Ok;
}

Status genericConvex(const ConvexBody& A, const ConvexBody& B, const NarrowphaseOptions& opt,
                     Contact& c, bool& hit) {
  hit = false;
  // Warm start, exact and backend-independent: DEM pairs persist for many steps, and a direction
  // that separated (or was the normal of) the pair last step usually still separates it; a
  // negative projected overlap along any direction proves separation without running GJK.
  if (opt.backend != Backend::Sat && warmDirSeparates(A, B, opt.warm_dir)) return Status::Ok;
  const Vec3 prev_dir = opt.warm_dir ? *opt.warm_dir : Vec3::Zero();
  if (opt.backend == Backend::CcdGjkEpa && (A.kind == ShapeKind::Ellipsoid || B.kind == ShapeKind::Ellipsoid))
    return ellipsoidQuery(A, B, opt, prev_dir, c, hit);
  Status s;
  switch (opt.backend) {
    case Backend::CcdGjkEpa:
    case Backend::CcdMpr:
    case Backend::CcdGjkEpaRaw: s = ccdQuery(A, B, opt, c, hit); break;
    case Backend::FclLibccd:
    case Backend::FclIndep: s = fclQuery(A, B, opt, c, hit); break;
    case Backend::Sat: return satConvex(A, B, c, hit);
    default: return Status::Unsupported;
  }
  const bool polytopes = isPolytopeKind(A.kind) && isPolytopeKind(B.kind);
  // Self-check, two support calls: a minimum-translation answer (n, d) has projected overlap
  // exactly d along n. libccd's EPA very rarely returns a grossly wrong depth for a pair that
  // barely touches (seen once in ~3 million queries of a settling cube bed: depth 0.6 of the
  // grain size for a 2e-7 overlap), which would fire the grains apart. For polytopes the exact
  // separating-axis test then answers; the event is counted.
  // It can also stop on a face of the Minkowski difference that is not the nearest one: the
  // depth is then larger than the overlap along some other direction. Last step's normal and
  // the centre line are cheap witnesses of that (the true depth is the minimum over all).
  if (s == Status::Ok && hit && polytopes && opt.backend != Backend::Sat) {
    const bool bad = depthContradicted(A, B, c, prev_dir);
    if (bad) {
      ++narrowphaseCounters().epa_fallbacks;
      const Status st = satConvex(A, B, c, hit);
      if (opt.warm_dir && hit) *opt.warm_dir = c.normal;
      return st;
    }
  }
  // Polytope pairs: the contract's contact point, independent of the backend.
  if (s == Status::Ok && hit && polytopes) c.point_m = polytopeContactPoint(A, B, c.normal, c.depth_m);
  if (s == Status::Ok && !hit && opt.warm_dir) storeSeparatingAxis(A, B, *opt.warm_dir);
  return s;
}

}  // namespace interlock::detail
