// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "contact/laws.hpp"
#include "contact/mesh_io.hpp"

using namespace interlock;
using namespace interlock::laws;

TEST(HertzDamping, CalibratedBetaReproducesTheRestitution) {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9}) EXPECT_NEAR(hertzRestitution(hertzDampingRatio(e)), e, 2e-3) << e;
  EXPECT_EQ(hertzDampingRatio(1.0), 0.0);
  // The linear-oscillator formula under-damps the Hertz law (more rebound than asked).
  EXPECT_GT(hertzRestitution(dampingRatio(0.2)), 0.3);
}

TEST(LinearSpringDashpot, CollisionTimeAndRestitutionAreExact) {
  // Integrate m x'' = -k x - c x' from x = 0, x' = -1 (analytically: a damped half-period).
  const auto p = NormalLinear::Params::fromCollisionTime(1e-4, 0.6, 2e-3);
  const double m = 2e-3, w = std::sqrt(p.k / m - std::pow(p.c / (2 * m), 2));
  EXPECT_NEAR(M_PI / w, 1e-4, 1e-12);
  EXPECT_NEAR(std::exp(-p.c / (2 * m) * M_PI / w), 0.6, 1e-12);
}

TEST(Mindlin, CoulombCapHoldsAndSpringKeepsItsLengthWhenTheContactTurns) {
  TangentialMindlin::History h;
  const Vec3 n = Vec3::UnitZ();
  // Stick: small displacement, elastic force opposite to it.
  Vec3 F = TangentialMindlin::force(h, n, Vec3(1e-3, 0, 0), 1e-3, 1e4, 0, 0.5, 10.0);
  EXPECT_NEAR(F.x(), -1e4 * 1e-6, 1e-15);
  // Slide: force capped at mu Fn, spring shortened to match.
  F = TangentialMindlin::force(h, n, Vec3(10, 0, 0), 1e-3, 1e4, 0, 0.5, 10.0);
  EXPECT_NEAR(F.norm(), 5.0, 1e-12);
  EXPECT_NEAR(h.xi.norm() * 1e4, 5.0, 1e-9);
  // The contact normal turns by 30 degrees: the stored spring moves into the new tangent plane
  // with its length kept.
  const double len = h.xi.norm();
  const Vec3 n2 = Quat(Eigen::AngleAxisd(M_PI / 6, Vec3::UnitY())) * n;
  TangentialMindlin::force(h, n2, Vec3::Zero(), 1e-3, 1e4, 0, 0.5, 10.0);
  EXPECT_NEAR(h.xi.norm(), len, 1e-15);
  EXPECT_NEAR(h.xi.dot(n2), 0.0, 1e-15);
}

TEST(RollingEPSD, SpringTorqueSaturatesAtMuRTimesRTimesFn) {
  RollingEPSD::History h;
  const Vec3 n = Vec3::UnitZ();
  const double R = 1e-3, Fn = 2.0, mu_r = 0.1;
  Vec3 M;
  for (int k = 0; k < 1000; ++k) M = RollingEPSD::torque(h, n, Vec3(5, 0, 0), 1e-4, 1e5, R, mu_r, 0.3, 1e-9, Fn);
  EXPECT_NEAR(M.norm(), mu_r * R * Fn, 1e-12);
  EXPECT_LT(M.x(), 0);  // resists the relative rolling
  // Twisting (about n) is not resisted by this part.
  RollingEPSD::History h2;
  EXPECT_NEAR(RollingEPSD::torque(h2, n, Vec3(0, 0, 5), 1e-4, 1e5, R, mu_r, 0.3, 1e-9, Fn).norm(), 0.0, 1e-15);
}

// The SJKR area is the circle where the undeformed surfaces intersect (LIGGGHTS' convention):
// for two spheres of radius R overlapping by delta, pi (R^2 - (R - delta/2)^2); on a plane,
// pi (2 R delta - delta^2). Both tend to 2 pi R* delta (R* = R/2 and R) as delta -> 0.
TEST(Cohesion, SjkrForceIsEnergyDensityTimesTheSurfacesIntersectionArea) {
  const double k = 1e5, R = 2e-3;
  for (double delta : {1e-7, 1e-6, 1e-5}) {
    const double two_spheres = M_PI * (R * R - std::pow(R - delta / 2, 2));
    const double on_plane = M_PI * (2 * R * delta - delta * delta);
    EXPECT_NEAR(CohesionSJKR::force(k, R / 2, delta), k * two_spheres, 0.3 * delta / R * k * two_spheres) << delta;
    EXPECT_NEAR(CohesionSJKR::force(k, R, delta), k * on_plane, 0.6 * delta / R * k * on_plane) << delta;
  }
}

TEST(TimeScales, RayleighTimeOfBenchmarkA) {
  // r = 2 mm, rho = 2875, G = 5e7, nu = 0.3: 5.15e-5 s (shared/peers/RESULTS.md).
  EXPECT_NEAR(rayleighTime(2e-3, 2875, 5e7, 0.3), 5.15e-5, 0.01e-5);
}

TEST(StlMesh, ClosedMeshLoadsOpenMeshAndWrongUnitsAreReported) {
  // A tetrahedron in millimetres, ASCII.
  const std::string p = ::testing::TempDir() + "tet.stl";
  {
    std::ofstream f(p);
    const double v[4][3] = {{0, 0, 0}, {100, 0, 0}, {0, 100, 0}, {0, 0, 100}};
    const int t[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    f << "solid tet\n";
    for (auto& tr : t) {
      f << "facet normal 0 0 0\nouter loop\n";
      for (int k = 0; k < 3; ++k) f << "vertex " << v[tr[k]][0] << " " << v[tr[k]][1] << " " << v[tr[k]][2] << "\n";
      f << "endloop\nendfacet\n";
    }
    f << "endsolid\n";
  }
  StlOptions o;
  o.scale = 1e-3;
  const TriangleMesh m = readStlMesh(p, o);
  EXPECT_EQ(m.vertices().size(), 4u);
  EXPECT_EQ(m.triangles().size(), 4u);
  try {
    readStlMesh(p);  // scale 1: 173 m across
    FAIL();
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("scale 1e-3"), std::string::npos) << e.what();
  }
  // Drop one facet: a hole.
  const std::string q = ::testing::TempDir() + "open.stl";
  {
    std::ifstream in(p);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto cut = all.find("facet", all.find("endfacet"));
    std::ofstream(q) << all.substr(0, cut) << "endsolid\n";
  }
  try {
    readStlMesh(q, o);
    FAIL();
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
  o.require_closed = false;
  EXPECT_EQ(readStlMesh(q, o).triangles().size(), 1u);
  o.require_closed = true;
  // Every face flipped: closed but inside-out. One face flipped: wound inconsistently.
  auto tetWith = [&](const std::string& name, bool flip_all, int flip_one) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream f(path);
    const double v[4][3] = {{0, 0, 0}, {100, 0, 0}, {0, 100, 0}, {0, 0, 100}};
    const int t[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    f << "solid tet\n";
    for (int i = 0; i < 4; ++i) {
      const bool flip = flip_all || i == flip_one;
      f << "facet normal 0 0 0\nouter loop\n";
      for (int k = 0; k < 3; ++k) {
        const int c = t[i][flip ? 2 - k : k];
        f << "vertex " << v[c][0] << " " << v[c][1] << " " << v[c][2] << "\n";
      }
      f << "endloop\nendfacet\n";
    }
    f << "endsolid\n";
    return path;
  };
  auto errorOf = [&](const std::string& path) {
    try {
      readStlMesh(path, o);
    } catch (const ShapeError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string inside_out = errorOf(tetWith("inside_out.stl", true, -1));
  EXPECT_NE(inside_out.find("inside_out.stl: mesh is inside-out (signed volume -0.000166"), std::string::npos) << inside_out;
  EXPECT_NE(inside_out.find("invert the face orientation"), std::string::npos) << inside_out;
  const std::string mixed = errorOf(tetWith("mixed.stl", false, 2));
  EXPECT_NE(mixed.find("mixed.stl: triangles are wound inconsistently"), std::string::npos) << mixed;
  EXPECT_EQ(errorOf(tetWith("good.stl", false, -1)), "");
}
