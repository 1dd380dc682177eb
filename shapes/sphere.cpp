// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/sphere.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace interlock {

void computePrincipalFrame(MassProperties& mp) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(mp.inertia_kgm2);
  mp.principal_moments_kgm2 = es.eigenvalues();
  Mat3 axes = es.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) *= -1.0;  // keep a right-handed principal frame
  mp.principal_axes = axes;
}

Sphere::Sphere(double r) : radius_m(r) {
  if (!(r > 0) || !std::isfinite(r))
    throw ShapeError("sphere: radius must be a finite positive length in metres (got " +
                     std::to_string(r) + ")");
}

Vec3 Sphere::support(const Vec3& d) const {
  const double n = d.norm();
  return n > 0 ? Vec3(d * (radius_m / n)) : Vec3(radius_m, 0, 0);
}

double Sphere::volume() const { return 4.0 / 3.0 * M_PI * radius_m * radius_m * radius_m; }

MassProperties Sphere::massProperties(double rho) const {
  MassProperties mp;
  mp.volume_m3 = volume();
  mp.mass_kg = rho * mp.volume_m3;
  mp.inertia_kgm2 = Mat3::Identity() * (0.4 * mp.mass_kg * radius_m * radius_m);
  computePrincipalFrame(mp);
  return mp;
}

}  // namespace interlock
