// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Closed-form narrowphase overrides. Same contract as narrowphase.hpp; A is the first argument.
#include "contact/narrowphase.hpp"

namespace interlock::analytic {

bool sphereSphere(double ra, const Vec3& ca, double rb, const Vec3& cb, Contact& c);
bool spherePlane(double r, const Vec3& c_W, const Pose& X_WP, Contact& c);
/// Closest point of triangle (a, b, c) to p; `feature` 0 interior, 1 edge, 2 vertex.
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                            int& feature);
bool sphereTriangle(double r, const Vec3& c_W, const Triangle& t, const Pose& X_WT, Contact& c);
bool spherePolyhedron(double r, const Vec3& c_W, const ConvexPolyhedron& P, const Pose& X_WP,
                      Contact& c);
bool polyhedronPlane(const ConvexPolyhedron& P, const Pose& X_WA, const Pose& X_WP, Contact& c);

}  // namespace interlock::analytic
