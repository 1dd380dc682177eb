// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The closed set of shapes the pair table dispatches on. A shape is referred to by a
/// (kind, pointer) handle, so the pair loop indexes a table instead of making virtual calls.
#include "shapes/polyhedron.hpp"
#include "shapes/sphere.hpp"
#include "shapes/trisphere.hpp"
#include "shapes/walls.hpp"

namespace interlock {

enum class ShapeKind : int { Sphere = 0, TriSphere, Polyhedron, Plane, Triangle, Count };
constexpr int kShapeKinds = static_cast<int>(ShapeKind::Count);
const char* shapeKindName(ShapeKind k);

/// Non-owning handle to one shape.
struct ShapeRef {
  ShapeKind kind;
  const void* ptr;
  ShapeRef(const Sphere& s) : kind(ShapeKind::Sphere), ptr(&s) {}
  ShapeRef(const TriSphere& s) : kind(ShapeKind::TriSphere), ptr(&s) {}
  ShapeRef(const ConvexPolyhedron& s) : kind(ShapeKind::Polyhedron), ptr(&s) {}
  ShapeRef(const Plane& s) : kind(ShapeKind::Plane), ptr(&s) {}
  ShapeRef(const Triangle& s) : kind(ShapeKind::Triangle), ptr(&s) {}
  template <class T>
  const T& as() const { return *static_cast<const T*>(ptr); }
  /// Bounding radius about the body origin [m]; infinite for a plane.
  double boundingRadius() const;
};

}  // namespace interlock

#include <variant>

namespace interlock {

/// Owning holder for any one shape (configs, pair files, test scenes).
struct AnyShape {
  std::variant<Sphere, TriSphere, ConvexPolyhedron, Plane, Triangle> v;
  template <class T>
  AnyShape(T s) : v(std::move(s)) {}
  ShapeRef ref() const {
    return std::visit([](const auto& s) { return ShapeRef(s); }, v);
  }
  ShapeKind kind() const { return ref().kind; }
};

}  // namespace interlock
