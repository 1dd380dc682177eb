// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Triaxial study: the triaxial test of bed/triaxial.hpp for each grain shape at the same
/// volume-equivalent size, material and test conditions (cf. Johnson et al. 2015 Fig. 7).
#include <string>
#include <vector>

#include "bed/triaxial.hpp"

namespace interlock::studies {

/// Named triaxial presets. quick: the paper preset's grain size (d_eq of a tri-sphere of
/// circumscribed radius 3.9 mm), material and run friction 0.8, sigma3 = 10 kPa, 20 % axial
/// strain at I = 5e-3, 300 grains (see the .cpp for why). Throws
/// std::invalid_argument naming the choices.
bed::TriaxialSpec presetTriaxial(const std::string& name);

/// Runs the test per shape; writes <out>/curves.csv, results.json, triaxial.png (via
/// plot_triaxial.py) and report.md, prints the table on stdout. Returns 0, or 5 if a shape's
/// isotropic stage did not reach sigma3 (the table says which).
int runTriaxialStudy(const bed::TriaxialSpec& base, const std::vector<bed::GrainKind>& shapes,
                     const std::string& out_dir);

}  // namespace interlock::studies
