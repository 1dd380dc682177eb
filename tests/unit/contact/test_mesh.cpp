// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>

#include "contact/analytic.hpp"
#include "contact/mesh.hpp"
#include "shapes/util/rng.hpp"

using namespace interlock;

namespace {
// Square [-L, L]^2 at z = 0 split into a fan of 8 triangles around the centre vertex.
TriangleMesh fanSquare(double L) {
  std::vector<Vec3> v = {Vec3(0, 0, 0)};
  for (int k = 0; k < 8; ++k) {
    const double phi = k * M_PI / 4;
    const double s = L / std::max(std::abs(std::cos(phi)), std::abs(std::sin(phi)));
    v.push_back(Vec3(s * std::cos(phi), s * std::sin(phi), 0));
  }
  std::vector<std::array<int, 3>> t;
  for (int k = 0; k < 8; ++k) t.push_back({0, 1 + k, 1 + (k + 1) % 8});
  return TriangleMesh(v, t, "fan");
}
}  // namespace

TEST(MeshContact, SphereOverASharedEdgeOrVertexOfAFlatMeshCountsOnce) {
  const TriangleMesh mesh = fanSquare(0.05);
  const Sphere s(2e-3);
  for (const Vec3& xy : {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0.01, 0.01, 0), Vec3(0.013, 0.004, 0)}) {
    Pose Xs;
    Xs.position_m = xy + Vec3(0, 0, 1.9e-3);
    std::vector<Contact> out;
    ASSERT_EQ(collideMesh(ShapeRef(s), Xs, mesh, Pose{}, {}, out), Status::Ok);
    ASSERT_EQ(out.size(), 1u) << "at " << xy.transpose();
    EXPECT_NEAR(out[0].depth_m, 0.1e-3, 1e-15);
    EXPECT_NEAR(out[0].normal.z(), -1.0, 1e-12);
  }
}

TEST(MeshContact, SphereInAConcaveCornerTouchesBothWalls) {
  // Floor z = 0 and wall x = 0 (normal +x), as where a cleat meets the rim.
  std::vector<Vec3> v = {{0, -1, 0}, {1, -1, 0}, {1, 1, 0}, {0, 1, 0}, {0, -1, 1}, {0, 1, 1}};
  std::vector<std::array<int, 3>> t = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  const TriangleMesh mesh(v, t, "corner");
  const Sphere s(2e-3);
  Pose Xs;
  Xs.position_m = Vec3(1.9e-3, 0, 1.9e-3);
  std::vector<Contact> out;
  collideMesh(ShapeRef(s), Xs, mesh, Pose{}, {}, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(std::abs(out[0].normal.dot(out[1].normal)), 0.0, 1e-12);
}

TEST(MeshContact, GridCandidatesEqualBruteForce) {
  // A tessellated cylinder (wheel-like) and random balls: the grid must find every triangle a
  // brute-force sphere-triangle test finds.
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  const int n = 72;
  const double R = 0.13, W = 0.16;
  for (int k = 0; k < n; ++k) {
    const double phi = 2 * M_PI * k / n;
    v.push_back(Vec3(R * std::cos(phi), -W / 2, R * std::sin(phi)));
    v.push_back(Vec3(R * std::cos(phi), W / 2, R * std::sin(phi)));
  }
  for (int k = 0; k < n; ++k) {
    const int a = 2 * k, b = 2 * k + 1, c = 2 * ((k + 1) % n), d = 2 * ((k + 1) % n) + 1;
    t.push_back({a, c, b});
    t.push_back({b, c, d});
  }
  const TriangleMesh mesh(v, t, "cylinder");
  Rng rng(4);
  for (int q = 0; q < 300; ++q) {
    const Vec3 c(rng.uniform(-0.15, 0.15), rng.uniform(-0.1, 0.1), rng.uniform(-0.15, 0.15));
    const double r = rng.uniform(0.002, 0.02);
    std::vector<int> got;
    mesh.candidates(c, r, got);
    std::vector<int> want;
    for (int i = 0; i < static_cast<int>(t.size()); ++i) {
      const Triangle tr = mesh.triangle(i);
      int f;
      if ((analytic::closestPointOnTriangle(c, tr.v[0], tr.v[1], tr.v[2], f) - c).norm() <= r)
        want.push_back(i);
    }
    EXPECT_EQ(got, want);
  }
}

TEST(MeshContact, DegenerateTriangleIsRejected) {
  std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_THROW(TriangleMesh(v, {{0, 1, 2}}, "wheel.stl"), ShapeError);
  EXPECT_THROW(TriangleMesh(v, {{0, 1, 5}}, "wheel.stl"), ShapeError);
}
