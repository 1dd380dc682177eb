// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Contact laws built from named parts. Each part has immutable Params (per material pair), a
/// per-contact History where it needs one, and a pure force function. Sign conventions for every
/// part: n is the unit normal from A to B, delta >= 0 the overlap, v_n = (relative velocity of B
/// with respect to A at the contact) . n (negative while approaching); forces are those ON B
/// (A receives the opposite), so a repulsive normal force is positive along n.
///
/// Parameters come as physical observables (E, nu, restitution, friction) and are turned into
/// stiffness and damping here. References: Hertz (1882); Mindlin (1949) no-slip tangential
/// stiffness; damping from restitution as in Tsuji et al. (1992) / EDEM, beta = ln e /
/// sqrt(ln^2 e + pi^2); rolling resistance: Ai, Chen, Rotter & Ooi (2011), Powder Technol.
/// 206:269-282, model C (elastic-plastic spring-dashpot), doi:10.1016/j.powtec.2010.09.030;
/// cohesion: simplified JKR (force = energy density x contact area), as LIGGGHTS' sjkr.
#include <cmath>
#include <string>

#include "shapes/types.hpp"

namespace interlock::laws {

/// One material, in observables.
struct Material {
  std::string name = "grain";
  double E_Pa = 1e8;            ///< Young's modulus
  double nu = 0.3;              ///< Poisson's ratio
  double density_kgm3 = 2500;
  double restitution = 0.5;     ///< normal coefficient of restitution in (0, 1]
  double friction = 0.5;        ///< Coulomb sliding friction
  double rolling_friction = 0;  ///< mu_r of Ai et al. model C (0: off)
  double rolling_damping = 0.3; ///< eta_r of model C
  double cohesion_Jm3 = 0;      ///< cohesion energy density (0: off)
  double shearModulus() const { return E_Pa / (2 * (1 + nu)); }
  void validate(const std::string& where) const;
};

/// Mixed parameters of a material pair. E* and G* by the Hertz-Mindlin series rule; restitution,
/// friction and rolling friction take the smaller of the two (the weaker surface governs, and a
/// wall of the grain's own material gives the grain's values); cohesion the geometric mean (a wall
/// or wheel sticks only if its own material has a cohesion energy density: 0 is a non-sticky wall).
struct PairParams {
  double E_star = 0, G_star = 0, beta = 0, mu = 0, mu_r = 0, eta_r = 0, k_coh = 0;
  double restitution = 1;
  static PairParams mix(const Material& a, const Material& b);
};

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

/// Linear spring-dashpot normal law (Cundall & Strack 1979), stiffness k from a collision time.
struct NormalLinear {
  struct Params {
    double k = 0, c = 0;  ///< N/m, N s/m
    /// k and c that give collision time t_c and restitution e for effective mass m.
    static Params fromCollisionTime(double t_c, double e, double m);
  };
  static double force(const Params& p, double delta, double v_n) { return p.k * delta - p.c * v_n; }
};

/// Mindlin no-slip tangential spring with Coulomb limit, on the total tangential displacement.
struct TangentialMindlin {
  struct History {
    Vec3 xi = Vec3::Zero();  ///< tangential spring displacement [m]
  };
  /// Rotates the history onto the current tangent plane (keeping its length: the spring was
  /// stretched, not shortened, by the rotation of the contact), adds v_t dt, and returns the
  /// tangential force on B. S_t = 8 G* sqrt(R delta); damping uses the same restitution ratio.
  static Vec3 force(History& h, const Vec3& n, const Vec3& v_t, double dt, double S_t,
                    double c_t, double mu, double Fn_repulsive);
};

/// Rolling resistance, Ai et al. (2011) model C: elastic-plastic spring-dashpot on the relative
/// rolling rotation, limiting torque mu_r R F_n.
struct RollingEPSD {
  struct History {
    Vec3 M_spring = Vec3::Zero();  ///< spring torque on B [N m]
  };
  /// k_r = 2.25 S_n mu_r^2 R^2; c_r = eta_r 2 sqrt(I_r k_r); returns the torque on B.
  static Vec3 torque(History& h, const Vec3& n, const Vec3& omega_rel, double dt, double S_n,
                     double R, double mu_r, double eta_r, double I_r, double Fn_repulsive);
};

/// Simplified JKR cohesion: attractive force k_coh x A while in contact (on B, along -n), with A
/// the area of the circle in which the two undeformed surfaces intersect: A = 2 pi R* delta to
/// first order in delta (two spheres: pi (R^2 - (R - delta/2)^2) with R* = R/2; sphere on a
/// plane: pi (2 R delta - delta^2) with R* = R). That is LIGGGHTS' `cohesion sjkr` convention
/// (the same k_coh gives the same force), and twice the Hertz contact area pi R* delta that
/// interlock used before 2026-12-18.
struct CohesionSJKR {
  static double force(double k_coh, double R_star, double delta) { return k_coh * 2 * M_PI * R_star * delta; }
};

/// Time scales for choosing the step.
double rayleighTime(double R, double density, double G, double nu);
double hertzCollisionTime(double m_star, double R_star, double E_star, double v_impact);

}  // namespace interlock::laws
