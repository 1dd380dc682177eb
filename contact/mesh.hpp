// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Grain against a triangle-mesh wall (the wheel). A uniform grid over the mesh finds the
/// triangles near a grain (exact ball-triangle test; FCL's OBBRSS tree, used before, cost a
/// heap allocation and a tree walk per grain and step); each candidate goes through the pair
/// table as a Triangle.
///
/// De-duplication: a grain touching a smooth surface near a shared edge or vertex touches
/// several triangles of one physical surface; counting each would multiply the wall force.
/// Contacts of the same sub-body are sorted by depth (ties by triangle index, so the result is
/// deterministic) and a contact is dropped when a deeper kept one has a normal within
/// merge_angle of it. Genuinely different surfaces (a cleat meeting the rim at 90 degrees) keep
/// both contacts. The default 15 degrees exceeds the facet angle of any reasonably tessellated
/// curved wheel (72 facets around: 5 degrees) and is far below a cleat corner.
#include <memory>
#include <vector>

#include "contact/narrowphase.hpp"

namespace interlock {

class TriangleMesh {
 public:
  /// Vertices in the mesh body frame [m]; triangles as vertex index triples (CCW = front).
  TriangleMesh(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles,
               const std::string& source = "mesh");
  ~TriangleMesh();
  TriangleMesh(TriangleMesh&&) noexcept;
  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<std::array<int, 3>>& triangles() const { return tris_; }
  Triangle triangle(int i) const {
    return Triangle{{vertices_[tris_[i][0]], vertices_[tris_[i][1]], vertices_[tris_[i][2]]}};
  }
  /// Triangles intersecting the ball (centre in the mesh frame, radius) [m].
  void candidates(const Vec3& centre_M, double radius_m, std::vector<int>& out) const;

 private:
  struct Grid;
  std::vector<Vec3> vertices_;
  std::vector<std::array<int, 3>> tris_;
  std::unique_ptr<Grid> grid_;  // triangle lists per cell (mesh.cpp)
};

struct MeshContactOptions {
  double merge_angle_deg = 15.0;
};

/// Contacts of grain A with the mesh placed at X_WM; sub_b holds the triangle index.
/// Returns the first non-Ok status of any triangle query (contacts found so far are kept).
Status collideMesh(const ShapeRef& a, const Pose& X_WA, const TriangleMesh& mesh,
                   const Pose& X_WM, const NarrowphaseOptions& opt, std::vector<Contact>& out,
                   const MeshContactOptions& mopt = {});

}  // namespace interlock
