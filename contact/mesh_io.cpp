// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/mesh_io.hpp"

#include "shapes/stl.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace interlock {

TriangleMesh readStlMesh(const std::string& path, const StlOptions& opt) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ShapeError(path + ": is a folder, not an STL file (check the path)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ShapeError(path + ": cannot open the STL file (check the path)");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::vector<Vec3> corners = parseStlCorners(path, data);  // 3 per triangle
  if (corners.empty()) throw ShapeError(path + ": no triangles");
  // Weld by exact coordinates.
  std::map<std::array<double, 3>, int> index;
  std::vector<Vec3> verts;
  std::vector<std::array<int, 3>> tris;
  for (size_t t = 0; t < corners.size() / 3; ++t) {
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = corners[3 * t + k] * opt.scale;
      if (!p.allFinite()) throw ShapeError(path + ": triangle " + std::to_string(t) + " has a NaN/infinite vertex");
      const auto key = std::array<double, 3>{p.x(), p.y(), p.z()};
      auto it = index.find(key);
      if (it == index.end()) it = index.emplace(key, static_cast<int>(verts.size())).first, verts.push_back(p);
      tri[k] = it->second;
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw ShapeError(path + ": triangle " + std::to_string(t) +
                       " is degenerate (two corners coincide); remove it or re-export the mesh");
    tris.push_back(tri);
  }
  Vec3 lo = verts[0], hi = verts[0];
  for (const auto& v : verts) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double diag = (hi - lo).norm();
  if (diag > opt.max_size_m || diag < opt.min_size_m) {
    std::ostringstream os;
    os << path << ": mesh is " << diag << " m across after scale " << opt.scale
       << ", outside [" << opt.min_size_m << ", " << opt.max_size_m << "] m: wrong units? "
       << (diag > opt.max_size_m ? "a file in millimetres needs scale 1e-3" : "check the scale");
    throw ShapeError(os.str());
  }
  if (opt.require_closed) {
    std::map<std::pair<int, int>, int> use;
    for (const auto& t : tris)
      for (int k = 0; k < 3; ++k) {
        int a = t[k], b = t[(k + 1) % 3];
        if (a > b) std::swap(a, b);
        ++use[{a, b}];
      }
    int open = 0, nonmanifold = 0;
    std::pair<int, int> example{-1, -1};
    for (const auto& [e, c] : use) {
      if (c == 1) ++open, example = e;
      if (c > 2) ++nonmanifold;
    }
    if (open || nonmanifold) {
      std::ostringstream os;
      os << path << ": mesh is not closed: " << open << " edges belong to one triangle only (holes)";
      if (open) os << ", e.g. between " << verts[example.first].transpose() << " and " << verts[example.second].transpose();
      os << "; " << nonmanifold << " edges to more than two. Repair the mesh or set require_closed = false for an open wall";
      throw ShapeError(os.str());
    }
    // Closed: every edge must be walked once each way (consistent winding), and the winding must
    // face outward (positive signed volume); contacts take the outward normal from it.
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : tris)
      for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    for (const auto& [e, c] : directed)
      if (c > 1) {
        std::ostringstream os;
        os << path << ": triangles are wound inconsistently: the edge from " << verts[e.first].transpose() << " to "
           << verts[e.second].transpose() << " is walked the same way by " << c
           << " triangles; orient every face counter-clockwise seen from outside (e.g. MeshLab: Re-Orient all faces coherently)";
        throw ShapeError(os.str());
      }
    double six_v = 0;
    for (const auto& t : tris) six_v += verts[t[0]].dot(verts[t[1]].cross(verts[t[2]]));
    if (!(six_v > 0)) {
      std::ostringstream os;
      os << path << ": mesh is inside-out (signed volume " << six_v / 6
         << " m^3 <= 0: its faces are wound clockwise seen from outside, so their normals point in); "
            "invert the face orientation (e.g. MeshLab: Invert Faces Orientation)";
      throw ShapeError(os.str());
    }
  }
  return TriangleMesh(std::move(verts), std::move(tris), path);
}

}  // namespace interlock
