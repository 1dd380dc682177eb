// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/trisphere.hpp"

#include <cmath>
#include <string>

#include "shapes/sphere_union.hpp"

namespace interlock {

TriSphere::TriSphere(double r, double s) : r_(r), s_(s) {
  if (!(r > 0) || !std::isfinite(r))
    throw ShapeError("trisphere: sub_radius must be a finite positive length in metres (got " +
                     std::to_string(r) + ")");
  if (!(s > 0) || !std::isfinite(s))
    throw ShapeError("trisphere: spacing must be a finite positive length in metres (got " +
                     std::to_string(s) + "); use a sphere for spacing 0");
  const double a = s / std::sqrt(3.0);  // circumradius of the centre triangle
  std::vector<detail::Vec2> c2;
  for (int i = 0; i < 3; ++i) {
    const double phi = 2.0 * M_PI * i / 3.0;
    centres_[i] = Vec3(a * std::cos(phi), a * std::sin(phi), 0.0);
    c2.emplace_back(centres_[i].x(), centres_[i].y());
  }
  const detail::UnionMoments3 um = detail::coplanarEqualSphereUnion(c2, r);
  unit_.volume_m3 = um.volume;
  unit_.mass_kg = um.volume;
  unit_.com_m = um.first / um.volume;  // zero by symmetry up to rounding
  const Mat3 C = um.second - um.volume * unit_.com_m * unit_.com_m.transpose();
  unit_.inertia_kgm2 = Mat3::Identity() * C.trace() - C;
  computePrincipalFrame(unit_);
}

TriSphere TriSphere::fromCircumscribedRadius(double R, double ratio) {
  if (!(R > 0) || !(ratio > 0))
    throw ShapeError("trisphere: circumscribed radius and spacing ratio must be positive");
  const double r = R / (1.0 + ratio / std::sqrt(3.0));
  return TriSphere(r, ratio * r);
}

MassProperties TriSphere::massProperties(double rho) const {
  MassProperties mp = unit_;
  mp.mass_kg = rho * unit_.volume_m3;
  mp.inertia_kgm2 = rho * unit_.inertia_kgm2;
  mp.principal_moments_kgm2 = rho * unit_.principal_moments_kgm2;
  return mp;
}

}  // namespace interlock
