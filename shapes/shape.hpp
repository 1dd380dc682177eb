// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The closed set of shapes the pair table dispatches on. A shape is referred to by a
/// (kind, pointer) handle, so the pair loop indexes a table instead of making virtual calls.
///
/// Exhaustiveness: the project builds with -Werror=switch, and no switch over ShapeKind has a
/// `default:`, so a new kind that some switch forgets is a compile error there; kShapeKindNames
/// and AnyShape's variant are held to the enum's length by static_asserts. Adding a shape: its
/// value type here (support, bounding radius, exact mass properties), its kind, name and
/// variant alternative below, its overloads in grain.hpp (what a placed grain answers: radii,
/// containment, top, drawing, save/load), its narrowphase registration, then whatever the
/// compiler and the pair table's completeness test (tests/unit/contact/test_pair_table.cpp) ask for.
#include <array>
#include <string>

#include "shapes/ellipsoid.hpp"
#include "shapes/polyhedron.hpp"
#include "shapes/sphere.hpp"
#include "shapes/trisphere.hpp"
#include "shapes/walls.hpp"

namespace interlock {

/// Grain kinds first, then walls. The numbers are stored in checkpoints and bed files: append new
/// grain kinds before Plane only together with a file version bump (walls are never stored).
enum class ShapeKind : int { Sphere = 0, TriSphere, Polyhedron, Ellipsoid, Plane, Triangle, Count };
constexpr int kShapeKinds = static_cast<int>(ShapeKind::Count);
/// One name per kind, parsed and printed from this table alone.
inline constexpr std::array<const char*, kShapeKinds> kShapeKindNames{
    "sphere", "trisphere", "polyhedron", "ellipsoid", "plane", "triangle"};
static_assert(kShapeKindNames.size() == static_cast<size_t>(ShapeKind::Count), "kShapeKindNames: one per ShapeKind");
const char* shapeKindName(ShapeKind k);
/// Inverse of shapeKindName; throws std::invalid_argument listing the names.
ShapeKind shapeKindFromName(const std::string& name);
/// Grains (the kinds a particle may have) as opposed to walls.
constexpr bool isGrainKind(ShapeKind k) { return k != ShapeKind::Plane && k != ShapeKind::Triangle; }
/// Bodies bounded by flat faces only (the exact SAT reference and the polytope contact point apply).
constexpr bool isPolytopeKind(ShapeKind k) { return k == ShapeKind::Polyhedron || k == ShapeKind::Triangle; }

/// Non-owning handle to one shape.
struct ShapeRef {
  ShapeKind kind;
  const void* ptr;
  ShapeRef(const Sphere& s) : kind(ShapeKind::Sphere), ptr(&s) {}
  ShapeRef(const TriSphere& s) : kind(ShapeKind::TriSphere), ptr(&s) {}
  ShapeRef(const ConvexPolyhedron& s) : kind(ShapeKind::Polyhedron), ptr(&s) {}
  ShapeRef(const Ellipsoid& s) : kind(ShapeKind::Ellipsoid), ptr(&s) {}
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

/// Owning holder for any one shape (configs, pair files, test scenes). The alternatives are in
/// ShapeKind's order, so v.index() is the kind.
struct AnyShape {
  using Variant = std::variant<Sphere, TriSphere, ConvexPolyhedron, Ellipsoid, Plane, Triangle>;
  static_assert(std::variant_size_v<Variant> == static_cast<size_t>(ShapeKind::Count),
                "AnyShape: one alternative per ShapeKind");
  Variant v;
  template <class T>
  AnyShape(T s) : v(std::move(s)) {}
  ShapeRef ref() const {
    return std::visit([](const auto& s) { return ShapeRef(s); }, v);
  }
  ShapeKind kind() const { return ref().kind; }
};

}  // namespace interlock
