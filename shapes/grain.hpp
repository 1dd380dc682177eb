// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// What a placed grain answers, one overload per grain type: its contact and time-step radii,
/// whether it holds a world point, its highest point (over all, and over one vertical line), and
/// how it is stored in checkpoints and bed files. Callers go through visitGrain, which calls its
/// functor with the grain's own type, so adding a grain shape means writing these overloads here
/// (the compiler names any that is missing) instead of editing a switch in every layer above.
///
/// Frames: x_W is the grain's origin (its centre of mass) in the world, q_WB rotates body ->
/// world, d_W = p_W - x_W. Heights are world z [m].
#include <stdexcept>
#include <type_traits>
#include <variant>
#include <vector>

#include "shapes/shape.hpp"
#include "shapes/util/binio.hpp"

namespace interlock {

/// f(grain) for a grain shape; `on_wall` for a plane or triangle (walls are not grains).
template <class R, class F>
R visitGrain(const AnyShape& sh, R on_wall, F&& f) {
  return std::visit(
      [&](const auto& s) -> R {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Plane> || std::is_same_v<T, Triangle>)
          return on_wall;
        else
          return f(s);
      },
      sh.v);
}

/// Radius in the Hertz contact law [m]: the sphere's; a tri-sphere's sub-sphere (each sub-contact
/// is a sphere contact); the volume-equivalent radius of a polyhedron (EDEM-style) or of an
/// ellipsoid (one radius per grain, not the local curvature at the contact point, which would
/// differ by up to the aspect ratio squared).
double hertzRadius(const Sphere& s);
double hertzRadius(const TriSphere& s);
double hertzRadius(const ConvexPolyhedron& s);
double hertzRadius(const Ellipsoid& s);

/// Radius that sets the Rayleigh time step [m]: the Hertz radius, except an ellipsoid's smallest
/// semi-axis (a slender grain turns about its long axis with little inertia, so its contacts
/// ring faster than a sphere's of the same volume).
double timeStepRadius(const Sphere& s);
double timeStepRadius(const TriSphere& s);
double timeStepRadius(const ConvexPolyhedron& s);
double timeStepRadius(const Ellipsoid& s);

/// Whether the grain holds the point at d_W from its origin (boundary included).
bool holds(const Sphere& s, const Vec3& d_W, const Quat& q_WB);
bool holds(const TriSphere& s, const Vec3& d_W, const Quat& q_WB);
bool holds(const ConvexPolyhedron& s, const Vec3& d_W, const Quat& q_WB);
bool holds(const Ellipsoid& s, const Vec3& d_W, const Quat& q_WB);

/// Highest world z of the grain.
double topZ(const Sphere& s, const Vec3& x_W, const Quat& q_WB);
double topZ(const TriSphere& s, const Vec3& x_W, const Quat& q_WB);
double topZ(const ConvexPolyhedron& s, const Vec3& x_W, const Quat& q_WB);
double topZ(const Ellipsoid& s, const Vec3& x_W, const Quat& q_WB);

/// Highest world z of the grain on the vertical line through (x, y); -infinity if it misses.
double topZAt(const Sphere& s, const Vec3& x_W, const Quat& q_WB, double x, double y);
double topZAt(const TriSphere& s, const Vec3& x_W, const Quat& q_WB, double x, double y);
double topZAt(const ConvexPolyhedron& s, const Vec3& x_W, const Quat& q_WB, double x, double y);
double topZAt(const Ellipsoid& s, const Vec3& x_W, const Quat& q_WB, double x, double y);

/// A drawing of placed grains: spheres (centre, radius) and polygons (world vertices, faces as
/// vertex indices), each tagged with the grain's index (for VTK files and pictures).
struct Surface {
  struct Ball {
    Vec3 centre_m;
    double radius_m;
    int grain;
  };
  std::vector<Ball> balls;
  std::vector<Vec3> vertices_m;
  std::vector<std::vector<int>> faces;
  std::vector<int> face_grain;
};
/// Appends grain `id` at (x_W, q_WB): spheres as balls (a tri-sphere as its three), a polyhedron
/// as its faces, an ellipsoid as a 12 x 6 latitude-longitude mesh (triangles at the poles).
void drawGrain(const Sphere& s, const Vec3& x_W, const Quat& q_WB, int id, Surface& out);
void drawGrain(const TriSphere& s, const Vec3& x_W, const Quat& q_WB, int id, Surface& out);
void drawGrain(const ConvexPolyhedron& s, const Vec3& x_W, const Quat& q_WB, int id, Surface& out);
void drawGrain(const Ellipsoid& s, const Vec3& x_W, const Quat& q_WB, int id, Surface& out);

/// The grain's parameters in a checkpoint or bed file (after its ShapeKind, written by the caller).
void saveGrain(const Sphere& s, binio::Writer& w);
void saveGrain(const TriSphere& s, binio::Writer& w);
void saveGrain(const ConvexPolyhedron& s, binio::Writer& w);
void saveGrain(const Ellipsoid& s, binio::Writer& w);
/// The grain of kind `kind` read back (validated: r.fail names the source and section).
AnyShape loadGrain(ShapeKind kind, binio::Reader& r);

}  // namespace interlock
