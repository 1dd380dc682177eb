// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/shape.hpp"

#include <limits>
#include <stdexcept>

namespace interlock {

const char* shapeKindName(ShapeKind k) {
  const int i = static_cast<int>(k);
  return i >= 0 && i < kShapeKinds ? kShapeKindNames[i] : "?";
}

ShapeKind shapeKindFromName(const std::string& name) {
  std::string all;
  for (int i = 0; i < kShapeKinds; ++i) {
    if (name == kShapeKindNames[i]) return static_cast<ShapeKind>(i);
    all += std::string(i ? ", " : "") + kShapeKindNames[i];
  }
  throw std::invalid_argument("unknown shape '" + name + "' (known: " + all + ")");
}

double ShapeRef::boundingRadius() const {
  switch (kind) {
    case ShapeKind::Sphere: return as<Sphere>().boundingRadius();
    case ShapeKind::TriSphere: return as<TriSphere>().boundingRadius();
    case ShapeKind::Polyhedron: return as<ConvexPolyhedron>().boundingRadius();
    case ShapeKind::Ellipsoid: return as<Ellipsoid>().boundingRadius();
    case ShapeKind::Triangle: return as<Triangle>().boundingRadius();
    case ShapeKind::Plane: return std::numeric_limits<double>::infinity();
    case ShapeKind::Count: break;
  }
  throw std::logic_error("boundingRadius: not a shape kind");
}

}  // namespace interlock
