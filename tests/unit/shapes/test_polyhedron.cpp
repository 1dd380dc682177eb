// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "shapes/hull2d.hpp"
#include "shapes/polyhedron.hpp"
#include "shapes/util/rng.hpp"

using namespace interlock;

namespace {
std::vector<Vec3> cubePoints(double a, const Quat& q = Quat::Identity(), const Vec3& t = Vec3::Zero()) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i)
    p.push_back(q * Vec3((i & 1 ? .5 : -.5) * a, (i & 2 ? .5 : -.5) * a, (i & 4 ? .5 : -.5) * a) + t);
  return p;
}
std::string tmpPath(const std::string& name) { return ::testing::TempDir() + name; }
}  // namespace

TEST(ConvexPolyhedron, CubeHullMergesCoplanarTrianglesIntoSixFaces) {
  const auto P = ConvexPolyhedron::fromPoints(cubePoints(4e-3));
  EXPECT_EQ(P.vertices().size(), 8u);
  EXPECT_EQ(P.numFaces(), 6);
  EXPECT_EQ(P.edges().size(), 12u);
  for (int f = 0; f < 6; ++f) EXPECT_EQ(P.faceVertices(f).size(), 4u);
}

TEST(ConvexPolyhedron, PointsInsideFacesAndEdgesAreNotVertices) {
  auto pts = cubePoints(2.0);
  pts.push_back(Vec3(1, 0, 0));      // face centre
  pts.push_back(Vec3(1, 1, 0));      // edge midpoint
  pts.push_back(Vec3(0.1, 0.2, 0));  // interior
  const auto P = ConvexPolyhedron::fromPoints(pts);
  EXPECT_EQ(P.vertices().size(), 8u);
  EXPECT_EQ(P.numFaces(), 6);
}

TEST(ConvexPolyhedron, CubeMassPropertiesMatchClosedFormInAnyInputFrame) {
  const double a = 4e-3, rho = 2875;
  const Quat q(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  const auto P = ConvexPolyhedron::fromPoints(cubePoints(a, q, Vec3(0.3, -0.2, 1.0)));
  const MassProperties mp = P.massProperties(rho);
  const double m = rho * a * a * a;
  EXPECT_NEAR(mp.volume_m3, a * a * a, 1e-12 * a * a * a);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mp.principal_moments_kgm2[i], m * a * a / 6, 1e-10 * m * a * a);
  EXPECT_NEAR(mp.com_m.norm(), 0.0, 1e-15);
  EXPECT_NEAR((P.inputFromBody().position_m - Vec3(0.3, -0.2, 1.0)).norm(), 0.0, 1e-14);
}

TEST(ConvexPolyhedron, RegularTetrahedronMatchesClosedForm) {
  // Regular tetrahedron of edge a: V = a^3 / (6 sqrt 2), every principal moment m a^2 / 20.
  const double s = 1e-3;
  const auto P = ConvexPolyhedron::fromPoints({{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}});
  const double a = 2 * std::sqrt(2.0) * s;
  const MassProperties mp = P.massProperties(1.0);
  EXPECT_NEAR(mp.volume_m3, a * a * a / (6 * std::sqrt(2.0)), 1e-12 * mp.volume_m3);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(mp.principal_moments_kgm2[i], mp.mass_kg * a * a / 20, 1e-10 * mp.mass_kg * a * a);
  EXPECT_EQ(P.numFaces(), 4);
}

TEST(ConvexPolyhedron, BodyFrameIsPrincipalAboutTheCentreOfMass) {
  AngularGrainParams gp;
  gp.n_vertices = 11;
  gp.elongation = 0.6;
  gp.flatness = 0.7;
  gp.seed = 3;
  const auto P = generateAngularGrain(gp);
  const MassProperties mp = P.massProperties(1.0);
  EXPECT_LT(mp.com_m.norm(), 1e-15);
  const double I = mp.inertia_kgm2.norm();
  EXPECT_LT(std::abs(mp.inertia_kgm2(0, 1)) + std::abs(mp.inertia_kgm2(0, 2)) + std::abs(mp.inertia_kgm2(1, 2)),
            1e-12 * I);
}

TEST(ConvexPolyhedron, MassPropertiesAgreeWithMonteCarlo) {
  AngularGrainParams gp;
  gp.n_vertices = 9;
  gp.elongation = 0.7;
  gp.flatness = 0.8;
  gp.seed = 11;
  const auto P = generateAngularGrain(gp);
  const double R = P.boundingRadius(), box = 8 * R * R * R;
  Rng rng(5);
  const int n = 1'000'000;
  double hits = 0, izz = 0, izz2 = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 x(rng.uniform(-R, R), rng.uniform(-R, R), rng.uniform(-R, R));
    if (!P.contains(x)) continue;
    hits += 1;
    const double j = x.x() * x.x() + x.y() * x.y();
    izz += j;
    izz2 += j * j;
  }
  const double p = hits / n;
  const MassProperties mp = P.massProperties(1.0);
  EXPECT_NEAR(mp.volume_m3, box * p, 5 * box * std::sqrt(p * (1 - p) / n));
  const double mean = izz / n, se = std::sqrt((izz2 / n - mean * mean) / n);
  EXPECT_NEAR(mp.inertia_kgm2(2, 2), box * mean, 5 * box * se);
}

TEST(ConvexPolyhedron, DegenerateInputIsRejectedWithAReason) {
  auto msg = [](const std::vector<Vec3>& p) {
    try {
      ConvexPolyhedron::fromPoints(p, "test.xyz");
    } catch (const ShapeError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).find("at least 4"), std::string::npos);
  EXPECT_NE(msg({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}).find("coplanar"), std::string::npos);
  EXPECT_NE(msg({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}).find("collinear"), std::string::npos);
  EXPECT_NE(msg({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, NAN}}).find("NaN"), std::string::npos);
  EXPECT_NE(msg({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1e-7}}).find("coplanar"), std::string::npos);
  EXPECT_NE(msg({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).find("test.xyz"), std::string::npos);
}

TEST(ShapeFiles, ObjStlAndVertexListsGiveTheSameCube) {
  const double a = 4.0;  // millimetres in the files, scale 1e-3
  const auto pts = cubePoints(a);
  {
    std::ofstream f(tmpPath("cube.obj"));
    for (const auto& p : pts) f << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    f << "f 1 2 3\n";
  }
  {
    std::ofstream f(tmpPath("cube.xyz"));
    f << "# cube\n";
    for (const auto& p : pts) f << p.x() << ", " << p.y() << ", " << p.z() << "\n";
  }
  {
    std::ofstream f(tmpPath("cube_ascii.stl"));
    f << "solid cube\n";
    for (int t = 0; t < 4; ++t) {
      f << " facet normal 0 0 1\n  outer loop\n";
      for (int k = 0; k < 3; ++k) {
        const auto& p = pts[(2 * t + k) % 8];
        f << "   vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
      }
      f << "  endloop\n endfacet\n";
    }
    f << "endsolid cube\n";
  }
  {
    std::ofstream f(tmpPath("cube_bin.stl"), std::ios::binary);
    char header[80] = {};
    f.write(header, 80);
    const std::uint32_t n = 4;
    f.write(reinterpret_cast<const char*>(&n), 4);
    for (int t = 0; t < 4; ++t) {
      float buf[12] = {0, 0, 1};
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) buf[3 + 3 * k + c] = static_cast<float>(pts[(2 * t + k) % 8][c]);
      f.write(reinterpret_cast<const char*>(buf), 48);
      const std::uint16_t attr = 0;
      f.write(reinterpret_cast<const char*>(&attr), 2);
    }
  }
  for (const char* name : {"cube.obj", "cube.xyz", "cube_ascii.stl", "cube_bin.stl"}) {
    const auto P = readPolyhedronFile(tmpPath(name), 1e-3);
    EXPECT_NEAR(P.volume(), 64e-9, 1e-15) << name;
  }
}

TEST(ShapeFiles, BadFilesNameTheFileTheLineAndTheFix) {
  {
    std::ofstream f(tmpPath("bad.xyz"));
    f << "0 0 0\n1 0 0\n0 1 zero\n";
  }
  try {
    readPolyhedronFile(tmpPath("bad.xyz"));
    FAIL() << "no error";
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.xyz:3"), std::string::npos) << e.what();
  }
  {
    std::ofstream f(tmpPath("trunc.stl"), std::ios::binary);
    char header[80] = {};
    f.write(header, 80);
    const std::uint32_t n = 10;
    f.write(reinterpret_cast<const char*>(&n), 4);
  }
  try {
    readPolyhedronFile(tmpPath("trunc.stl"));
    FAIL() << "no error";
  } catch (const ShapeError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readPolyhedronFile(tmpPath("missing.obj")), ShapeError);
  EXPECT_THROW(readPolyhedronFile(tmpPath("bad.ply")), ShapeError);
}

TEST(AngularGrain, SameSeedSameGrainAndRequestedSize) {
  AngularGrainParams gp;
  gp.n_vertices = 14;
  gp.elongation = 0.8;
  gp.flatness = 0.6;
  gp.equivalent_diameter_m = 5e-3;
  gp.seed = 42;
  const auto A = generateAngularGrain(gp), B = generateAngularGrain(gp);
  ASSERT_EQ(A.vertices().size(), B.vertices().size());
  for (size_t i = 0; i < A.vertices().size(); ++i) EXPECT_EQ(A.vertices()[i], B.vertices()[i]);
  EXPECT_EQ(A.vertices().size(), 14u);  // points on an ellipsoid are all extreme
  EXPECT_NEAR(A.volume(), M_PI * 125e-9 / 6, 1e-12 * A.volume());
  gp.seed = 43;
  EXPECT_NE(generateAngularGrain(gp).vertices()[0], A.vertices()[0]);
}

TEST(AngularGrain, ElongationAndFlatnessShapeThePrincipalExtents) {
  AngularGrainParams gp;
  gp.n_vertices = 16;
  gp.elongation = 0.5;
  gp.flatness = 0.5;
  gp.seed = 8;
  const auto P = generateAngularGrain(gp);
  Vec3 ext = Vec3::Zero();
  for (const auto& v : P.vertices()) ext = ext.cwiseMax(v.cwiseAbs());
  std::sort(ext.data(), ext.data() + 3);
  // Extents along principal axes track the ellipsoid axes 1 : 0.5 : 0.25 (loosely: the hull of
  // 16 points is not an ellipsoid).
  EXPECT_LT(ext[0] / ext[2], 0.45);
  EXPECT_GT(ext[1] / ext[2], 0.3);
  EXPECT_LT(ext[1] / ext[2], 0.75);
}

// The planar hull orders its points by (x, y) before the monotone chain. A contact feature's few
// points are sorted by a hand insertion sort (shapes/hull2d.cpp), which must give std::sort's
// order to the index, ties included, or a polyhedron contact point could move by a rounding
// between builds. Points on a coarse grid make ties and duplicates common.
TEST(Hull2d, SmallSetsGiveTheIndicesOfAStableSortAndLargeSetsTheSameHull) {
  using geom2::Vec2;
  auto reference = [](const std::vector<Vec2>& q, double tol) {
    std::vector<int> order(q.size());
    for (size_t i = 0; i < q.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return q[a].x() < q[b].x() || (q[a].x() == q[b].x() && q[a].y() < q[b].y());
    });
    if (order.size() < 3) return order;
    auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
      return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<int> h(2 * order.size());
    int k = 0;
    for (int i : order) {
      while (k >= 2 && cross(q[h[k - 2]], q[h[k - 1]], q[i]) <= tol) --k;
      h[k++] = i;
    }
    for (int j = static_cast<int>(order.size()) - 2, t = k + 1; j >= 0; --j) {
      while (k >= t && cross(q[h[k - 2]], q[h[k - 1]], q[order[j]]) <= tol) --k;
      h[k++] = order[j];
    }
    h.resize(std::max(0, k - 1));
    return h;
  };
  Rng rng(7);
  int small_sets = 0;  // of 3 or more points: on 16 grid nodes, nearly all hold ties in x
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = 1 + trial % 40;
    std::vector<Vec2> q;
    for (int i = 0; i < n; ++i) q.emplace_back(std::floor(rng.uniform(0, 4)), std::floor(rng.uniform(0, 4)));
    const std::vector<int> got = geom2::convexHull(q, 1e-12), want = reference(q, 1e-12);
    if (n <= 16) {
      EXPECT_EQ(got, want) << "n " << n << " trial " << trial;
      small_sets += n >= 3;
    } else {
      // std::sort is not stable above 16 points: duplicates may trade indices, never places.
      ASSERT_EQ(got.size(), want.size()) << "n " << n;
      for (size_t k = 0; k < got.size(); ++k) EXPECT_EQ(q[got[k]], q[want[k]]) << "n " << n << " vertex " << k;
    }
  }
  EXPECT_GT(small_sets, 1000);
}
