// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/interaction/linear_spring_dashpot.hpp"

#include <cmath>

namespace interlock::laws {

NormalLinear::Params NormalLinear::Params::fromCollisionTime(double t_c, double e, double m) {
  // Damped oscillator: t_c = pi / sqrt(k/m - (c/2m)^2), e = exp(-c t_c / 2m).
  Params p;
  const double l = -std::log(e);
  p.k = m * (M_PI * M_PI + l * l) / (t_c * t_c);
  p.c = 2 * m * l / t_c;
  return p;
}

}  // namespace interlock::laws
