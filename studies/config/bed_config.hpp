// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Bed configs (YAML), validated field by field. A config may start from a preset and override
/// any field:
///
///   preset: quick            # quick | paper (optional; defaults are the quick preset's)
///   bed:   {name, length_m, width_m, depth_m, layers, target_packing, tolerance,
///           settle_friction, min_friction, run_friction, max_trials, closed_loop, seed}
///   grain: {shape: sphere|trisphere|polyhedron, equivalent_diameter_m | circumscribed_radius_m,
///           distribution: mono|uniform|lognormal, spread, classes, trisphere_spacing_ratio,
///           polyhedron: {vertices, elongation, flatness, templates}}
///   material: {shear_modulus_Pa, poisson, density_kgm3, restitution, rolling_friction,
///              rolling_damping, cohesion_Jm3, wall_friction}
///   run:   {dt_safety, rest_energy, max_settle_time_s}
#include <string>

#include "bed/prepare.hpp"
#include "studies/config/yaml_check.hpp"

namespace interlock::studies {

bed::BedSpec loadBedSpec(const std::string& path);
/// The same from an already-open reader (wheel configs embed a bed section).
bed::BedSpec readBedSpec(const yamlcheck::Reader& r);

}  // namespace interlock::studies
