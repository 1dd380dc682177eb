// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A small pile that keeps many wall contacts: 48 grains of all four kinds (spheres, tri-spheres,
// boxes, angular grains) thrown into an open box with a triangle-mesh ramp across one half of its
// floor. Used by the checkpoint-format regression test (test_world_checkpoint.cpp) and, compiled
// against an older build, to write its version-1 fixture (fixtures/make_world_v1_pile.cpp): the
// scene must stay the same for the fixture to mean anything.
#include <memory>
#include <random>
#include <vector>

#include "integrate/world.hpp"
#include "shapes/polyhedron.hpp"
#include "shapes/trisphere.hpp"

namespace interlock::testscenes {

inline std::unique_ptr<World> wallPile(int threads) {
  WorldConfig cfg;
  cfg.threads = threads;
  auto w = std::make_unique<World>(cfg);
  laws::Material mat;
  mat.E_Pa = 5e7, mat.nu = 0.3, mat.density_kgm3 = 1000, mat.restitution = 0.5, mat.friction = 0.5;
  const int m = w->addMaterial(mat);
  std::vector<int> shapes;
  shapes.push_back(w->addShape(Sphere(0.002)));
  shapes.push_back(w->addShape(TriSphere(0.0012, 0.0012)));
  shapes.push_back(w->addShape(ConvexPolyhedron::box(Vec3(0.003, 0.0035, 0.0025))));
  AngularGrainParams g;
  g.equivalent_diameter_m = 0.0035, g.elongation = 0.8, g.flatness = 0.8, g.seed = 3;
  shapes.push_back(w->addShape(generateAngularGrain(g)));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const double pitch = 0.0055, side = 4 * pitch + 0.004;
  for (int k = 0; k < 48; ++k) {  // a 4 x 4 x 3 lattice, thrown at the walls
    Pose X;
    X.position_m = Vec3(0.002 + pitch * (0.5 + k % 4), 0.002 + pitch * (0.5 + k / 4 % 4), 0.006 + pitch * (k / 16));
    X.orientation = Quat(Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
    w->addParticle(shapes[k % 4], m, X, 0.3 * Vec3(u(rng), u(rng), u(rng)) - Vec3(0, 0, 0.3));
  }
  auto plane = [&](const char* name, const Vec3& p, const Vec3& up) {
    PlaneWall pw;
    pw.name = name, pw.material = m;
    pw.X.position_m = p;
    pw.X.orientation = Quat::FromTwoVectors(Vec3::UnitZ(), up);  // up points into the box
    w->addPlane(pw);
  };
  plane("floor", Vec3::Zero(), Vec3::UnitZ());
  plane("x0", Vec3::Zero(), Vec3::UnitX());
  plane("x1", Vec3(side, 0, 0), -Vec3::UnitX());
  plane("y0", Vec3::Zero(), Vec3::UnitY());
  plane("y1", Vec3(0, side, 0), -Vec3::UnitY());
  // The ramp: a square over x in [0, side/2], falling from 4 mm at x = 0 to the floor, two
  // triangles facing up (counter-clockwise seen from above).
  std::vector<Vec3> v = {Vec3(0, 0, 0.004), Vec3(0.5 * side, 0, 0), Vec3(0.5 * side, side, 0), Vec3(0, side, 0.004)};
  std::vector<std::array<int, 3>> t = {{0, 1, 2}, {0, 2, 3}};
  MeshWall ramp;
  ramp.name = "ramp", ramp.material = m;
  ramp.mesh = std::make_shared<TriangleMesh>(std::move(v), std::move(t), "ramp");
  w->addMesh(ramp);
  w->setTimeStep(4e-6);
  return w;
}

}  // namespace interlock::testscenes
