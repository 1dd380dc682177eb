// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Sub-model `rolling_epsd`: rolling resistance of Ai, Chen, Rotter & Ooi (2011), Powder Technol.
/// 206:269-282, model C (elastic-plastic spring-dashpot on the relative rolling rotation),
/// doi:10.1016/j.powtec.2010.09.030. Active when the pair's rolling friction mu_r > 0.
#include "shapes/types.hpp"

namespace interlock::laws {

/// Rolling resistance, Ai et al. (2011) model C: elastic-plastic spring-dashpot on the relative
/// rolling rotation, limiting torque mu_r R F_n.
struct RollingEPSD {
  static constexpr const char* kName = "rolling_epsd";
  struct History {
    Vec3 M_spring = Vec3::Zero();  ///< spring torque on B [N m]
  };
  /// k_r = 2.25 S_n mu_r^2 R^2; c_r = eta_r 2 sqrt(I_r k_r); returns the torque on B.
  static Vec3 torque(History& h, const Vec3& n, const Vec3& omega_rel, double dt, double S_n,
                     double R, double mu_r, double eta_r, double I_r, double Fn_repulsive);
};

}  // namespace interlock::laws
