// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/shape.hpp"

#include <limits>

namespace interlock {

const char* shapeKindName(ShapeKind k) {
  switch (k) {
    case ShapeKind::Sphere: return "sphere";
    case ShapeKind::TriSphere: return "trisphere";
    case ShapeKind::Polyhedron: return "polyhedron";
    case ShapeKind::Plane: return "plane";
    case ShapeKind::Triangle: return "triangle";
    default: return "?";
  }
}

double ShapeRef::boundingRadius() const {
  switch (kind) {
    case ShapeKind::Sphere: return as<Sphere>().boundingRadius();
    case ShapeKind::TriSphere: return as<TriSphere>().boundingRadius();
    case ShapeKind::Polyhedron: return as<ConvexPolyhedron>().boundingRadius();
    case ShapeKind::Triangle: return as<Triangle>().boundingRadius();
    default: return std::numeric_limits<double>::infinity();
  }
}

}  // namespace interlock
