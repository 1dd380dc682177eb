// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Pictures of a bed: a PNG cross-section and VTK files for ParaView.
#include <string>
#include <vector>

#include "integrate/world.hpp"

namespace interlock::bed {

/// 8-bit RGB image, row 0 at the top.
struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
  Image(int w_, int h_) : w(w_), h(h_), rgb(static_cast<size_t>(w_) * h_ * 3, 255) {}
  void set(int x, int y, const std::array<unsigned char, 3>& c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    std::copy(c.begin(), c.end(), rgb.begin() + (static_cast<size_t>(y) * w + x) * 3);
  }
};
/// PNG (8-bit RGB, uncompressed deflate blocks): no image library needed. Atomic write.
void writePng(const std::string& path, const Image& img);
/// Perceptually ordered colour map (viridis-like) for t in [0, 1].
std::array<unsigned char, 3> colourMap(double t);

enum class SectionColour { Packing, ContactForce };
/// Outline drawn over a section (e.g. the wheel rim): centre (x, z) and radius [m].
struct SectionCircle {
  double x_m, z_m, r_m;
};
/// Vertical cross-section of the grains at y = y0 over x in [x0, x1], z in [z0, z1], coloured
/// by local packing density (2-grain-size cells, 2 grain sizes thick) or by the grain's contact
/// force; a colour bar with its range is drawn on the right. Returns the value range used.
std::pair<double, double> writeSection(const std::string& path, const World& w, double y0, double x0,
                                       double x1, double z0, double z1, SectionColour colour,
                                       int width_px = 1000, const std::vector<SectionCircle>& circles = {});

/// VTK legacy files: <prefix>_spheres.vtk (sphere and tri-sphere sub-spheres as points with
/// radius, particle id, orientation quaternion, speed and contact force; render with Glyph →
/// Sphere scaled by radius), <prefix>_polyhedra.vtk (polyhedra as world-frame polygons with the
/// same cell data) and <prefix>_walls.vtk (mesh walls at their current pose). Returns the paths.
std::vector<std::string> writeVtk(const std::string& prefix, const World& w);

}  // namespace interlock::bed
