// SPDX-License-Identifier: GPL-3.0-or-later
#include "bed/presets.hpp"

#include <stdexcept>

namespace interlock::bed {

BedSpec presetBed(const std::string& name) {
  BedSpec s;
  s.name = name;
  s.grain.kind = GrainKind::TriSphere;
  s.grain.trisphere_spacing_ratio = 1.0;
  s.material = laws::Material{"soil", 0, 0.3, 2875, 0.5, 0.8, 0, 0.3, 0};
  s.shear_modulus_Pa = 0.05e9;
  s.target_packing = 0.62;
  s.run_friction = 0.8;
  s.settle_friction = 0.9;
  if (name == "paper") {
    s.grain.size.d_m = s.grain.trisphereEquivalentDiameter(3.9e-3);
    s.length_m = 1.0, s.width_m = 0.4, s.depth_m = 0.22;
    s.layers = 7;
    s.tolerance = 0.005;
    // Hold the grains more than ~one layer (31 mm, 4.9 d) below each new layer: on a 0.1 x 0.1 m
    // column of this bed it gave the full procedure's bed (bulk packing 0.6313 vs 0.6311,
    // surface within 0.01 mm, every layer reached) in 1,582 s instead of 2,687 s
    // (docs/beds.md, "Holding the layers below").
    s.freeze_depth_d = 5;
  } else if (name == "quick") {
    s.grain.size.d_m = s.grain.trisphereEquivalentDiameter(9e-3);
    s.length_m = 0.46, s.width_m = 0.22, s.depth_m = 0.06;
    s.layers = 2;
    s.tolerance = 0.01;
    s.max_settle_time_s = 1.0;  // frictionless trials creep on; 1 s of settling is rest enough here
  } else {
    throw std::invalid_argument("unknown bed preset '" + name + "': use quick or paper");
  }
  return s;
}

}  // namespace interlock::bed
