// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Bed measurements: packing density (solid volume fraction) in sampling windows, its profile
/// with depth, coordination number and the surface height map.
///
/// Two packing estimators, both from exact grain geometry:
///  - by centres: exact grain volumes of the grains whose centre lies in the window, over the
///    window volume. Exact for a periodic packing when the window spans whole unit cells; has
///    a boundary error of order (grain size / window size) otherwise.
///  - by sampling: the fraction of a regular grid of points in the window that lie inside some
///    grain (exact point-in-grain tests: sphere, tri-sphere sub-spheres, polyhedron faces).
///    Unbiased at any window position; its error falls with the grid spacing.
/// The bed procedure uses sampling (its windows cut through grains); tests check both against
/// lattice packings whose density is known in closed form.
#include <vector>

#include "integrate/world.hpp"

namespace interlock::bed {

struct Box3 {
  Vec3 lo, hi;
  double volume() const { return (hi - lo).prod(); }
  bool valid() const { return ((hi - lo).array() > 0).all(); }
};

/// Exact solid volume of particle i [m^3] (tri-sphere overlaps counted once).
double grainVolume(const World& w, int i);
/// Volume-equivalent diameter of particle i [m].
double grainEquivalentDiameter(const World& w, int i);
/// True if the world point p lies inside particle i.
bool grainContains(const World& w, int i, const Vec3& p_W);
/// Highest point of particle i (its support in +z) [m].
double grainTop(const World& w, int i);
/// Highest point of particle i on the vertical line through (x, y); -infinity if it misses.
double grainTopAt(const World& w, int i, double x, double y);

/// Finds the grain containing a point: grains binned by centre on a grid over a region.
class GrainLocator {
 public:
  GrainLocator(const World& w, const Box3& region);
  /// Index of a grain containing p (the lowest index if several overlap), or -1.
  int find(const Vec3& p) const;

 private:
  long lin(const Eigen::Array3i& c) const;
  const World& w_;
  Vec3 lo_;
  double h_;
  Eigen::Array3i dims_;
  std::vector<int> start_, items_;
};

double packingByCentres(const World& w, const Box3& window);
/// spacing_m: grid spacing of the sample points (e.g. d/10).
double packingBySampling(const World& w, const Box3& window, double spacing_m);

struct ProfileBin {
  double z_lo_m, z_hi_m, packing;
};
/// Packing by sampling in `bins` horizontal slabs of the region.
std::vector<ProfileBin> packingProfile(const World& w, const Box3& region, int bins, double spacing_m);

/// Surface height map on an nx x ny grid over [x0, x1] x [y0, y1]: at each cell centre, the
/// highest point of any grain on the vertical line through it (exact: sphere caps, tri-sphere
/// sub-spheres, polyhedron faces). Cells no grain covers (holes) take the mean of their filled
/// neighbours, repeated until all are filled; all-NaN if there are no grains.
struct HeightMap {
  double x0, x1, y0, y1;
  int nx, ny;
  std::vector<double> z;  ///< row-major, iy * nx + ix [m]
  double at(double x, double y) const;  ///< bilinear between cell centres, clamped at the edges
  double mean() const;
  double stddev() const;
  /// Mean over the cells whose centres lie in [xa, xb] x [ya, yb].
  double meanIn(double xa, double xb, double ya, double yb) const;
};
HeightMap heightMap(const World& w, double x0, double x1, double y0, double y1, int nx, int ny);

/// Mean grain-grain contacts per grain over the grains whose centres lie in the window.
double coordinationNumber(const World& w, const Box3& window);

}  // namespace interlock::bed
