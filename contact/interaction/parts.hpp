// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// What the sub-models of an interaction hand each other. Sign conventions for every part: n is
/// the unit normal from A to B, delta >= 0 the overlap [m], v_n = (relative velocity of B with
/// respect to A at the contact) . n [m/s] (negative while approaching); forces are those ON B
/// (A receives the opposite), so a repulsive normal force is positive along n.

namespace interlock::laws {

/// A normal sub-model's answer for one contact: the normal force on B along n before the
/// composition clamps it at zero [N] (elastic + dashpot), the normal tangent stiffness S_n = dF/d
/// delta [N/m] (rolling resistance scales with it), and the tangential spring's stiffness S_t
/// [N/m] and dashpot c_t [N s/m] that this normal law implies.
struct NormalResponse {
  double Fn = 0, S_n = 0, S_t = 0, c_t = 0;
};

}  // namespace interlock::laws
