// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/polyhedron.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "shapes/hull2d.hpp"
#include "shapes/util/rng.hpp"
#include "shapes/stl.hpp"

namespace interlock {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CPoint = K::Point_3;
using Mesh = CGAL::Surface_mesh<CPoint>;

struct Dsu {
  std::vector<int> p;
  explicit Dsu(int n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) { return p[x] == x ? x : p[x] = find(p[x]); }
  void unite(int a, int b) { p[find(a)] = find(b); }
};

}  // namespace

PolyMoments polyhedronMoments(const std::vector<Vec3>& v, const std::vector<int>& fs,
                              const std::vector<int>& fi) {
  // Sum of signed tetrahedra (o, a, b, c) with o at a reference point near the solid, which
  // keeps the terms small; canonical tetrahedron covariance (Tonon 2004).
  Vec3 o = Vec3::Zero();
  for (const auto& p : v) o += p;
  o /= static_cast<double>(v.size());
  PolyMoments m;
  Mat3 Cs = Mat3::Zero();
  Vec3 S = Vec3::Zero();
  const Mat3 K2 = (Mat3() << 2, 1, 1, 1, 2, 1, 1, 1, 2).finished();
  for (size_t f = 0; f + 1 < fs.size(); ++f) {
    const int n = fs[f + 1] - fs[f];
    const Vec3 a = v[fi[fs[f]]] - o;
    for (int k = 1; k + 1 < n; ++k) {
      const Vec3 b = v[fi[fs[f] + k]] - o, c = v[fi[fs[f] + k + 1]] - o;
      Mat3 A;
      A.col(0) = a;
      A.col(1) = b;
      A.col(2) = c;
      const double det = A.determinant();
      m.volume += det / 6.0;
      S += det / 24.0 * (a + b + c);
      Cs += det / 120.0 * (A * K2 * A.transpose());
    }
  }
  // Shift from reference point o to the origin: x = y + o.
  m.first = S + m.volume * o;
  m.second = Cs + S * o.transpose() + o * S.transpose() + m.volume * o * o.transpose();
  return m;
}

ConvexPolyhedron ConvexPolyhedron::fromPoints(const std::vector<Vec3>& pts,
                                              const std::string& source) {
  return fromPoints(pts, source, Options{});
}

ConvexPolyhedron ConvexPolyhedron::fromPoints(const std::vector<Vec3>& pts,
                                              const std::string& source, const Options& opt) {
  const std::string where = "polyhedron from " + source + ": ";
  for (size_t i = 0; i < pts.size(); ++i)
    if (!pts[i].allFinite())
      throw ShapeError(where + "point " + std::to_string(i) +
                       " is NaN or infinite; every vertex needs three finite coordinates");
  if (pts.size() < 4)
    throw ShapeError(where + "needs at least 4 points that are not coplanar (got " +
                     std::to_string(pts.size()) + ")");
  // Dimension check before CGAL: farthest pair, farthest from that line, farthest from plane.
  size_t i0 = 0, i1 = 0, i2 = 0, i3 = 0;
  double best = -1;
  for (size_t i = 0; i < pts.size(); ++i)
    if ((pts[i] - pts[0]).squaredNorm() > best) best = (pts[i] - pts[0]).squaredNorm(), i1 = i;
  best = -1;
  for (size_t i = 0; i < pts.size(); ++i)
    if ((pts[i] - pts[i1]).squaredNorm() > best) best = (pts[i] - pts[i1]).squaredNorm(), i0 = i;
  const double diam = (pts[i1] - pts[i0]).norm();
  if (!(diam > 0)) throw ShapeError(where + "all points coincide; give at least 4 distinct, non-coplanar points");
  const Vec3 axis = (pts[i1] - pts[i0]) / diam;
  best = -1;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Vec3 d = pts[i] - pts[i0];
    const double dl = (d - d.dot(axis) * axis).norm();
    if (dl > best) best = dl, i2 = i;
  }
  if (best <= opt.min_thickness_ratio * diam)
    throw ShapeError(where + "points are (nearly) collinear; give at least 4 non-coplanar points");
  const Vec3 nrm = (pts[i1] - pts[i0]).cross(pts[i2] - pts[i0]).normalized();
  best = -1;
  for (size_t i = 0; i < pts.size(); ++i) {
    const double dp = std::abs((pts[i] - pts[i0]).dot(nrm));
    if (dp > best) best = dp, i3 = i;
  }
  if (best <= opt.min_thickness_ratio * diam)
    throw ShapeError(where + "points are (nearly) coplanar (thickness " + std::to_string(best) +
                     " m vs size " + std::to_string(diam) +
                     " m): a grain needs volume; add out-of-plane vertices");
  (void)i3;

  std::vector<CPoint> cp;
  cp.reserve(pts.size());
  for (const auto& p : pts) cp.emplace_back(p.x(), p.y(), p.z());
  Mesh mesh;
  CGAL::convex_hull_3(cp.begin(), cp.end(), mesh);

  // Hull triangles (CGAL gives outward CCW triangles on the input points).
  std::vector<Vec3> hv;
  std::map<Mesh::Vertex_index, int> vid;
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    vid[v] = static_cast<int>(hv.size());
    hv.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<std::array<int, 3>> tri;
  std::map<Mesh::Face_index, int> fid;
  for (auto f : mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : mesh.vertices_around_face(mesh.halfedge(f))) {
      if (k < 3) t[k] = vid[v];
      ++k;
    }
    if (k != 3) throw ShapeError(where + "internal: hull face is not a triangle");
    fid[f] = static_cast<int>(tri.size());
    tri.push_back(t);
  }
  auto triNormal = [&](const std::array<int, 3>& t) {
    return Vec3((hv[t[1]] - hv[t[0]]).cross(hv[t[2]] - hv[t[0]]));
  };
  // Merge neighbouring triangles that lie in one plane (to tol * diameter).
  Dsu dsu(static_cast<int>(tri.size()));
  const double tol = opt.coplanar_tol * diam;
  for (auto f : mesh.faces()) {
    const int a = fid[f];
    const Vec3 na = triNormal(tri[a]).normalized();
    for (auto h : mesh.halfedges_around_face(mesh.halfedge(f))) {
      const auto g = mesh.face(mesh.opposite(h));
      if (g == Mesh::null_face()) continue;
      const int b = fid[g];
      bool coplanar = true;
      for (int k = 0; k < 3; ++k)
        if (std::abs((hv[tri[b][k]] - hv[tri[a][0]]).dot(na)) > tol) coplanar = false;
      if (coplanar) dsu.unite(a, b);
    }
  }
  std::map<int, std::vector<int>> groups;
  for (int t = 0; t < static_cast<int>(tri.size()); ++t) groups[dsu.find(t)].push_back(t);

  ConvexPolyhedron P;
  std::vector<int> remap(hv.size(), -1);
  std::vector<std::vector<int>> faces;
  std::vector<Vec3> normals;
  for (auto& [root, ts] : groups) {
    Vec3 n = Vec3::Zero();
    std::vector<int> ids;
    for (int t : ts) {
      n += triNormal(tri[t]);
      for (int k = 0; k < 3; ++k) ids.push_back(tri[t][k]);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    n.normalize();
    const Vec3 e1 = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
    const Vec3 e2 = n.cross(e1);
    std::vector<Eigen::Vector2d> q;
    for (int id : ids) q.emplace_back(hv[id].dot(e1), hv[id].dot(e2));
    std::vector<int> loop;
    for (int k : geom2::convexHull(q, 1e-14 * diam * diam)) loop.push_back(ids[k]);
    if (loop.size() < 3) continue;  // a zero-area sliver triangle group: its edges live elsewhere
    faces.push_back(loop);
    normals.push_back(n);
  }
  // Vertex set = corners of the merged faces (drops points lying inside faces or edges).
  for (const auto& f : faces)
    for (int id : f)
      if (remap[id] < 0) {
        remap[id] = static_cast<int>(P.vertices_.size());
        P.vertices_.push_back(hv[id]);
      }
  P.face_start_.push_back(0);
  for (const auto& f : faces) {
    for (int id : f) P.face_index_.push_back(remap[id]);
    P.face_start_.push_back(static_cast<int>(P.face_index_.size()));
  }
  // Mass properties in the input frame, then move to the principal frame about the COM.
  const PolyMoments pm = polyhedronMoments(P.vertices_, P.face_start_, P.face_index_);
  if (!(pm.volume > 0)) throw ShapeError(where + "hull has no volume");
  const Vec3 com = pm.first / pm.volume;
  const Mat3 C = pm.second - pm.volume * com * com.transpose();
  MassProperties mp;
  mp.inertia_kgm2 = Mat3::Identity() * C.trace() - C;
  computePrincipalFrame(mp);
  const Mat3 R = mp.principal_axes;  // columns = principal axes in the input frame
  for (auto& v : P.vertices_) v = R.transpose() * (v - com);
  P.input_from_body_.position_m = com;
  P.input_from_body_.orientation = Quat(R);
  P.input_from_body_.orientation.normalize();
  P.face_normals_.clear();
  for (size_t f = 0; f < faces.size(); ++f) {
    const Vec3 n = (R.transpose() * normals[f]).normalized();
    P.face_normals_.push_back(n);
    double off = -1e300;
    for (int k = P.face_start_[f]; k < P.face_start_[f + 1]; ++k)
      off = std::max(off, n.dot(P.vertices_[P.face_index_[k]]));
    P.face_offsets_.push_back(off);
  }
  std::map<std::pair<int, int>, int> edge_seen;
  for (size_t f = 0; f + 1 < P.face_start_.size(); ++f) {
    const int n = P.face_start_[f + 1] - P.face_start_[f];
    for (int k = 0; k < n; ++k) {
      int a = P.face_index_[P.face_start_[f] + k];
      int b = P.face_index_[P.face_start_[f] + (k + 1) % n];
      if (a > b) std::swap(a, b);
      if (edge_seen.emplace(std::make_pair(a, b), 1).second) P.edges_.push_back({a, b});
    }
  }
  P.buildEdgeFaces();
  // Slivers: minimum width over face normals against the diameter.
  double width = 1e300;
  for (const auto& n : P.face_normals_) {
    double lo = 1e300, hi = -1e300;
    for (const auto& v : P.vertices_) lo = std::min(lo, n.dot(v)), hi = std::max(hi, n.dot(v));
    width = std::min(width, hi - lo);
  }
  if (width < opt.min_thickness_ratio * diam)
    throw ShapeError(where + "hull is a sliver (width " + std::to_string(width) + " m vs size " +
                     std::to_string(diam) + " m); check the vertex list or its units");
  for (const auto& v : P.vertices_) P.bounding_radius_ = std::max(P.bounding_radius_, v.norm());
  const PolyMoments pb = polyhedronMoments(P.vertices_, P.face_start_, P.face_index_);
  P.unit_.volume_m3 = pb.volume;
  P.unit_.mass_kg = pb.volume;
  P.unit_.com_m = pb.first / pb.volume;
  const Mat3 Cb = pb.second - pb.volume * P.unit_.com_m * P.unit_.com_m.transpose();
  P.unit_.inertia_kgm2 = Mat3::Identity() * Cb.trace() - Cb;
  computePrincipalFrame(P.unit_);
  return P;
}

ConvexPolyhedron ConvexPolyhedron::box(const Vec3& e) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i)
    pts.emplace_back((i & 1 ? 0.5 : -0.5) * e.x(), (i & 2 ? 0.5 : -0.5) * e.y(),
                     (i & 4 ? 0.5 : -0.5) * e.z());
  return fromPoints(pts, "box");
}

std::vector<int> ConvexPolyhedron::faceVertices(int f) const {
  return std::vector<int>(face_index_.begin() + face_start_[f],
                          face_index_.begin() + face_start_[f + 1]);
}

int ConvexPolyhedron::supportIndex(const Vec3& d) const {
  int best = 0;
  double bv = d.dot(vertices_[0]);
  for (int i = 1; i < static_cast<int>(vertices_.size()); ++i) {
    const double v = d.dot(vertices_[i]);
    if (v > bv) bv = v, best = i;
  }
  return best;
}

double ConvexPolyhedron::volumeEquivalentRadius() const {
  return std::cbrt(3.0 * volume() / (4.0 * M_PI));
}

MassProperties ConvexPolyhedron::massProperties(double rho) const {
  MassProperties mp = unit_;
  mp.mass_kg = rho * unit_.volume_m3;
  mp.inertia_kgm2 = rho * unit_.inertia_kgm2;
  mp.principal_moments_kgm2 = rho * unit_.principal_moments_kgm2;
  return mp;
}

bool ConvexPolyhedron::contains(const Vec3& p, double tol) const {
  for (size_t f = 0; f < face_normals_.size(); ++f)
    if (face_normals_[f].dot(p) - face_offsets_[f] > tol) return false;
  return true;
}

namespace {
std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
std::string extOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  return dot == std::string::npos ? "" : lower(path.substr(dot + 1));
}
}  // namespace

ConvexPolyhedron readPolyhedronFile(const std::string& path, double scale) {
  if (!(scale > 0) || !std::isfinite(scale))
    throw ShapeError(path + ": scale must be a positive factor from file units to metres");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ShapeError(path + ": is a folder, not a shape file (check the path)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ShapeError(path + ": cannot open the shape file (check the path)");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string ext = extOf(path);
  std::vector<Vec3> pts;
  auto parseLine = [&](const std::string& line, int lineno, size_t skip_tokens) {
    std::istringstream ls(line);
    std::string tok;
    for (size_t i = 0; i < skip_tokens; ++i) ls >> tok;
    double x, y, z;
    if (!(ls >> x >> y >> z))
      throw ShapeError(path + ":" + std::to_string(lineno) +
                       ": expected three numbers x y z on this line, got '" + line + "'");
    pts.emplace_back(x, y, z);
  };
  if (ext == "stl") {
    pts = parseStlCorners(path, data);
  } else if (ext == "obj") {
    std::istringstream ss(data);
    std::string line;
    int no = 0;
    while (std::getline(ss, line)) {
      ++no;
      if (line.size() > 1 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t'))
        parseLine(line, no, 1);
    }
  } else if (ext == "xyz" || ext == "txt" || ext == "csv") {
    std::istringstream ss(data);
    std::string line;
    int no = 0;
    while (std::getline(ss, line)) {
      ++no;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      for (auto& c : line)
        if (c == ',') c = ' ';
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      parseLine(line, no, 0);
    }
  } else {
    throw ShapeError(path + ": unknown shape file extension '." + ext +
                     "'; use .obj, .stl, or a vertex list .xyz/.txt/.csv");
  }
  if (pts.empty()) throw ShapeError(path + ": no vertices found");
  for (auto& p : pts) p *= scale;
  return ConvexPolyhedron::fromPoints(pts, path);
}

ConvexPolyhedron generateAngularGrain(const AngularGrainParams& p) {
  if (p.n_vertices < 4) throw ShapeError("angular grain: n_vertices must be >= 4");
  if (!(p.elongation > 0 && p.elongation <= 1))
    throw ShapeError("angular grain: elongation (b/a) must be in (0, 1]");
  if (!(p.flatness > 0 && p.flatness <= 1))
    throw ShapeError("angular grain: flatness (c/b) must be in (0, 1]");
  if (!(p.equivalent_diameter_m > 0))
    throw ShapeError("angular grain: equivalent_diameter_m must be positive");
  Rng rng(p.seed);
  // Minimum angular spacing: a fraction of the spacing of n evenly spread points, so vertices
  // do not cluster into sliver faces (dart throwing, relaxed if it stalls).
  double min_sep = 0.6 * std::sqrt(4.0 * M_PI / p.n_vertices);
  std::vector<Vec3> dirs;
  int tries = 0;
  while (static_cast<int>(dirs.size()) < p.n_vertices) {
    Vec3 d(rng.normal(), rng.normal(), rng.normal());
    if (d.norm() < 1e-12) continue;
    d.normalize();
    bool ok = true;
    for (const auto& e : dirs)
      if (std::acos(std::clamp(d.dot(e), -1.0, 1.0)) < min_sep) ok = false;
    if (ok) dirs.push_back(d);
    if (++tries > 2000) min_sep *= 0.9, tries = 0;
  }
  const Vec3 axes(1.0, p.elongation, p.elongation * p.flatness);
  std::vector<Vec3> pts;
  for (const auto& d : dirs) pts.push_back(d.cwiseProduct(axes));
  ConvexPolyhedron unit = ConvexPolyhedron::fromPoints(pts, "angular grain generator");
  const double target = M_PI * std::pow(p.equivalent_diameter_m, 3) / 6.0;
  const double s = std::cbrt(target / unit.volume());
  std::vector<Vec3> scaled;
  for (const auto& v : unit.vertices()) scaled.push_back(v * s);
  return ConvexPolyhedron::fromPoints(scaled, "angular grain generator");
}

}  // namespace interlock

namespace interlock {

void ConvexPolyhedron::serialize(binio::Writer& w) const {
  w.vec3s(vertices_);
  w.podVec(face_start_);
  w.podVec(face_index_);
  w.vec3s(face_normals_);
  w.podVec(face_offsets_);
  w.podVec(edges_);
  w.pod(bounding_radius_);
  w.pod(unit_.volume_m3), w.pod(unit_.mass_kg), w.vec3(unit_.com_m), w.mat3(unit_.inertia_kgm2);
  w.mat3(unit_.principal_axes), w.vec3(unit_.principal_moments_kgm2);
  w.vec3(input_from_body_.position_m);
  w.quat(input_from_body_.orientation);
}

ConvexPolyhedron ConvexPolyhedron::deserialize(binio::Reader& r) {
  ConvexPolyhedron P;
  P.vertices_ = r.vec3s();
  P.face_start_ = r.podVec<int>();
  P.face_index_ = r.podVec<int>();
  P.face_normals_ = r.vec3s();
  P.face_offsets_ = r.podVec<double>();
  P.edges_ = r.podVec<std::array<int, 2>>();
  P.bounding_radius_ = r.pod<double>();
  P.unit_.volume_m3 = r.pod<double>(), P.unit_.mass_kg = r.pod<double>(), P.unit_.com_m = r.vec3();
  P.unit_.inertia_kgm2 = r.mat3(), P.unit_.principal_axes = r.mat3();
  P.unit_.principal_moments_kgm2 = r.vec3();
  P.input_from_body_.position_m = r.vec3();
  P.input_from_body_.orientation = r.quat();
  // Structural consistency, so a damaged file cannot index out of range later.
  const int nv = static_cast<int>(P.vertices_.size()), nf = static_cast<int>(P.face_normals_.size());
  bool ok = nv >= 4 && nf >= 4 && P.face_start_.size() == static_cast<size_t>(nf) + 1 &&
            P.face_offsets_.size() == static_cast<size_t>(nf) && P.face_start_.front() == 0 &&
            P.face_start_.back() == static_cast<int>(P.face_index_.size()) && P.bounding_radius_ > 0;
  for (int k : P.face_index_) ok = ok && k >= 0 && k < nv;
  for (const auto& e : P.edges_) ok = ok && e[0] >= 0 && e[0] < nv && e[1] >= 0 && e[1] < nv;
  if (!ok) r.fail("polyhedron record is inconsistent (damaged file)");
  P.buildEdgeFaces();
  for (const auto& ef : P.edge_faces_) ok = ok && ef[0] >= 0 && ef[1] >= 0;
  if (!ok) r.fail("polyhedron record is inconsistent (an edge not shared by two faces: damaged file)");
  return P;
}

void ConvexPolyhedron::buildEdgeFaces() {
  std::map<std::pair<int, int>, std::array<int, 2>> at;
  for (size_t f = 0; f + 1 < face_start_.size(); ++f) {
    const int n = face_start_[f + 1] - face_start_[f];
    for (int k = 0; k < n; ++k) {
      int a = face_index_[face_start_[f] + k], b = face_index_[face_start_[f] + (k + 1) % n];
      if (a > b) std::swap(a, b);
      auto it = at.emplace(std::make_pair(a, b), std::array<int, 2>{-1, -1}).first;
      (it->second[0] < 0 ? it->second[0] : it->second[1]) = static_cast<int>(f);
    }
  }
  edge_faces_.clear();
  edge_geom_.clear();
  for (const auto& e : edges_) {
    const auto it = at.find({std::min(e[0], e[1]), std::max(e[0], e[1])});
    edge_faces_.push_back(it == at.end() ? std::array<int, 2>{-1, -1} : it->second);
    const auto& ef = edge_faces_.back();
    if (ef[0] < 0 || ef[1] < 0) continue;  // deserialize rejects such a record
    EdgeGeom g;
    const Vec3 &a = vertices_[e[0]], &b = vertices_[e[1]];
    g.mid = 0.5 * (a + b);
    g.vec = b - a;
    g.half = 0.5 * g.vec.norm();
    g.u = face_normals_[ef[0]];
    g.w = face_normals_[ef[1]];
    g.arc = g.w.cross(g.u);
    g.v0 = e[0];
    edge_geom_.push_back(g);
  }
  vertex_edge_start_.assign(vertices_.size() + 1, 0);
  for (const auto& e : edges_) ++vertex_edge_start_[e[0] + 1], ++vertex_edge_start_[e[1] + 1];
  for (size_t v = 0; v < vertices_.size(); ++v) vertex_edge_start_[v + 1] += vertex_edge_start_[v];
  vertex_edges_.assign(2 * edges_.size(), -1);
  std::vector<int> fill(vertex_edge_start_.begin(), vertex_edge_start_.end() - 1);
  for (int k = 0; k < static_cast<int>(edges_.size()); ++k)
    vertex_edges_[fill[edges_[k][0]]++] = k, vertex_edges_[fill[edges_[k][1]]++] = k;
}

}  // namespace interlock
