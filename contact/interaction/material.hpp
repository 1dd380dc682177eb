// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Materials in observables and the mixing rules of a material pair: the one place where
/// friction, restitution, stiffness and cohesion of two surfaces become the pair's parameters.
/// Every sub-model in this folder reads its parameters from PairParams; configs, presets and
/// studies set only Material fields.
#include <string>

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

}  // namespace interlock::laws
