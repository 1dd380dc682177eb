// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/interaction/rolling_epsd.hpp"

#include <algorithm>
#include <cmath>

namespace interlock::laws {

Vec3 RollingEPSD::torque(History& h, const Vec3& n, const Vec3& omega_rel, double dt, double S_n,
                         double R, double mu_r, double eta_r, double I_r, double Fn) {
  if (mu_r <= 0) return Vec3::Zero();
  const Vec3 w = omega_rel - omega_rel.dot(n) * n;  // rolling part (twisting excluded)
  const double k_r = 2.25 * S_n * mu_r * mu_r * R * R;
  const double Mmax = mu_r * R * std::max(Fn, 0.0);
  Vec3 M = h.M_spring - h.M_spring.dot(n) * n;
  M -= k_r * w * dt;
  bool limit = false;
  if (M.norm() > Mmax) {
    M *= Mmax / M.norm();
    limit = true;
  }
  h.M_spring = M;
  const double c_r = eta_r * 2.0 * std::sqrt(I_r * k_r);
  // Model C: the dashpot acts while the spring is elastic, not at full mobilisation.
  return limit ? M : Vec3(M - c_r * w);
}

}  // namespace interlock::laws
