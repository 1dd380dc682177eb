// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "shapes/util/binio.hpp"
#include "shapes/types.hpp"

namespace interlock {

/// Convex polyhedron built as the convex hull (CGAL) of a point set, with coplanar hull
/// triangles merged into polygonal faces.
///
/// Body frame: origin at the centre of mass and axes along the principal axes of inertia, so
/// the inertia tensor is diagonal in the body frame. `inputFromBody()` maps the body frame back
/// to the frame the points were given in.
class ConvexPolyhedron {
 public:
  struct Options {
    double coplanar_tol = 1e-9;          ///< merge hull triangles within tol * diameter of a plane
    double min_thickness_ratio = 1e-4;   ///< reject slivers thinner than ratio * diameter
  };

  /// Hull of `points` (metres). `source` names the input in error messages (a file, a field).
  static ConvexPolyhedron fromPoints(const std::vector<Vec3>& points,
                                     const std::string& source = "points");
  static ConvexPolyhedron fromPoints(const std::vector<Vec3>& points, const std::string& source,
                                     const Options& opt);
  /// Axis-aligned box with the given full edge lengths, centred at the origin.
  static ConvexPolyhedron box(const Vec3& edge_lengths_m);

  const std::vector<Vec3>& vertices() const { return vertices_; }
  int numFaces() const { return static_cast<int>(face_normals_.size()); }
  /// Vertex indices of face f, counter-clockwise seen from outside.
  std::vector<int> faceVertices(int f) const;
  const std::vector<Vec3>& faceNormals() const { return face_normals_; }  ///< outward unit
  const std::vector<double>& faceOffsets() const { return face_offsets_; }  ///< n.x = offset
  const std::vector<int>& faceStart() const { return face_start_; }  ///< CSR offsets
  const std::vector<int>& faceIndex() const { return face_index_; }  ///< CSR vertex indices
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }
  /// The two faces that meet at each edge (derived from the faces, not stored in files): the
  /// edge's arc on the Gauss map, for the separating-axis test's Minkowski-face check.
  const std::vector<std::array<int, 2>>& edgeFaces() const { return edge_faces_; }
  /// Per edge, body frame, derived like edgeFaces: midpoint, vector v1 - v0, half-length, its two
  /// face normals u, w and their cross product w x u (the normal of its Gauss-map arc).
  struct EdgeGeom {
    Vec3 mid, vec, u, w, arc;
    double half;
    int v0;
  };
  const std::vector<EdgeGeom>& edgeGeom() const { return edge_geom_; }
  /// Edges at each vertex (CSR: vertexEdgeStart()[v] .. [v + 1] into vertexEdges()), derived.
  const std::vector<int>& vertexEdgeStart() const { return vertex_edge_start_; }
  const std::vector<int>& vertexEdges() const { return vertex_edges_; }

  /// argmax_{x in shape} d.x in the body frame (d != 0). Brute force: grains have few vertices.
  Vec3 support(const Vec3& d) const { return vertices_[supportIndex(d)]; }
  int supportIndex(const Vec3& d) const;
  double boundingRadius() const { return bounding_radius_; }
  double volume() const { return unit_.volume_m3; }
  double volumeEquivalentRadius() const;
  MassProperties massProperties(double density_kgm3) const;
  /// Input frame <- body frame: p_input = R * p_body + t.
  const Pose& inputFromBody() const { return input_from_body_; }
  /// True if the point (body frame) is inside or on the boundary (within tol metres).
  bool contains(const Vec3& p_B, double tol_m = 0) const;
  /// Every field bit for bit (checkpoints): a reloaded grain is the same grain, not a re-hull.
  void serialize(binio::Writer& w) const;
  static ConvexPolyhedron deserialize(binio::Reader& r);

 private:
  std::vector<Vec3> vertices_;
  std::vector<int> face_start_, face_index_;
  std::vector<Vec3> face_normals_;
  std::vector<double> face_offsets_;
  std::vector<std::array<int, 2>> edges_;
  std::vector<std::array<int, 2>> edge_faces_;
  std::vector<EdgeGeom> edge_geom_;
  std::vector<int> vertex_edge_start_, vertex_edges_;
  void buildEdgeFaces();
  double bounding_radius_ = 0;
  MassProperties unit_;
  Pose input_from_body_;
};

/// Volume, first moment and second-moment integral of a closed, outward-oriented polygon mesh
/// (polygons fan-triangulated), exact by the divergence theorem.
struct PolyMoments {
  double volume = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();  ///< integral of x x^T dV
};
PolyMoments polyhedronMoments(const std::vector<Vec3>& v, const std::vector<int>& face_start,
                              const std::vector<int>& face_index);

/// Reads a grain shape from a file and returns the convex hull of its vertices.
/// Formats by extension: .obj (v lines), .stl (ASCII or binary), .xyz/.txt/.csv (one "x y z"
/// per line, '#' comments). `scale` converts file units to metres (e.g. 1e-3 for millimetres).
ConvexPolyhedron readPolyhedronFile(const std::string& path, double scale = 1.0);

/// Seeded angular grain: n_vertices directions spread on the unit sphere (minimum angular
/// spacing, so no slivers), stretched to an ellipsoid with axes 1 >= elongation >= elongation *
/// flatness (Zingg ratios b/a and c/b), hulled, then scaled to the volume-equivalent diameter.
struct AngularGrainParams {
  int n_vertices = 12;           ///< >= 4
  double elongation = 1.0;       ///< b/a in (0, 1]
  double flatness = 1.0;         ///< c/b in (0, 1]
  double equivalent_diameter_m = 4e-3;
  std::uint64_t seed = 1;
};
ConvexPolyhedron generateAngularGrain(const AngularGrainParams& p);

}  // namespace interlock
