// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/grain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace interlock {

namespace {
constexpr double kMiss = -std::numeric_limits<double>::infinity();
/// Top of a sphere of centre c and radius r on the vertical line (x, y).
double capZ(const Vec3& c, double r, double x, double y) {
  const double rho2 = (x - c.x()) * (x - c.x()) + (y - c.y()) * (y - c.y());
  return rho2 <= r * r ? c.z() + std::sqrt(r * r - rho2) : kMiss;
}
}  // namespace

double hertzRadius(const Sphere& s) { return s.radius_m; }
double hertzRadius(const TriSphere& s) { return s.subRadius(); }
double hertzRadius(const ConvexPolyhedron& s) { return s.volumeEquivalentRadius(); }
double hertzRadius(const Ellipsoid& s) { return s.volumeEquivalentRadius(); }

double timeStepRadius(const Sphere& s) { return hertzRadius(s); }
double timeStepRadius(const TriSphere& s) { return hertzRadius(s); }
double timeStepRadius(const ConvexPolyhedron& s) { return hertzRadius(s); }
double timeStepRadius(const Ellipsoid& s) { return s.semi_axes_m.minCoeff(); }

bool holds(const Sphere& s, const Vec3& d_W, const Quat&) {
  const double r = s.radius_m;
  return d_W.squaredNorm() <= r * r;
}
bool holds(const TriSphere& t, const Vec3& d_W, const Quat& q_WB) {
  const Vec3 pB = q_WB.conjugate() * d_W;
  const double r2 = t.subRadius() * t.subRadius();
  for (int k = 0; k < 3; ++k)
    if ((pB - t.subCentre(k)).squaredNorm() <= r2) return true;
  return false;
}
bool holds(const ConvexPolyhedron& s, const Vec3& d_W, const Quat& q_WB) { return s.contains(q_WB.conjugate() * d_W); }
bool holds(const Ellipsoid& s, const Vec3& d_W, const Quat& q_WB) { return s.contains(q_WB.conjugate() * d_W); }

double topZ(const Sphere& s, const Vec3& x_W, const Quat&) { return x_W.z() + s.radius_m; }
double topZ(const TriSphere& t, const Vec3& x_W, const Quat& q_WB) {
  double top = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) top = std::max(top, (q_WB * t.subCentre(k)).z());
  return x_W.z() + top + t.subRadius();
}
double topZ(const ConvexPolyhedron& P, const Vec3& x_W, const Quat& q_WB) {
  const Vec3 up_B = q_WB.conjugate() * Vec3::UnitZ();
  return x_W.z() + up_B.dot(P.support(up_B));
}
double topZ(const Ellipsoid& E, const Vec3& x_W, const Quat& q_WB) {
  const Vec3 up_B = q_WB.conjugate() * Vec3::UnitZ();
  return x_W.z() + up_B.dot(E.support(up_B));
}

double topZAt(const Sphere& s, const Vec3& x_W, const Quat&, double x, double y) { return capZ(x_W, s.radius_m, x, y); }
double topZAt(const TriSphere& t, const Vec3& x_W, const Quat& q_WB, double x, double y) {
  double top = kMiss;
  for (int k = 0; k < 3; ++k) top = std::max(top, capZ(x_W + q_WB * t.subCentre(k), t.subRadius(), x, y));
  return top;
}
double topZAt(const ConvexPolyhedron& P, const Vec3& x_W, const Quat& q_WB, double x, double y) {
  // Line p(t) = (x, y, t) in the body frame: clip t against every face half-space.
  const Quat qi = q_WB.conjugate();
  const Vec3 p0 = qi * (Vec3(x, y, 0) - x_W), u = qi * Vec3::UnitZ();
  double tlo = -std::numeric_limits<double>::infinity(), thi = std::numeric_limits<double>::infinity();
  for (int f = 0; f < P.numFaces(); ++f) {
    const double a = P.faceNormals()[f].dot(u), b = P.faceOffsets()[f] - P.faceNormals()[f].dot(p0);
    if (std::abs(a) < 1e-15) {
      if (b < 0) return kMiss;
    } else if (a > 0) {
      thi = std::min(thi, b / a);
    } else {
      tlo = std::max(tlo, b / a);
    }
  }
  return tlo <= thi ? thi : kMiss;
}
double topZAt(const Ellipsoid& E, const Vec3& x_W, const Quat& q_WB, double x, double y) {
  // The same vertical line in the body frame; its exit parameter is the world height.
  const Quat qi = q_WB.conjugate();
  double t = 0;
  return E.lineExit(qi * (Vec3(x, y, 0) - x_W), qi * Vec3::UnitZ(), t) ? t : kMiss;
}

void drawGrain(const Sphere& s, const Vec3& x_W, const Quat&, int id, Surface& out) {
  out.balls.push_back({x_W, s.radius_m, id});
}
void drawGrain(const TriSphere& t, const Vec3& x_W, const Quat& q_WB, int id, Surface& out) {
  for (int k = 0; k < 3; ++k) out.balls.push_back({x_W + q_WB * t.subCentre(k), t.subRadius(), id});
}
void drawGrain(const ConvexPolyhedron& P, const Vec3& x_W, const Quat& q_WB, int id, Surface& out) {
  const int base = static_cast<int>(out.vertices_m.size());
  for (const auto& v : P.vertices()) out.vertices_m.push_back(x_W + q_WB * v);
  for (int f = 0; f < P.numFaces(); ++f) {
    std::vector<int> fv;
    for (int v : P.faceVertices(f)) fv.push_back(base + v);
    out.faces.push_back(fv);
    out.face_grain.push_back(id);
  }
}
void drawGrain(const Ellipsoid& E, const Vec3& x_W, const Quat& q_WB, int id, Surface& out) {
  const Vec3& ax = E.semi_axes_m;
  const int nu = 12, nv = 6, base = static_cast<int>(out.vertices_m.size());
  auto at = [&](double th, double ph) {
    return Vec3(x_W + q_WB * ax.cwiseProduct(Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th))));
  };
  auto& verts = out.vertices_m;
  auto& polys = out.faces;
  verts.push_back(at(0, 0));
  for (int a = 1; a < nv; ++a)
    for (int b = 0; b < nu; ++b) verts.push_back(at(M_PI * a / nv, 2 * M_PI * b / nu));
  verts.push_back(at(M_PI, 0));
  auto ring = [&](int a, int b) { return base + 1 + (a - 1) * nu + (b % nu); };
  for (int b = 0; b < nu; ++b) {
    polys.push_back({base, ring(1, b), ring(1, b + 1)});
    for (int a = 1; a + 1 < nv; ++a) polys.push_back({ring(a, b), ring(a + 1, b), ring(a + 1, b + 1), ring(a, b + 1)});
    polys.push_back({ring(nv - 1, b), base + 1 + (nv - 1) * nu, ring(nv - 1, b + 1)});
  }
  out.face_grain.insert(out.face_grain.end(), nu * nv, id);
}

void saveGrain(const Sphere& s, binio::Writer& w) { w.pod(s.radius_m); }
void saveGrain(const TriSphere& t, binio::Writer& w) { w.pod(t.subRadius()), w.pod(t.spacing()); }
void saveGrain(const ConvexPolyhedron& P, binio::Writer& w) { P.serialize(w); }
void saveGrain(const Ellipsoid& E, binio::Writer& w) { w.vec3(E.semi_axes_m); }

AnyShape loadGrain(ShapeKind kind, binio::Reader& r) {
  switch (kind) {
    case ShapeKind::Sphere: {
      const double rad = r.pod<double>();
      if (!(rad > 0)) r.fail("sphere radius is not positive");
      return Sphere(rad);
    }
    case ShapeKind::TriSphere: {
      const double sr = r.pod<double>(), sp = r.pod<double>();
      if (!(sr > 0 && sp > 0)) r.fail("tri-sphere radius or spacing is not positive");
      return TriSphere(sr, sp);
    }
    case ShapeKind::Polyhedron: return ConvexPolyhedron::deserialize(r);
    case ShapeKind::Ellipsoid: {
      const Vec3 s = r.vec3();
      if (!(s.minCoeff() > 0) || !s.allFinite()) r.fail("ellipsoid semi-axes are not positive");
      return Ellipsoid(s);
    }
    case ShapeKind::Plane:
    case ShapeKind::Triangle:
    case ShapeKind::Count: break;
  }
  r.fail("unknown shape kind " + std::to_string(static_cast<int>(kind)));
}

}  // namespace interlock
