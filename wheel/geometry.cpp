// SPDX-License-Identifier: GPL-3.0-or-later
#include "wheel/geometry.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bed/bedfile.hpp"
#include "shapes/util/files.hpp"

namespace interlock::wheel {

void WheelGeometry::validate(const std::string& where) const {
  auto need = [&](bool ok, const std::string& m) {
    if (!ok) throw std::invalid_argument(where + ": wheel " + m);
  };
  need(radius_m > 0.01 && radius_m < 5, "radius_m must be in (0.01, 5) m");
  need(width_m > 0.005 && width_m < 5, "width_m must be in (0.005, 5) m");
  need(cleats >= 0 && cleats <= 200, "cleats must be in [0, 200]");
  need(cleat_height_m >= 0 && cleat_height_m < 0.5 * radius_m, "cleat_height_m must be in [0, radius/2)");
  need(cleats == 0 || (cleat_thickness_m > 0 && cleats * cleat_thickness_m < M_PI * radius_m),
       "cleat_thickness_m must be > 0 and the cleats must fit around the rim");
  need(segments >= 24 && segments <= 2000, "segments must be in [24, 2000]");
  need(!tie_down_patch || (tie_down_span_deg > 1 && tie_down_span_deg < 90 && tie_down_depth_m > 0 &&
                           tie_down_depth_m < 0.5 * radius_m),
       "tie-down patch: span in (1, 90) deg and depth in (0, radius/2)");
}

std::shared_ptr<TriangleMesh> makeWheelMesh(const WheelGeometry& g) {
  g.validate("wheel geometry");
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  const double hw = 0.5 * g.width_m;
  const int n = g.segments;
  const double span = g.tie_down_patch ? g.tie_down_span_deg * M_PI / 180 : 0;
  auto inPatch = [&](double a) {
    a = std::remainder(a, 2 * M_PI);
    return g.tie_down_patch && std::abs(a) < 0.5 * span;
  };
  const double rv = g.vertexRadius();
  auto radiusAt = [&](double a) { return inPatch(a) ? rv - g.tie_down_depth_m : rv; };
  // Point at angle a (from +x towards +z), radius r, axial y. Rotation about +y takes +z to +x,
  // so angle a towards +z is (cos a, 0, sin a).
  auto P = [](double a, double r, double y) { return Vec3(r * std::cos(a), y, r * std::sin(a)); };
  auto quad = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    // a b c d counter-clockwise seen from the front
    const int k = static_cast<int>(v.size());
    v.insert(v.end(), {a, b, c, d});
    t.push_back({k, k + 1, k + 2});
    t.push_back({k, k + 2, k + 3});
  };
  // Rim and caps. Segment edges align with the patch edges when there is a patch.
  std::vector<double> ang;
  for (int i = 0; i < n; ++i) ang.push_back(2 * M_PI * i / n - (g.tie_down_patch ? 0.5 * span : 0));
  if (g.tie_down_patch) {  // put segment boundaries exactly at +-span/2
    ang.clear();
    const int np = std::max(2, static_cast<int>(std::ceil(n * span / (2 * M_PI))));
    for (int i = 0; i < np; ++i) ang.push_back(-0.5 * span + span * i / np);
    const int nr = n - np;
    for (int i = 0; i < nr; ++i) ang.push_back(0.5 * span + (2 * M_PI - span) * i / nr);
  }
  const int na = static_cast<int>(ang.size());
  const int c0 = static_cast<int>(v.size());
  v.push_back(Vec3(0, -hw, 0));
  v.push_back(Vec3(0, hw, 0));
  for (int i = 0; i < na; ++i) {
    const double a0 = ang[i], a1 = i + 1 < na ? ang[i + 1] : ang[0] + 2 * M_PI;
    const double am = 0.5 * (a0 + a1);
    const double r = radiusAt(am);
    // Outward normal radial: order (a0,-y) (a0,+y) (a1,+y) (a1,-y) gives (d/da) x (d/dy)... check:
    // e1 = +y, e2 = tangent; tangent x y ... we build so that (b-a)x(c-a) points outward.
    const Vec3 A = P(a0, r, -hw), B = P(a1, r, -hw), C = P(a1, r, hw), D = P(a0, r, hw);
    if (((B - A).cross(C - A)).dot(P(am, 1, 0)) > 0) quad(A, B, C, D);
    else quad(A, D, C, B);
    // end caps: fans to the centres, normals -y and +y
    const int k = static_cast<int>(v.size());
    v.insert(v.end(), {A, B, D, C});
    if (((v[k] - v[c0]).cross(v[k + 1] - v[c0])).y() < 0) t.push_back({c0, k, k + 1});
    else t.push_back({c0, k + 1, k});
    if (((v[k + 2] - v[c0 + 1]).cross(v[k + 3] - v[c0 + 1])).y() > 0) t.push_back({c0 + 1, k + 2, k + 3});
    else t.push_back({c0 + 1, k + 3, k + 2});
  }
  if (g.tie_down_patch) {  // radial side walls of the recess
    for (double a : {-0.5 * span, 0.5 * span}) {
      const Vec3 A = P(a, rv - g.tie_down_depth_m, -hw), B = P(a, rv, -hw), C = P(a, rv, hw),
                 D = P(a, rv - g.tie_down_depth_m, hw);
      const Vec3 into = P(a - (a > 0 ? 1 : -1) * 0.5 * span, 1, 0) - P(a, 1, 0);  // towards the recess
      if (((B - A).cross(C - A)).dot(into) > 0) quad(A, B, C, D);
      else quad(A, D, C, B);
    }
  }
  // Cleats: boxes from just inside the rim to radius + height, thickness along the tangent.
  for (int c = 0; c < g.cleats; ++c) {
    const double a = 2 * M_PI * (c + 0.5) / g.cleats;
    const double r0 = radiusAt(a) - 0.5 * g.cleat_height_m, r1 = radiusAt(a) + g.cleat_height_m;
    const Vec3 radial = P(a, 1, 0), tang(-std::sin(a), 0, std::cos(a));
    const double ht = 0.5 * g.cleat_thickness_m;
    auto X = [&](double r, double s, double y) { return Vec3(radial * r + tang * s + Vec3(0, y, 0)); };
    auto face = [&](const Vec3& A, const Vec3& B, const Vec3& C, const Vec3& D, const Vec3& out) {
      if (((B - A).cross(C - A)).dot(out) > 0) quad(A, B, C, D);
      else quad(A, D, C, B);
    };
    face(X(r1, -ht, -hw), X(r1, ht, -hw), X(r1, ht, hw), X(r1, -ht, hw), radial);               // top
    face(X(r0, ht, -hw), X(r1, ht, -hw), X(r1, ht, hw), X(r0, ht, hw), tang);                   // leading side
    face(X(r0, -ht, -hw), X(r1, -ht, -hw), X(r1, -ht, hw), X(r0, -ht, hw), -tang);              // trailing side
    face(X(r0, -ht, -hw), X(r1, -ht, -hw), X(r1, ht, -hw), X(r0, ht, -hw), Vec3(0, -1, 0));     // end -y
    face(X(r0, -ht, hw), X(r1, -ht, hw), X(r1, ht, hw), X(r0, ht, hw), Vec3(0, 1, 0));          // end +y
  }
  return std::make_shared<TriangleMesh>(std::move(v), std::move(t), "parametric wheel");
}

void writeStl(const std::string& path, const TriangleMesh& m, const std::string& name) {
  std::ostringstream os;
  os.precision(9);
  // Rounding residue below a picometre is written as 0: the rim's seam vertices at 0 and 2 pi
  // (z = -2e-17 and 0) are then the same text, so a reader that welds by exact coordinates
  // (readStlMesh, LIGGGHTS) sees a closed mesh.
  auto c = [](double x) { return std::abs(x) < 1e-12 ? 0.0 : x; };
  os << "solid " << name << "\n";
  for (size_t i = 0; i < m.triangles().size(); ++i) {
    const Triangle tr = m.triangle(static_cast<int>(i));
    const Vec3 n = (tr.v[1] - tr.v[0]).cross(tr.v[2] - tr.v[0]).normalized();
    os << " facet normal " << c(n.x()) << " " << c(n.y()) << " " << c(n.z()) << "\n  outer loop\n";
    for (const auto& p : tr.v) os << "   vertex " << c(p.x()) << " " << c(p.y()) << " " << c(p.z()) << "\n";
    os << "  endloop\n endfacet\n";
  }
  os << "endsolid " << name << "\n";
  util::writeFileAtomic(path, os.str());
}

}  // namespace interlock::wheel
