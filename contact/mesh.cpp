// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

namespace interlock {

struct TriangleMesh::Bvh {
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> model;
};

TriangleMesh::TriangleMesh(std::vector<Vec3> v, std::vector<std::array<int, 3>> t,
                           const std::string& source)
    : vertices_(std::move(v)), tris_(std::move(t)), bvh_(std::make_unique<Bvh>()) {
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
  bvh_->model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> pts(vertices_.begin(), vertices_.end());
  std::vector<fcl::Triangle> tri;
  for (const auto& x : tris_) tri.emplace_back(x[0], x[1], x[2]);
  bvh_->model->beginModel(static_cast<int>(tri.size()), static_cast<int>(pts.size()));
  bvh_->model->addSubModel(pts, tri);
  bvh_->model->endModel();
}

TriangleMesh::~TriangleMesh() = default;
TriangleMesh::TriangleMesh(TriangleMesh&&) noexcept = default;

void TriangleMesh::candidates(const Vec3& c, double r, std::vector<int>& out) const {
  out.clear();
  auto ball = std::make_shared<fcl::Sphered>(r);
  fcl::Transform3d Tb = fcl::Transform3d::Identity();
  Tb.translation() = c;
  fcl::CollisionObjectd om(bvh_->model, fcl::Transform3d::Identity()), ob(ball, Tb);
  fcl::CollisionRequestd req(static_cast<size_t>(tris_.size()), false);
  fcl::CollisionResultd res;
  fcl::collide(&om, &ob, req, res);
  for (size_t i = 0; i < res.numContacts(); ++i) out.push_back(res.getContact(i).b1);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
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
