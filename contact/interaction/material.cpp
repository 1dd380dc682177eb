// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/interaction/material.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "contact/interaction/hertz_mindlin.hpp"

namespace interlock::laws {

void Material::validate(const std::string& where) const {
  auto bad = [&](const std::string& f, const std::string& fix) {
    throw std::invalid_argument(where + ": material '" + name + "' field '" + f + "': " + fix);
  };
  if (!(E_Pa > 0)) bad("E_Pa", "Young's modulus must be positive (Pa)");
  if (!(nu > -1 && nu < 0.5)) bad("nu", "Poisson's ratio must be in (-1, 0.5)");
  if (!(density_kgm3 > 0)) bad("density_kgm3", "must be positive (kg/m^3)");
  if (!(restitution > 0 && restitution <= 1)) bad("restitution", "must be in (0, 1]");
  if (!(friction >= 0)) bad("friction", "must be >= 0");
  if (!(rolling_friction >= 0)) bad("rolling_friction", "must be >= 0");
  if (!(rolling_damping >= 0)) bad("rolling_damping", "must be >= 0");
  if (!(cohesion_Jm3 >= 0)) bad("cohesion_Jm3", "must be >= 0 (J/m^3)");
}

PairParams PairParams::mix(const Material& a, const Material& b) {
  PairParams p;
  p.E_star = 1.0 / ((1 - a.nu * a.nu) / a.E_Pa + (1 - b.nu * b.nu) / b.E_Pa);
  p.G_star = 1.0 / (2 * (2 - a.nu) * (1 + a.nu) / a.E_Pa + 2 * (2 - b.nu) * (1 + b.nu) / b.E_Pa);
  p.restitution = std::min(a.restitution, b.restitution);
  p.beta = hertzDampingRatio(p.restitution);
  p.mu = std::min(a.friction, b.friction);
  p.mu_r = std::min(a.rolling_friction, b.rolling_friction);
  p.eta_r = std::min(a.rolling_damping, b.rolling_damping);
  p.k_coh = std::sqrt(a.cohesion_Jm3 * b.cohesion_Jm3);
  return p;
}

}  // namespace interlock::laws
