// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/ellipsoid.hpp"

#include <cmath>
#include <string>

namespace interlock {

Ellipsoid::Ellipsoid(const Vec3& s) : semi_axes_m(s) {
  for (int k = 0; k < 3; ++k)
    if (!(s[k] > 0) || !std::isfinite(s[k]))
      throw ShapeError("ellipsoid: semi-axis " + std::string(1, "abc"[k]) +
                       " must be a finite positive length in metres (got " + std::to_string(s[k]) + ")");
}

Ellipsoid Ellipsoid::fromEquivalentDiameter(double d, double elongation, double flatness) {
  if (!(d > 0) || !std::isfinite(d))
    throw ShapeError("ellipsoid: equivalent diameter must be a finite positive length in metres (got " +
                     std::to_string(d) + ")");
  if (!(elongation > 0 && elongation <= 1) || !(flatness > 0 && flatness <= 1))
    throw ShapeError("ellipsoid: elongation (b/a) and flatness (c/b) must be in (0, 1] (got " +
                     std::to_string(elongation) + ", " + std::to_string(flatness) + ")");
  // abc = (d/2)^3 with b = e a, c = f b = e f a.
  const double a = 0.5 * d / std::cbrt(elongation * elongation * flatness);
  return Ellipsoid(Vec3(a, elongation * a, elongation * flatness * a));
}

Vec3 Ellipsoid::support(const Vec3& d) const {
  const Vec3 Ad = semi_axes_m.cwiseProduct(d);
  const double n = Ad.norm();
  return n > 0 ? Vec3(semi_axes_m.cwiseProduct(Ad) / n) : Vec3(semi_axes_m.x(), 0, 0);
}

double Ellipsoid::volume() const { return 4.0 / 3.0 * M_PI * semi_axes_m.prod(); }

double Ellipsoid::volumeEquivalentRadius() const { return std::cbrt(semi_axes_m.prod()); }

bool Ellipsoid::contains(const Vec3& p) const { return p.cwiseQuotient(semi_axes_m).squaredNorm() <= 1.0; }

bool Ellipsoid::lineExit(const Vec3& p, const Vec3& u, double& t) const {
  // |(p + t u) / s|^2 = 1: A t^2 + 2 B t + C = 0 in the scaled frame.
  const Vec3 ps = p.cwiseQuotient(semi_axes_m), us = u.cwiseQuotient(semi_axes_m);
  const double A = us.squaredNorm(), B = ps.dot(us), C = ps.squaredNorm() - 1;
  const double disc = B * B - A * C;
  if (disc < 0) return false;
  t = (-B + std::sqrt(disc)) / A;
  return true;
}

MassProperties Ellipsoid::massProperties(double rho) const {
  MassProperties mp;
  mp.volume_m3 = volume();
  mp.mass_kg = rho * mp.volume_m3;
  const Vec3 s2 = semi_axes_m.cwiseProduct(semi_axes_m);
  // I_xx = m (b^2 + c^2) / 5, and cyclically.
  mp.inertia_kgm2 = (mp.mass_kg / 5.0 * Vec3(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y())).asDiagonal();
  computePrincipalFrame(mp);
  return mp;
}

}  // namespace interlock
