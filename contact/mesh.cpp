// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/mesh.hpp"

#include <algorithm>
#include <cmath>
#include "contact/analytic.hpp"

namespace interlock {

// Uniform grid over the mesh's bounding box (mesh frame). Each triangle is listed in the cells
// it comes within half a cell diagonal of, so a query visits only cells its ball overlaps and a
// grain far from the surface (inside the wheel's box but below the rim) costs one empty lookup.
struct TriangleMesh::Grid {
  Vec3 lo;
  double h = 0;
  Eigen::Array3i dims;
  std::vector<int> start, items;
  long lin(const Eigen::Array3i& c) const { return (static_cast<long>(c.z()) * dims.y() + c.y()) * dims.x() + c.x(); }
};

TriangleMesh::TriangleMesh(std::vector<Vec3> v, std::vector<std::array<int, 3>> t,
                           const std::string& source)
    : vertices_(std::move(v)), tris_(std::move(t)), grid_(std::make_unique<Grid>()) {
  if (tris_.empty()) throw ShapeError(source + ": mesh has no triangles");
  for (size_t i = 0; i < vertices_.size(); ++i)
    if (!vertices_[i].allFinite())
      throw ShapeError(source + ": vertex " + std::to_string(i) + " is NaN or infinite");
  for (size_t i = 0; i < tris_.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      if (tris_[i][k] < 0 || tris_[i][k] >= static_cast<int>(vertices_.size()))
        throw ShapeError(source + ": triangle " + std::to_string(i) + " indexes vertex " +
                         std::to_string(tris_[i][k]) + " of " + std::to_string(vertices_.size()));
    const Triangle tr = triangle(static_cast<int>(i));
    const double area2 = (tr.v[1] - tr.v[0]).cross(tr.v[2] - tr.v[0]).norm();
    const double l = std::max({(tr.v[1] - tr.v[0]).norm(), (tr.v[2] - tr.v[0]).norm(),
                               (tr.v[2] - tr.v[1]).norm()});
    if (!(area2 > 1e-12 * l * l))
      throw ShapeError(source + ": triangle " + std::to_string(i) +
                       " is degenerate (zero area); remove it from the mesh");
  }
  Grid& G = *grid_;
  Vec3 lo = Vec3::Constant(1e300), hi = -lo;
  for (const auto& t : tris_)
    for (int k = 0; k < 3; ++k) lo = lo.cwiseMin(vertices_[t[k]]), hi = hi.cwiseMax(vertices_[t[k]]);
  // About 48 cells along the longest side, at most ~2e5 cells in all.
  G.h = std::max((hi - lo).maxCoeff() / 48, 1e-9);
  for (;;) {
    G.dims = (((hi - lo) / G.h).array().floor().cast<int>() + 1).max(1);
    if (static_cast<double>(G.dims.prod()) <= 2e5) break;
    G.h *= 1.25;
  }
  G.lo = lo;
  std::vector<std::vector<int>> lists(G.dims.prod());
  const double half_diag = 0.5 * std::sqrt(3.0) * G.h;
  for (int i = 0; i < static_cast<int>(tris_.size()); ++i) {
    const Triangle tr = triangle(i);
    Vec3 tlo = tr.v[0].cwiseMin(tr.v[1]).cwiseMin(tr.v[2]), thi = tr.v[0].cwiseMax(tr.v[1]).cwiseMax(tr.v[2]);
    const Eigen::Array3i c0 = ((tlo - lo) / G.h).array().floor().cast<int>().max(0);
    const Eigen::Array3i c1 = ((thi - lo) / G.h).array().floor().cast<int>().min(G.dims - 1);
    for (int z = c0.z(); z <= c1.z(); ++z)
      for (int y = c0.y(); y <= c1.y(); ++y)
        for (int x = c0.x(); x <= c1.x(); ++x) {
          const Vec3 cc = lo + G.h * Vec3(x + 0.5, y + 0.5, z + 0.5);
          int f;
          if ((analytic::closestPointOnTriangle(cc, tr.v[0], tr.v[1], tr.v[2], f) - cc).norm() <= half_diag)
            lists[G.lin(Eigen::Array3i(x, y, z))].push_back(i);
        }
  }
  G.start.assign(lists.size() + 1, 0);
  for (size_t c = 0; c < lists.size(); ++c) G.start[c + 1] = G.start[c] + static_cast<int>(lists[c].size());
  G.items.reserve(G.start.back());
  for (const auto& l : lists) G.items.insert(G.items.end(), l.begin(), l.end());
}

TriangleMesh::~TriangleMesh() = default;
TriangleMesh::TriangleMesh(TriangleMesh&&) noexcept = default;

void TriangleMesh::candidates(const Vec3& c, double r, std::vector<int>& out) const {
  out.clear();
  const Grid& G = *grid_;
  // A triangle within r of c is within r + half a diagonal of the centre of the cell holding its
  // closest point, so the cells overlapped by the ball's box hold every candidate.
  const Eigen::Array3i c0 = ((c - Vec3::Constant(r) - G.lo) / G.h).array().floor().cast<int>().max(0);
  const Eigen::Array3i c1 = ((c + Vec3::Constant(r) - G.lo) / G.h).array().floor().cast<int>().min(G.dims - 1);
  if ((c0 > c1).any()) return;
  for (int z = c0.z(); z <= c1.z(); ++z)
    for (int y = c0.y(); y <= c1.y(); ++y)
      for (int x = c0.x(); x <= c1.x(); ++x) {
        const long cc = G.lin(Eigen::Array3i(x, y, z));
        out.insert(out.end(), G.items.begin() + G.start[cc], G.items.begin() + G.start[cc + 1]);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  // Exact ball-triangle test.
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](int i) {
                             const Triangle tr = triangle(i);
                             int f;
                             return (analytic::closestPointOnTriangle(c, tr.v[0], tr.v[1], tr.v[2], f) - c).norm() > r;
                           }),
            out.end());
}

Status collideMesh(const ShapeRef& a, const Pose& X_WA, const TriangleMesh& mesh,
                   const Pose& X_WM, const NarrowphaseOptions& opt, std::vector<Contact>& out,
                   const MeshContactOptions& mopt) {
  std::vector<int> cand;
  const double R = a.boundingRadius();
  // Ball slightly inflated so that exactly touching triangles are not missed by rounding.
  mesh.candidates(X_WM.toBody(X_WA.position_m), R * (1 + 1e-9), cand);
  std::vector<Contact> found;
  Status first = Status::Ok;
  NarrowphaseOptions o = opt;
  o.warm_dir = nullptr;
  for (int t : cand) {
    const Triangle tr = mesh.triangle(t);
    Manifold m;
    const Status s = collide(a, X_WA, ShapeRef(tr), X_WM, o, m);
    if (s != Status::Ok && first == Status::Ok) first = s;
    for (int k = 0; k < m.n; ++k) {
      m.c[k].sub_b = t;
      found.push_back(m.c[k]);
    }
  }
  std::stable_sort(found.begin(), found.end(), [](const Contact& x, const Contact& y) {
    if (x.depth_m != y.depth_m) return x.depth_m > y.depth_m;
    return x.sub_b < y.sub_b;
  });
  const double cos_merge = std::cos(mopt.merge_angle_deg * M_PI / 180.0);
  const size_t start = out.size();
  for (const auto& c : found) {
    bool dup = false;
    for (size_t k = start; k < out.size() && !dup; ++k)
      dup = out[k].sub_a == c.sub_a && out[k].normal.dot(c.normal) >= cos_merge;
    if (!dup) out.push_back(c);
  }
  return first;
}

}  // namespace interlock
