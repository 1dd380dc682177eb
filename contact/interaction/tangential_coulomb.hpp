// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Sub-model `tangential_coulomb`: an incremental tangential spring-dashpot on the total
/// tangential displacement (stiffness and dashpot from the normal sub-model: Mindlin's no-slip
/// stiffness under hertz_mindlin) capped by Coulomb friction mu F_n.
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
  static Vec3 force(History& h, const Vec3& n, const Vec3& v_t, double dt, double S_t,
                    double c_t, double mu, double Fn_repulsive);
};

}  // namespace interlock::laws
