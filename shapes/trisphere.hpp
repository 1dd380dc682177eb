// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <array>

#include "shapes/sphere.hpp"

namespace interlock {

/// Three equal, possibly overlapping spheres whose centres form an equilateral triangle (the
/// grain of Johnson et al. 2015). It is a compound: contact is always computed sphere by sphere
/// through the pair table, never through a support function, because the union is not convex
/// and its convex hull would fill the waists that let tri-spheres interlock. Hence no support().
///
/// Body frame: origin at the centre of mass, centres in the plane z = 0, sub-sphere 0 on +x.
/// This frame is principal (z is the symmetry axis; in-plane moments are equal).
class TriSphere {
 public:
  /// sub_radius_m > 0; spacing_m > 0 is the centre-to-centre distance (overlap when < 2 r).
  TriSphere(double sub_radius_m, double spacing_m);
  /// Grain with a given circumscribed radius R = spacing/sqrt(3) + r and spacing = ratio * r.
  static TriSphere fromCircumscribedRadius(double R_m, double spacing_over_sub_radius = 1.0);

  double subRadius() const { return r_; }
  double spacing() const { return s_; }
  const Vec3& subCentre(int i) const { return centres_[i]; }
  Sphere subSphere() const { return Sphere(r_); }
  double boundingRadius() const { return s_ / std::sqrt(3.0) + r_; }
  double volume() const { return unit_.volume_m3; }  ///< exact, overlaps counted once
  MassProperties massProperties(double density_kgm3) const;

 private:
  double r_, s_;
  std::array<Vec3, 3> centres_;
  MassProperties unit_;  // at density 1 kg/m^3
};

}  // namespace interlock
