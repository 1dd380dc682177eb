// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// STL wall meshes (ASCII and binary) with validation.
#include <string>

#include "contact/mesh.hpp"

namespace interlock {

struct StlOptions {
  double scale = 1.0;          ///< file units to metres (1e-3 for millimetres)
  bool require_closed = true;  ///< every edge shared by exactly two triangles (no holes)
  double min_size_m = 1e-3;    ///< bounding-box diagonal limits after scaling: outside them the
  double max_size_m = 50.0;    ///< units are almost certainly wrong
};

/// Reads, welds (shared corners have identical coordinates in a well-formed STL) and validates.
/// Errors name the file, the triangle or edge, and the fix.
TriangleMesh readStlMesh(const std::string& path, const StlOptions& opt = {});

}  // namespace interlock
