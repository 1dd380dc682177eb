// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Seeded narrowphase scenes shared by the verification tests, the scorecard and the
/// benchmarks: random pairs in the DEM contact regime and hard cases built by construction.
#include <cstdint>
#include <string>
#include <vector>

#include "contact/narrowphase.hpp"

namespace interlock::scenes {

enum class PairType {
  PolyPoly, PolyTriangle, SpherePoly, SphereTriangle, SphereSphere, TriSpherePoly,
  EllipsoidEllipsoid, EllipsoidPoly, EllipsoidTriangle
};
const char* pairTypeName(PairType t);
std::vector<PairType> allPairTypes();

struct PairCase {
  PairType type;
  AnyShape a, b;
  Pose Xa, Xb;
  std::string tag;          ///< "contact", "deep", "far", or the hard-case name
  double size_m = 0;        ///< characteristic grain size (A's bounding radius)
};

struct RandomPairConfig {
  std::uint64_t seed = 1;
  double max_distance_from_origin_m = 1.0;  ///< pairs are placed up to this far out
  double contact_band = 0.02;               ///< |gap or overlap| within this fraction of size
  double deep_fraction = 0.1;               ///< share of deep overlaps (5-30 % of size)
};

/// `n` seeded random pairs of one type: angular grains of 3-8 mm (4-16 vertices, random
/// elongation and flatness), ellipsoids of the same sizes and aspect ranges, random orientations. Most sit within +-contact_band of touching
/// along a random approach direction; deep_fraction overlap deeply.
std::vector<PairCase> randomPairs(PairType type, int n, const RandomPairConfig& cfg);

/// Hard cases by construction: face-face, edge-edge, vertex-face, exact touch, grain against a
/// much larger triangle, cube-diagonal (three-way face tie); each also far from the origin.
std::vector<PairCase> hardCases();

/// Uniformly random unit quaternion (Shoemake) from the portable generator.
Quat randomRotation(std::uint64_t& state);

}  // namespace interlock::scenes
