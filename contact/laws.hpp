// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Every contact sub-model and the material mixing rules, for code that wants them all. Each
/// part lives in its own file in contact/interaction/ (Params or the pair's mixed parameters, a
/// per-contact History where it needs one, and a pure force function); their composition into
/// the force of a contact is contact/interaction.hpp. Parameters come as physical observables
/// (E, nu, restitution, friction) and are turned into stiffness and damping there.
#include "contact/interaction/cohesion_sjkr.hpp"
#include "contact/interaction/hertz_mindlin.hpp"
#include "contact/interaction/linear_spring_dashpot.hpp"
#include "contact/interaction/material.hpp"
#include "contact/interaction/rolling_epsd.hpp"
#include "contact/interaction/tangential_coulomb.hpp"
