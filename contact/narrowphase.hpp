// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Narrowphase: does a pair of shapes touch, and where.
///
/// CONTRACT (every pair type, every backend)
///   Input   two shapes with their poses X_WA, X_WB (body -> world, metres).
///   Output  a Manifold of 0..kMaxContacts contacts, all in the WORLD frame:
///           normal   unit vector pointing from A to B: translating B by depth * normal
///                    (or A by -depth * normal) brings the pair to touching contact;
///           depth_m  penetration depth, >= 0 (overlap positive; there is no negative depth:
///                    separated pairs produce no contact);
///           point_m  contact point at mid-depth. Sphere pairs: midway between the deepest
///                    points of A and B along the normal. Polytope pairs (polyhedra, triangles,
///                    every backend alike): centroid of the overlap of the two contact features
///                    seen along the normal (face-face: clipped polygon; edge-edge: crossing;
///                    vertex-face: the vertex). Polyhedron-plane: penetration-weighted centroid
///                    of the submerged vertices. Ellipsoid pairs: a half depth from the
///                    ellipsoid's deepest point along the normal;
///           sub_a/b  index of the sub-body that touches (tri-sphere sphere 0..2, mesh triangle).
///   Touching (depth exactly 0) counts as contact. Within a relative band of about 1e-9 of the
///   grain size a backend may decide either way; a contact that shallow carries no force.
///   A compound (tri-sphere) yields one contact per touching sub-sphere pair.
///   Ties: concentric spheres take normal +z of the world; a polyhedron face tie takes the
///   lowest face index. The normal is the minimum-translation direction (for a triangle, it can
///   point to the triangle's back side when a grain has crossed it: one-sidedness is decided by
///   the mesh layer).
///
/// Numerics: generic convex backends work in a local frame with origin at A's position (and,
/// for libccd, lengths in units of A's bounding radius): in raw SI coordinates far from the
/// origin libccd's tolerances misjudge touching (measured before this project; the scorecard's
/// ccd-gjk-epa-raw row shows it again).
///
/// COVERAGE (A down, B across; 'a' analytic override, 'g' generic GJK/EPA backend,
///           'e' generic with the ellipsoid refinement (backends.cpp ellipsoidQuery: the
///           minimum translation by descent on the projected overlap),
///           'c' compound forwarded per sub-sphere, '.' deliberately empty)
///                 sphere  trisph  poly   ellips  plane  triangle
///   sphere          a       c      a      e       a      a
///   trisphere       c       a      c      c       c      c
///   polyhedron      a       c      a      e       a      g
///   ellipsoid       e       c      e      e       a      e
///   plane           a       c      a      a       .      .
///   triangle        a       c      g      e       .      .
/// The lower triangle is the upper one swapped (normal flipped). Polyhedron-polyhedron's 'a' is
/// the exact separating-axis test with provable pruning (sat_pruned.cpp); tri-sphere-tri-sphere's
/// 'a' computes the compound forwarding's nine sub-pairs in one place (the same bits). Every 'a' cell that
/// has a generic counterpart (sphere-sphere, sphere-poly, sphere-triangle, poly-poly) is tested
/// against it; the
/// ellipsoid cells against a round ellipsoid's sphere answers and the certificate scorecard.
/// The table refuses to build with an empty cell that involves a grain kind.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "shapes/shape.hpp"

namespace interlock {

/// Vectors are left uninitialised on purpose (a Manifold holds nine of these and is built in
/// the pair loop); every producer sets normal, depth and point.
struct Contact {
  Vec3 normal;                  ///< unit, world, A -> B
  double depth_m;               ///< >= 0
  Vec3 point_m;                 ///< world
  int sub_a = 0, sub_b = 0;     ///< sub-body indices
  int feature_b = 0;            ///< for triangles: 0 face, 1 edge, 2 vertex (mesh de-duplication)
};

constexpr int kMaxContacts = 9;  ///< tri-sphere x tri-sphere

struct Manifold {
  std::array<Contact, kMaxContacts> c;
  int n = 0;
  void clear() { n = 0; }
  void push(const Contact& k) { c[n++] = k; }
  void flip();  ///< swap roles of A and B
};

/// Convex backends, selectable by name.
enum class Backend : int {
  CcdGjkEpa = 0,  ///< libccd GJK + EPA in the scaled local frame
  CcdMpr,         ///< libccd MPR in the scaled local frame
  FclLibccd,      ///< FCL with its libccd solver (translated local frame)
  FclIndep,       ///< FCL's own GJK/EPA (translated local frame)
  Sat,            ///< exact separating-axis reference (polyhedra and triangles)
  CcdGjkEpaRaw,   ///< libccd GJK + EPA in raw world coordinates (for comparison only)
  Count
};
const char* backendName(Backend b);
std::optional<Backend> backendFromName(const std::string& name);
std::vector<Backend> allBackends();
/// The production default, chosen by the scorecard and benchmark (see README).
constexpr Backend kDefaultBackend = Backend::CcdGjkEpa;

struct NarrowphaseOptions {
  Backend backend = kDefaultBackend;
  bool analytic = true;        ///< use analytic overrides; false forces the generic backend
  /// In/out warm start (world, A->B): last step's normal or separating direction. A direction
  /// along which the projections do not overlap proves separation without running GJK. On
  /// return it holds the new normal, or a separating direction when one is cheaply found.
  Vec3* warm_dir = nullptr;
  double rel_tol = 1e-10;      ///< backend tolerance in units of A's bounding radius
  /// Polyhedron pairs: try the facet warm_dir points at before searching, kept only when
  /// certified minimal (contact/sat_pruned.cpp). Off: every query searches (the same answers).
  bool sat_coherent = true;
  /// In/out (polyhedron pairs, with sat_coherent): last step's minimum facet, as satPolyhedra
  /// codes it (contact/convex_body.hpp; 0: none), tried before last step's normal is searched for
  /// a facet. Only a guess: it orders the work and never changes an answer, so it need not be saved.
  int* sat_facet = nullptr;
  /// Out (polyhedron pairs): when warm_dir proved the pair separated, the gap along it [m] (the
  /// caller may skip the pair while the bodies' motion stays below it); else left as it is.
  double* warm_gap = nullptr;
  /// In (polyhedron pairs): A's and B's rotation matrices when the caller has them, each exactly
  /// its pose's orientation.toRotationMatrix() (the pair loop finds them once per grain a step,
  /// where each pair found both anew). Null: found from the poses. The same answer either way.
  const Mat3* rot_a = nullptr;
  const Mat3* rot_b = nullptr;
};

/// Outcome of one query. Anything but Ok is a backend failure; callers count and report it.
enum class Status : int { Ok = 0, NoConvergence, NotFinite, Exception, Unsupported, BadOutput };
const char* statusName(Status s);

/// Per-thread counters of backend events that are not failures but are worth reporting.
struct NarrowphaseCounters {
  long queries = 0;            ///< generic-backend queries
  long epa_fallbacks = 0;      ///< backend answer replaced: NaN at exact touching or a depth
                               ///< that fails the projected-overlap self-check for polytopes
                               ///< (answered by SAT), or a spurious 'touching' with a sphere
                               ///< involved (answered by MPR)
  long sat_queries = 0;        ///< polyhedron pairs that reached the SAT cell (sat_pruned.cpp)
  long sat_fallbacks = 0;      ///< ... of which had no overlap certificate: the unpruned SAT decided
  long sat_coherent = 0;       ///< ... of which last step's facet was certified minimal (no search)
  long sat_hinted = 0;         ///< ... of which that facet was the pair's kept index (sat_facet)
};
NarrowphaseCounters& narrowphaseCounters();

/// Adds the contacts of (A, B) to `out` (which it does not clear). Dispatch is one table lookup.
Status collide(const ShapeRef& a, const Pose& X_WA, const ShapeRef& b, const Pose& X_WB,
               const NarrowphaseOptions& opt, Manifold& out);

/// Convenience: true if the pair touches.
bool touching(const ShapeRef& a, const Pose& X_WA, const ShapeRef& b, const Pose& X_WB,
              const NarrowphaseOptions& opt = {});

}  // namespace interlock
