// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Sub-model `hertz_mindlin`: Hertz normal elasticity, a dashpot tuned so that the Hertz law
/// rebounds with the pair's restitution, and the Mindlin no-slip tangential stiffness.
/// References: Hertz (1882); Mindlin (1949); damping from restitution as in Tsuji et al. (1992) /
/// EDEM, with beta solved for the Hertz law itself (hertzDampingRatio) instead of the linear law's
/// ln e / sqrt(ln^2 e + pi^2).
#include <cmath>

#include "contact/interaction/material.hpp"
#include "contact/interaction/parts.hpp"

namespace interlock::laws {

/// beta(e) = ln e / sqrt(ln^2 e + pi^2) (<= 0): exact for the linear spring-dashpot, but with
/// the Hertz spring and its delta^(1/4) dashpot it gives too much rebound (e = 0.2 comes out as
/// 0.32). Kept for reference.
double dampingRatio(double e);

/// The damping ratio beta that makes the Hertz law with the dashpot
/// c = -2 sqrt(5/6) beta sqrt(S_n m) (force clamped at zero, as in the force loop) rebound with
/// restitution e. The restitution of that law depends on beta alone (not on speed, mass, size or
/// stiffness), so it is found once by integrating the dimensionless impact and bisecting.
double hertzDampingRatio(double e);
/// Restitution that beta gives under the Hertz law (the forward map of hertzDampingRatio).
double hertzRestitution(double beta);

/// Hertz normal elasticity.
struct NormalHertz {
  /// F = 4/3 E* sqrt(R) delta^1.5; returns the force and sets the tangent stiffness
  /// S_n = dF/d delta = 2 E* sqrt(R delta).
  static double force(double E_star, double R, double delta, double& S_n) {
    const double a = std::sqrt(R * delta);
    S_n = 2.0 * E_star * a;
    return 4.0 / 3.0 * E_star * a * delta;
  }
};

/// Viscous damping tuned so that a Hertz (or Mindlin) spring of stiffness S on mass m gives the
/// restitution behind beta: c = -2 sqrt(5/6) beta sqrt(S m). Force on B: -c v.
struct DampingRestitution {
  static double coefficient(double beta, double S, double m) {
    return -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(S * m);
  }
};

/// The composed normal part: Hertz spring + restitution dashpot, and the Mindlin tangential
/// stiffness S_t = 8 G* sqrt(R delta) with the same damping ratio.
struct HertzMindlin {
  static constexpr const char* kName = "hertz_mindlin";
  /// R: effective Hertz radius [m]; delta: overlap [m]; v_n: normal velocity [m/s]; m_eff:
  /// effective mass [kg] (infinite mass of a wall: the grain's own).
  static NormalResponse respond(const PairParams& pp, double R, double delta, double v_n, double m_eff) {
    NormalResponse r;
    const double Fel = NormalHertz::force(pp.E_star, R, delta, r.S_n);
    r.Fn = Fel - DampingRestitution::coefficient(pp.beta, r.S_n, m_eff) * v_n;
    r.S_t = 8.0 * pp.G_star * std::sqrt(R * delta);
    r.c_t = DampingRestitution::coefficient(pp.beta, r.S_t, m_eff);
    return r;
  }
};

/// Time scales for choosing the step: the Rayleigh wave time of a grain of radius R [s], and the
/// Hertz collision time of an impact at v_impact [s].
double rayleighTime(double R, double density, double G, double nu);
double hertzCollisionTime(double m_star, double R_star, double E_star, double v_impact);

}  // namespace interlock::laws
