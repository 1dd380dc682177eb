// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Parametric MER-like wheel as a triangle mesh, or a wheel read from STL.
///
/// Mesh frame: origin at the wheel centre, axis along y, rim at radius `radius_m` for
/// |y| <= width/2. Cleats are radial plates across the full width, `cleat_height_m` proud of the
/// rim; the optional tie-down patch is a recess of the rim (radius - depth) over an angular span
/// centred at angle 0 (+x, measured towards +z), with radial side walls. The mesh is a surface
/// for contact (rim, end caps, cleat tops, sides and ends), not a closed solid: cleat boxes pass
/// into the rim, which contact does not mind; `writeStl` exports it for other codes.
#include <cmath>
#include <memory>
#include <string>

#include "contact/mesh.hpp"

namespace interlock::wheel {

struct WheelGeometry {
  double radius_m = 0.13;        ///< rim radius; slip is defined with it
  double width_m = 0.16;
  int cleats = 31;               ///< radial cleats (0: smooth wheel)
  double cleat_height_m = 0.005;
  double cleat_thickness_m = 0.003;
  int segments = 144;            ///< facets around the rim (2.5 degrees)
  bool tie_down_patch = false;
  double tie_down_span_deg = 20;
  double tie_down_depth_m = 0.004;
  void validate(const std::string& where) const;
  /// Radius of the rim's vertices: the facetted rim (n flat facets) rolls like a circle of its
  /// mean pivot radius, R_v sin(pi/n)/(pi/n); putting the vertices at R_v = r (pi/n)/sin(pi/n)
  /// makes that equal to radius_m, so a rolling facetted wheel has no mean slip against the
  /// rig's v = r omega (otherwise 0.07 % at 48 facets, enough to saturate friction on a stiff
  /// floor).
  double vertexRadius() const { return radius_m * (M_PI / segments) / std::sin(M_PI / segments); }
  /// Largest distance of the surface from the axis [m] (cleat tips).
  double outerRadius() const { return radius_m + (cleats > 0 ? cleat_height_m : 0.0); }
};

std::shared_ptr<TriangleMesh> makeWheelMesh(const WheelGeometry& g);
/// ASCII STL of a mesh (in its own frame) — e.g. to give the same wheel to LIGGGHTS.
void writeStl(const std::string& path, const TriangleMesh& m, const std::string& name);

}  // namespace interlock::wheel
