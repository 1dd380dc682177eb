// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Runs a plot script of studies/plots/ with Debian's /usr/bin/python3 (python3-matplotlib).
/// A failed plot is a warning, never an error: the CSV/JSON it would draw is already written.
#include <string>
#include <vector>

namespace interlock::studies {

/// `script` is a file name in studies/plots/ (e.g. "plot_sweep.py"); false (and a warning on
/// stderr naming the command) if it fails.
bool runPlot(const std::string& script, const std::vector<std::string>& args);

}  // namespace interlock::studies
