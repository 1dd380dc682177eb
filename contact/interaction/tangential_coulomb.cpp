// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/interaction/tangential_coulomb.hpp"

#include <algorithm>

namespace interlock::laws {

Vec3 TangentialMindlin::force(History& h, const Vec3& n, const Vec3& v_t, double dt, double S_t,
                              double c_t, double mu, double Fn) {
  const double len = h.xi.norm();
  Vec3 xi = h.xi - h.xi.dot(n) * n;
  const double l2 = xi.norm();
  if (l2 > 0) xi *= len / l2;
  xi += v_t * dt;
  Vec3 F = -S_t * xi - c_t * v_t;
  const double Fmax = mu * std::max(Fn, 0.0);
  const double Fm = F.norm();
  if (Fm > Fmax) {
    // Gross sliding: force on the Coulomb cone along the trial direction; the spring holds what
    // the cone allows, and damping does not act (no elastic recovery while slipping).
    F *= Fmax / Fm;
    xi = S_t > 0 ? Vec3(-F / S_t) : Vec3::Zero();
  }
  h.xi = xi;
  return F;
}

}  // namespace interlock::laws
