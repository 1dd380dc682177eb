// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/scenes.hpp"

#include <cmath>

#include "contact/convex_body.hpp"
#include "shapes/util/rng.hpp"

namespace interlock::scenes {

const char* pairTypeName(PairType t) {
  switch (t) {
    case PairType::PolyPoly: return "poly-poly";
    case PairType::PolyTriangle: return "poly-triangle";
    case PairType::SpherePoly: return "sphere-poly";
    case PairType::SphereTriangle: return "sphere-triangle";
    case PairType::SphereSphere: return "sphere-sphere";
    case PairType::TriSpherePoly: return "trisphere-poly";
    case PairType::EllipsoidEllipsoid: return "ellipsoid-ellipsoid";
    case PairType::EllipsoidPoly: return "ellipsoid-poly";
    case PairType::EllipsoidTriangle: return "ellipsoid-triangle";
  }
  return "?";
}
std::vector<PairType> allPairTypes() {
  return {PairType::PolyPoly,           PairType::PolyTriangle,  PairType::SpherePoly,
          PairType::SphereTriangle,     PairType::SphereSphere,  PairType::TriSpherePoly,
          PairType::EllipsoidEllipsoid, PairType::EllipsoidPoly, PairType::EllipsoidTriangle};
}

namespace {
Quat rotationFrom(Rng& rng) {
  // Shoemake (1992): uniform on SO(3).
  const double u1 = rng.uniform(), u2 = 2 * M_PI * rng.uniform(), u3 = 2 * M_PI * rng.uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)).normalized();
}
Vec3 unitVector(Rng& rng) {
  Vec3 d;
  do d = Vec3(rng.normal(), rng.normal(), rng.normal());
  while (d.norm() < 1e-9);
  return d.normalized();
}
ConvexPolyhedron grain(Rng& rng) {
  AngularGrainParams p;
  p.n_vertices = 4 + static_cast<int>(rng.uniform() * 13);  // 4..16
  p.elongation = rng.uniform(0.5, 1.0);
  p.flatness = rng.uniform(0.5, 1.0);
  p.equivalent_diameter_m = rng.uniform(3e-3, 8e-3);
  p.seed = rng.next();
  return generateAngularGrain(p);
}
Ellipsoid ellipsoidGrain(Rng& rng) {
  return Ellipsoid::fromEquivalentDiameter(rng.uniform(3e-3, 8e-3), rng.uniform(0.5, 1.0), rng.uniform(0.5, 1.0));
}
Triangle triangleOfSize(Rng& rng, double size) {
  Triangle t;
  // A random, reasonably shaped triangle about its centroid.
  for (int k = 0; k < 3; ++k) {
    const double phi = 2 * M_PI * k / 3 + rng.uniform(-0.5, 0.5);
    t.v[k] = size * rng.uniform(0.6, 1.0) * Vec3(std::cos(phi), std::sin(phi), 0);
  }
  const Vec3 c = (t.v[0] + t.v[1] + t.v[2]) / 3.0;
  for (auto& v : t.v) v -= c;
  return t;
}
bool exactHit(const PairCase& pc) {
  if (pc.a.kind() == ShapeKind::Ellipsoid || pc.b.kind() == ShapeKind::Ellipsoid) {
    // No exact SAT for a curved body: the placement uses the production query. It only has to
    // put the pair near touching (the scorecard's reference is computed once per pair, apart).
    Manifold m;
    collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, NarrowphaseOptions{}, m);
    return m.n > 0;
  }
  NarrowphaseOptions o;
  o.backend = Backend::Sat;
  o.analytic = true;
  Manifold m;
  collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, o, m);
  return m.n > 0;
}
}  // namespace

Quat randomRotation(std::uint64_t& state) {
  Rng r(state);
  const Quat q = rotationFrom(r);
  state = r.state;
  return q;
}

std::vector<PairCase> randomPairs(PairType type, int n, const RandomPairConfig& cfg) {
  Rng rng(cfg.seed * 1000003ull + static_cast<std::uint64_t>(type));
  std::vector<PairCase> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    auto makeA = [&]() -> AnyShape {
      switch (type) {
        case PairType::SpherePoly:
        case PairType::SphereTriangle:
        case PairType::SphereSphere: return Sphere(0.5 * rng.uniform(3e-3, 8e-3));
        case PairType::TriSpherePoly:
          return TriSphere::fromCircumscribedRadius(0.5 * rng.uniform(3e-3, 8e-3),
                                                    rng.uniform(0.6, 1.6));
        case PairType::EllipsoidEllipsoid:
        case PairType::EllipsoidPoly:
        case PairType::EllipsoidTriangle: return ellipsoidGrain(rng);
        case PairType::PolyPoly:
        case PairType::PolyTriangle: return grain(rng);
      }
      throw std::logic_error("randomPairs: unknown pair type");
    };
    AnyShape a = makeA();
    const double size = a.ref().boundingRadius();
    auto makeB = [&]() -> AnyShape {
      switch (type) {
        case PairType::PolyTriangle:
        case PairType::EllipsoidTriangle:
        case PairType::SphereTriangle: return triangleOfSize(rng, size * rng.uniform(1.0, 3.0));
        case PairType::SphereSphere: return Sphere(0.5 * rng.uniform(3e-3, 8e-3));
        case PairType::EllipsoidEllipsoid: return ellipsoidGrain(rng);
        case PairType::PolyPoly:
        case PairType::SpherePoly:
        case PairType::TriSpherePoly:
        case PairType::EllipsoidPoly: return grain(rng);
      }
      throw std::logic_error("randomPairs: unknown pair type");
    };
    AnyShape b = makeB();
    Pose Xa, Xb;
    Xa.position_m = unitVector(rng) * cfg.max_distance_from_origin_m * std::cbrt(rng.uniform());
    Xa.orientation = rotationFrom(rng);
    Xb.orientation = rotationFrom(rng);
    const Vec3 u = unitVector(rng);
    PairCase pc{type, a, b, Xa, Xb, "contact", size};
    // Bisection for the touching distance along u (the hit set along a ray is an interval).
    double lo = 0, hi = size + b.ref().boundingRadius();
    for (int it = 0; it < 64; ++it) {
      const double mid = 0.5 * (lo + hi);
      pc.Xb.position_m = Xa.position_m + mid * u;
      (exactHit(pc) ? lo : hi) = mid;
    }
    double t = 0.5 * (lo + hi);
    if (rng.uniform() < cfg.deep_fraction) {
      t -= rng.uniform(0.05, 0.3) * size;
      pc.tag = "deep";
    } else {
      t += rng.uniform(-cfg.contact_band, cfg.contact_band) * size;
    }
    pc.Xb.position_m = Xa.position_m + t * u;
    out.push_back(std::move(pc));
  }
  return out;
}

std::vector<PairCase> hardCases() {
  std::vector<PairCase> out;
  const double s = 1.0 / 256.0;  // 3.9 mm edge, a power of two: exact-touch cases stay exact
  const ConvexPolyhedron cube = ConvexPolyhedron::box(Vec3(s, s, s));
  const double R = cube.boundingRadius();
  auto add = [&](PairType t, AnyShape a, AnyShape b, Pose Xa, Pose Xb, std::string tag) {
    out.push_back(PairCase{t, std::move(a), std::move(b), Xa, Xb, std::move(tag), R});
  };
  for (int far = 0; far < 2; ++far) {
    const Vec3 o = far ? Vec3(0.75, -0.5, 0.5) : Vec3::Zero();  // ~1 m from the origin
    const std::string sfx = far ? "-far" : "";
    Pose A, B;
    A.position_m = o;
    // Face-face, offset sideways, 1 % overlap.
    B.position_m = o + Vec3(0.99 * s, 0.3 * s, -0.2 * s);
    add(PairType::PolyPoly, cube, cube, A, B, "face-face" + sfx);
    // Exact touch, face on face.
    B.position_m = o + Vec3(s, 0, 0);
    add(PairType::PolyPoly, cube, cube, A, B, "exact-touch" + sfx);
    // Edge-edge: A rotated 45 deg about y, B 45 deg about x, stacked along z.
    {
      Pose Ae = A, Be;
      Ae.orientation = Quat(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitY()));
      Be.orientation = Quat(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitX()));
      Be.position_m = o + Vec3(0, 0, s * std::sqrt(2.0) * 0.99);
      add(PairType::PolyPoly, cube, cube, Ae, Be, "edge-edge" + sfx);
    }
    // Vertex-face: B's body diagonal along -z pointing into A's top face.
    {
      Pose Bv;
      Bv.orientation = Quat::FromTwoVectors(Vec3(1, 1, 1).normalized(), Vec3::UnitZ());
      Bv.position_m = o + Vec3(0.1 * s, -0.05 * s, 0.5 * s + 0.5 * std::sqrt(3.0) * s - 0.01 * s);
      add(PairType::PolyPoly, cube, cube, A, Bv, "vertex-face" + sfx);
    }
    // Cube-diagonal: aligned cubes displaced along (1,1,1): three face normals tie.
    B.position_m = o + Vec3(1, 1, 1) * (0.99 * s);
    add(PairType::PolyPoly, cube, cube, A, B, "cube-diagonal" + sfx);
    // Grain against a triangle 250 times its size, 1 % overlap.
    {
      Triangle big{{Vec3(-0.5, -0.3, 0), Vec3(0.6, -0.4, 0), Vec3(0.1, 0.7, 0)}};
      Pose T;
      T.position_m = o + Vec3(0, 0, -0.5 * s + 0.01 * s);
      add(PairType::PolyTriangle, cube, big, A, T, "large-triangle" + sfx);
      add(PairType::SphereTriangle, Sphere(0.5 * s), big, A, T, "large-triangle" + sfx);
    }
    // Sphere on a polyhedron edge and vertex.
    {
      Pose Se;
      Se.position_m = o + Vec3(0.5 * s, 0.5 * s, 0) + Vec3(1, 1, 0).normalized() * (0.99 * s);
      add(PairType::SpherePoly, Sphere(s), cube, Se, A, "sphere-edge" + sfx);
      Se.position_m = o + Vec3(0.5 * s, 0.5 * s, 0.5 * s) + Vec3(1, 1, 1).normalized() * (0.99 * s);
      add(PairType::SpherePoly, Sphere(s), cube, Se, A, "sphere-vertex" + sfx);
    }
  }
  return out;
}

}  // namespace interlock::scenes
