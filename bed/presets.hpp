// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Named bed presets.
///
/// paper: Johnson et al. (2015) Table 2 — tri-spheres of circumscribed radius 3.9 mm (centre
///   spacing = sub-radius, interlock's reading of their Fig. 2 grains), density 2875 kg/m^3,
///   shear modulus 0.05 GPa, monodisperse, seven layers, packing 0.62 (their best fit; 0.58-0.62
///   searched), run friction 0.8, box 1.0 m (travel, x) x 0.4 m (y). The paper gives a
///   0.4 x 1.0 x 0.5 m domain and ~392,000 grains: with these grains (exact volume 1.40e-7 m^3)
///   392,000 grains at 0.62 fill 0.22 m of depth, so the bed is 0.22 m deep in a 0.5 m box.
/// quick: the same physics (grain kind, density, modulus, friction, restitution, packing) with
///   coarser grains (circumscribed radius 9 mm, d_eq 14.9 mm) in a 0.46 x 0.22 m box, 0.06 m
///   deep, two layers (~2,100 grains): a bed in a few minutes on 2 cores, wide enough for the
///   0.16 m wheel and long enough that the wheel's contact arc stays clear of the end walls.
#include <string>

#include "bed/prepare.hpp"

namespace interlock::bed {

/// Throws std::invalid_argument naming the preset and the choices.
BedSpec presetBed(const std::string& name);

}  // namespace interlock::bed
