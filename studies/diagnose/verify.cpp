// SPDX-License-Identifier: GPL-3.0-or-later
// Step 4 of `interlock diagnose`, verify: the triaxial test of the baseline material and, when a
// cause is named, of the extended one, so the wheel result can be read against the soil's shear
// strength (peak and residual friction angle, strain at peak, dilatancy).
#include <cmath>
#include <iostream>

#include "studies/diagnose/detail.hpp"
#include "studies/run/triaxial_study.hpp"

namespace interlock::studies::diag {

namespace {
/// The triaxial test of a wheel config's bed material (its grains, its run-time contact law).
bed::TriaxialSpec triaxialOf(const WheelRunConfig& c, const DiagnoseConfig& d, const std::string& name) {
  bed::TriaxialSpec s = presetTriaxial("quick");
  s.name = name;
  s.grain = c.bed_spec.grain;
  s.material = c.bed_spec.material;
  s.shear_modulus_Pa = c.bed_spec.shear_modulus_Pa;
  s.friction = runFriction(c);
  const auto& g = c.rig.grain_contact;
  if (std::isfinite(g.rolling_friction)) s.material.rolling_friction = g.rolling_friction;
  if (std::isfinite(g.rolling_damping)) s.material.rolling_damping = g.rolling_damping;
  if (std::isfinite(g.cohesion_Jm3)) s.material.cohesion_Jm3 = g.cohesion_Jm3;
  s.grains = d.triaxial_grains;
  s.max_strain = d.triaxial_max_strain;
  s.confining_Pa = d.triaxial_confining_Pa;
  s.seed = c.bed_spec.seed;
  s.threads = 1;
  return s;
}
}  // namespace

Verification verifyMaterial(const DiagnoseConfig& c, Simulation& s, const Decision& d) {
  // Triaxial curves of the baseline material and, when a cause is named, of the extended one.
  Verification V;
  std::vector<bed::TriaxialResult>& tri = V.results;
  std::vector<std::string>& tri_label = V.labels;
  std::vector<std::string>& notes = s.notes;
  const int cause = d.cause;
  const auto& cands = s.cands;
  if (c.triaxial && s.base_cfg.bed_file.empty()) {
    auto runOne = [&](const WheelRunConfig& wc, const std::string& label) {
      bed::Progress prog;
      prog.line = [label](const std::string& l) { std::cerr << "[triaxial " << label << "] " << l << std::endl; };
      try {
        tri.push_back(bed::runTriaxial(triaxialOf(wc, c, label), prog));
        tri_label.push_back(label);
      } catch (const std::exception& e) {
        notes.push_back("triaxial test of " + label + " failed: " + e.what());
      }
    };
    const util::Stopwatch tt;
    runOne(s.base_cfg, "baseline");
    if (cause >= 0) runOne(s.plan.variants[cands[cause].variants[d.scores[cause].best_level]].cfg, cands[cause].name);
    V.wall_s = tt.seconds();
  }
  return V;
}

}  // namespace interlock::studies::diag
