// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Scene builders shared by tests, benchmarks and studies.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "contact/scenes.hpp"
#include "integrate/world.hpp"

namespace interlock::scenes {

/// A grain's shape kind: ShapeKind less the walls (one enum and one name table for both).
using GrainKind = ShapeKind;
/// "sphere" | "trisphere" | "polyhedron" | "ellipsoid"; throws std::invalid_argument naming them.
GrainKind grainKindFromName(const std::string& s);
/// The grain kinds, in ShapeKind's order (what `--shapes all` means).
std::vector<GrainKind> grainKinds();
/// "sphere, trisphere, polyhedron or ellipsoid", for messages.
std::string grainKindList();

/// A closed box of six plane walls with grains on a simple-cubic lattice and small random
/// velocities, falling under gravity: the settling benchmark (peers' benchmark A for spheres:
/// r = 2 mm, spacing 4.4 mm, 25 x 25 x 32 for 20,000; benchmark B for cubes of 4 mm, spacing 7.2 mm).
struct SettleBoxParams {
  GrainKind kind = GrainKind::Sphere;
  int particles = 20000;
  double size_m = 2e-3;         ///< sphere radius; tri-sphere circumscribed radius; cube half-edge
  double spacing_m = 0;         ///< lattice spacing; 0: 2.2 x bounding radius
  double headroom_m = 0.02;
  double vmax_m_s = 0.05;       ///< random initial velocity per component, +-vmax
  std::uint64_t seed = 12345;
  laws::Material material{"benchA", 1.3e8, 0.3, 2875, 0.5, 0.5, 0, 0.3, 0};
  WorldConfig world;
};
std::unique_ptr<World> makeSettleBox(const SettleBoxParams& p);

/// A rigid flat floor for wheel tests without grains: one fixed slab (a box polyhedron held in
/// place, top face at z = thickness). Its modulus is a grain's (E = 1e8 Pa), so a 110 N wheel
/// indents it by ~0.1 mm and its Mindlin tangential spring is not so stiff that the micro-slip
/// of a facetted rim saturates friction while rolling. Friction `mu` on its top.
std::unique_ptr<World> makeRigidSlab(double length_m, double width_m, double thickness_m, double mu, double dt_s);

/// Plane walls of the box [0, size]: floor, four sides and, if lid, a lid, all facing inward.
void addBoxWalls(World& w, const Vec3& size_m, int material, bool lid);

}  // namespace interlock::scenes
