// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Sub-model `tangential_coulomb`: an incremental tangential spring-dashpot on the total
/// tangential displacement (stiffness and dashpot from the normal sub-model: Mindlin's no-slip
/// stiffness under hertz_mindlin) capped by Coulomb friction mu F_n.
#include <algorithm>

#include "shapes/types.hpp"

namespace interlock::laws {

/// Mindlin no-slip tangential spring with Coulomb limit, on the total tangential displacement.
struct TangentialMindlin {
  static constexpr const char* kName = "tangential_coulomb";
  struct History {
    Vec3 xi = Vec3::Zero();  ///< tangential spring displacement [m]
  };
  /// Rotates the history onto the current tangent plane (keeping its length: the spring was
  /// stretched, not shortened, by the rotation of the contact), adds v_t dt, and returns the
  /// tangential force on B. S_t = 8 G* sqrt(R delta); damping uses the same restitution ratio.
  /// Inline (here, not in a .cpp): it runs once per contact per step (13 % of benchmark A's perf
  /// samples were inside it), and from another library the pair loop could not inline it.
  static Vec3 force(History& h, const Vec3& n, const Vec3& v_t, double dt, double S_t, double c_t, double mu,
                    double Fn_repulsive) {
    const double len = h.xi.norm();
    Vec3 xi = h.xi - h.xi.dot(n) * n;
    const double l2 = xi.norm();
    if (l2 > 0) xi *= len / l2;
    xi += v_t * dt;
    Vec3 F = -S_t * xi - c_t * v_t;
    const double Fmax = mu * std::max(Fn_repulsive, 0.0);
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
};

}  // namespace interlock::laws
