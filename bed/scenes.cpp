// SPDX-License-Identifier: GPL-3.0-or-later
#include "bed/scenes.hpp"

#include <cmath>

#include "shapes/util/rng.hpp"

namespace interlock::scenes {

std::vector<GrainKind> grainKinds() {
  std::vector<GrainKind> v;
  for (int k = 0; k < kShapeKinds; ++k)
    if (isGrainKind(static_cast<ShapeKind>(k))) v.push_back(static_cast<ShapeKind>(k));
  return v;
}

std::string grainKindList() {
  const auto v = grainKinds();
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? (i + 1 == v.size() ? " or " : ", ") : "") + std::string(shapeKindName(v[i]));
  return s;
}

GrainKind grainKindFromName(const std::string& s) {
  for (GrainKind k : grainKinds())
    if (s == shapeKindName(k)) return k;
  throw std::invalid_argument("unknown shape '" + s + "': use " + grainKindList());
}

std::unique_ptr<World> makeSettleBox(const SettleBoxParams& p) {
  auto w = std::make_unique<World>(p.world);
  int shape;
  switch (p.kind) {
    case GrainKind::Sphere: shape = w->addShape(Sphere(p.size_m)); break;
    case GrainKind::TriSphere: shape = w->addShape(TriSphere::fromCircumscribedRadius(p.size_m)); break;
    case GrainKind::Polyhedron: shape = w->addShape(ConvexPolyhedron::box(Vec3::Constant(2 * p.size_m))); break;
    // Semi-axes (1, 0.75, 0.5) x size: elongation 0.75, flatness 0.67.
    case GrainKind::Ellipsoid: shape = w->addShape(Ellipsoid(p.size_m * Vec3(1.0, 0.75, 0.5))); break;
    case ShapeKind::Plane:
    case ShapeKind::Triangle:
    case ShapeKind::Count: throw std::invalid_argument("makeSettleBox: a wall is not a grain");
  }
  const double R = w->shape(shape).ref().boundingRadius();
  const double s = p.spacing_m > 0 ? p.spacing_m : 2.2 * R;
  const int mat = w->addMaterial(p.material);
  // Lattice: nx = ny, nz ~ 1.28 nx (benchmark A's 25 x 25 x 32 for 20,000).
  int nx = std::max(1, static_cast<int>(std::round(std::cbrt(p.particles / 1.28))));
  if (p.particles == 20000) nx = 25;
  const int nz = (p.particles + nx * nx - 1) / (nx * nx);
  const Vec3 L(nx * s, nx * s, nz * s + p.headroom_m);
  Rng rng(p.seed);
  int placed = 0;
  for (int k = 0; k < nz && placed < p.particles; ++k)
    for (int j = 0; j < nx && placed < p.particles; ++j)
      for (int i = 0; i < nx && placed < p.particles; ++i, ++placed) {
        Pose X;
        X.position_m = Vec3((i + 0.5) * s, (j + 0.5) * s, (k + 0.5) * s);
        if (p.kind != GrainKind::Sphere) {
          std::uint64_t st = rng.next();
          X.orientation = randomRotation(st);
        }
        const Vec3 v(rng.uniform(-p.vmax_m_s, p.vmax_m_s), rng.uniform(-p.vmax_m_s, p.vmax_m_s),
                     rng.uniform(-p.vmax_m_s, p.vmax_m_s));
        w->addParticle(shape, mat, X, v);
      }
  addBoxWalls(*w, L, mat, true);
  return w;
}

std::unique_ptr<World> makeRigidSlab(double L, double W, double T, double mu, double dt) {
  WorldConfig wc;
  wc.dt = dt;
  auto w = std::make_unique<World>(wc);
  const int slab = w->addMaterial(laws::Material{"slab", 1e8, 0.3, 1e4, 0.5, mu, 0, 0.3, 0});
  const int shape = w->addShape(ConvexPolyhedron::box(Vec3(L, W, T)));
  Pose X;
  X.position_m = Vec3(0.5 * L, 0.5 * W, 0.5 * T);
  w->setFixed(w->addParticle(shape, slab, X));
  return w;
}

void addBoxWalls(World& w, const Vec3& L, int mat, bool lid) {
  auto wall = [&](const Vec3& at, const Vec3& inward, const char* name) {
    PlaneWall pw;
    pw.name = name;
    pw.X.position_m = at;
    pw.X.orientation = Quat::FromTwoVectors(Vec3::UnitZ(), inward);
    pw.material = mat;
    w.addPlane(pw);
  };
  wall(Vec3(0, 0, 0), Vec3::UnitZ(), "floor");
  if (lid) wall(Vec3(0, 0, L.z()), -Vec3::UnitZ(), "lid");
  wall(Vec3(0, 0, 0), Vec3::UnitX(), "x0");
  wall(Vec3(L.x(), 0, 0), -Vec3::UnitX(), "x1");
  wall(Vec3(0, 0, 0), Vec3::UnitY(), "y0");
  wall(Vec3(0, L.y(), 0), -Vec3::UnitY(), "y1");
}

}  // namespace interlock::scenes
