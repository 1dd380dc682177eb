// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Small planar helpers shared by the hull builder and the contact-point clipper.
#include <Eigen/Core>
#include <vector>

namespace interlock::geom2 {

using Vec2 = Eigen::Vector2d;

/// Strict convex hull (monotone chain), collinear points within `tol` (a cross product, m^2)
/// dropped; returns indices into q, counter-clockwise.
std::vector<int> convexHull(const std::vector<Vec2>& q, double tol);
/// The same into `hull`, with `scratch` for the sort (no allocation once the buffers are warm).
void convexHull(const std::vector<Vec2>& q, double tol, std::vector<int>& hull, std::vector<int>& scratch);

/// Clips convex polygon `subject` (CCW) by convex polygon `clip` (CCW, >= 3 vertices) into
/// `out`, with `scratch` between the clip edges (no allocation once the buffers are warm).
void clipConvex(const std::vector<Vec2>& subject, const std::vector<Vec2>& clip, std::vector<Vec2>& out,
                std::vector<Vec2>& scratch);

/// Area centroid of a polygon; falls back to the vertex mean for degenerate ones.
Vec2 centroid(const std::vector<Vec2>& poly);

}  // namespace interlock::geom2
