// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/cli/contact_json.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "studies/io/json_file.hpp"

namespace interlock::cli {

namespace {
using nlohmann::json;

struct Placed {
  std::optional<AnyShape> shape;
  Pose X;  // pose of interlock's body frame (COM, principal axes) in the world
};

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

Vec3 vec3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) fail(where, "expected [x, y, z] (three numbers, metres)");
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) fail(where, "expected numbers, got " + j[k].dump());
    v[k] = j[k].get<double>();
  }
  if (!v.allFinite()) fail(where, "coordinates must be finite");
  return v;
}

Placed readBody(const json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "expected an object with \"vertices\" or \"sphere\"");
  Placed p;
  Pose X_in;  // pose of the input frame
  if (j.contains("position")) X_in.position_m = vec3(j["position"], where + ".position");
  if (j.contains("orientation")) {
    const json& q = j["orientation"];
    if (!q.is_array() || q.size() != 4)
      fail(where + ".orientation", "expected a unit quaternion [w, x, y, z]");
    double w[4];
    for (int k = 0; k < 4; ++k) {
      if (!q[k].is_number()) fail(where + ".orientation", "expected numbers");
      w[k] = q[k].get<double>();
    }
    Quat qq(w[0], w[1], w[2], w[3]);
    if (!(std::abs(qq.norm() - 1) < 1e-6))
      fail(where + ".orientation", "not a unit quaternion (norm " + std::to_string(qq.norm()) +
                                       "); normalise it");
    X_in.orientation = qq.normalized();
  }
  try {
    if (j.contains("sphere")) {
      const json& s = j["sphere"];
      if (!s.is_object() || !s.contains("radius") || !s["radius"].is_number())
        fail(where + ".sphere", "expected {\"radius\": r} with r in metres");
      p.shape = AnyShape(Sphere(s["radius"].get<double>()));
      p.X = X_in;
    } else if (j.contains("trisphere")) {
      const json& s = j["trisphere"];
      if (!s.is_object() || !s.contains("sub_radius") || !s.contains("spacing"))
        fail(where + ".trisphere", "expected {\"sub_radius\": r, \"spacing\": s} in metres");
      p.shape = AnyShape(TriSphere(s["sub_radius"].get<double>(), s["spacing"].get<double>()));
      p.X = X_in;
    } else if (j.contains("vertices")) {
      const json& vs = j["vertices"];
      if (!vs.is_array()) fail(where + ".vertices", "expected a list of [x, y, z]");
      std::vector<Vec3> pts;
      for (size_t i = 0; i < vs.size(); ++i)
        pts.push_back(vec3(vs[i], where + ".vertices[" + std::to_string(i) + "]"));
      ConvexPolyhedron P = ConvexPolyhedron::fromPoints(pts, where + ".vertices");
      // The given pose places the input frame; interlock's body frame sits at
      // inputFromBody within it.
      const Pose& Ib = P.inputFromBody();
      p.X.position_m = X_in.toWorld(Ib.position_m);
      p.X.orientation = (X_in.orientation * Ib.orientation).normalized();
      p.shape = AnyShape(std::move(P));
    } else {
      fail(where, "needs \"vertices\" (convex polyhedron), \"sphere\" or \"trisphere\"");
    }
  } catch (const ShapeError& e) {
    fail(where, e.what());
  }
  return p;
}
}  // namespace

std::string runContactJson(const std::string& path, Backend backend, bool generic) {
  json doc = studies::readJsonFile(path, "cannot open the pair file");
  if (!doc.is_object() || !doc.contains("pairs") || !doc["pairs"].is_array())
    throw std::runtime_error(path + ": expected {\"pairs\": [{\"a\": {...}, \"b\": {...}}, ...]}");
  json results = json::array();
  const json& pairs = doc["pairs"];
  for (size_t i = 0; i < pairs.size(); ++i) {
    const std::string where = path + ": pairs[" + std::to_string(i) + "]";
    const json& pj = pairs[i];
    if (!pj.is_object() || !pj.contains("a") || !pj.contains("b"))
      throw std::runtime_error(where + ": expected {\"a\": {...}, \"b\": {...}}");
    const Placed a = readBody(pj["a"], where + ".a");
    const Placed b = readBody(pj["b"], where + ".b");
    NarrowphaseOptions o;
    o.backend = backend;
    o.analytic = !generic;
    Manifold m;
    const Status st = collide(a.shape->ref(), a.X, b.shape->ref(), b.X, o, m);
    if (st != Status::Ok)
      throw std::runtime_error(where + ": backend " + backendName(backend) + " failed (" +
                               statusName(st) + "); try --backend sat or ccd-gjk-epa");
    json r;
    r["intersect"] = m.n > 0;
    int deepest = -1;
    for (int k = 0; k < m.n; ++k)
      if (deepest < 0 || m.c[k].depth_m > m.c[deepest].depth_m) deepest = k;
    auto arr = [](const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); };
    if (deepest >= 0) {
      r["depth"] = m.c[deepest].depth_m;
      r["normal"] = arr(m.c[deepest].normal);
      r["point"] = arr(m.c[deepest].point_m);
    } else {
      r["depth"] = 0.0;
      r["normal"] = json::array({0.0, 0.0, 0.0});
      r["point"] = json::array({0.0, 0.0, 0.0});
    }
    if (m.n > 1) {
      json all = json::array();
      for (int k = 0; k < m.n; ++k)
        all.push_back({{"sub_a", m.c[k].sub_a}, {"sub_b", m.c[k].sub_b},
                       {"depth", m.c[k].depth_m}, {"normal", arr(m.c[k].normal)},
                       {"point", arr(m.c[k].point_m)}});
      r["contacts"] = all;
    }
    results.push_back(r);
  }
  json out;
  out["backend"] = backendName(backend);
  out["results"] = results;
  return out.dump(1);
}

}  // namespace interlock::cli
