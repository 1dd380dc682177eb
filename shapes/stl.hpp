// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// STL parsing shared by grain-shape files and wall meshes.
#include <string>
#include <vector>

#include "shapes/types.hpp"

namespace interlock {

/// Triangle corners of an ASCII or binary STL held in `data` (three per triangle, file units).
/// Errors (ShapeError) name `path`, the line or the count, and the fix.
std::vector<Vec3> parseStlCorners(const std::string& path, const std::string& data);

}  // namespace interlock
