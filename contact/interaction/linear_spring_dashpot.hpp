// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Sub-model `linear_spring_dashpot`: the linear normal law of Cundall & Strack (1979), with k and
/// c chosen per pair from a collision time and the pair's restitution (exact for this law), and a
/// tangential spring kt = (kt/kn) k.
#include "contact/interaction/material.hpp"
#include "contact/interaction/parts.hpp"

namespace interlock::laws {

/// Linear spring-dashpot normal law, stiffness k from a collision time.
struct NormalLinear {
  struct Params {
    double k = 0, c = 0;  ///< N/m, N s/m
    /// k and c that give collision time t_c and restitution e for effective mass m.
    static Params fromCollisionTime(double t_c, double e, double m);
  };
  static double force(const Params& p, double delta, double v_n) { return p.k * delta - p.c * v_n; }
};

/// The composed normal part of the linear model.
struct LinearSpringDashpot {
  static constexpr const char* kName = "linear_spring_dashpot";
  /// Per run, not per material: the collision time [s] from which k and c follow for each pair
  /// (with its restitution and effective mass), and the tangential to normal stiffness ratio.
  struct Settings {
    double collision_time_s = 1e-4;
    double kt_over_kn = 2.0 / 7.0;
  };
  static NormalResponse respond(const PairParams& pp, const Settings& s, double delta, double v_n, double m_eff) {
    const auto p = NormalLinear::Params::fromCollisionTime(s.collision_time_s, pp.restitution, m_eff);
    NormalResponse r;
    r.Fn = NormalLinear::force(p, delta, v_n);
    r.S_n = p.k;
    r.S_t = s.kt_over_kn * p.k;
    r.c_t = s.kt_over_kn * p.c;
    return r;
  }
};

}  // namespace interlock::laws
