// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/plots/run_plot.hpp"

#include <cstdlib>
#include <iostream>

#ifndef INTERLOCK_SOURCE_DIR
#define INTERLOCK_SOURCE_DIR "."
#endif

namespace interlock::studies {

bool runPlot(const std::string& script, const std::vector<std::string>& args) {
  std::string cmd = "/usr/bin/python3 '" + std::string(INTERLOCK_SOURCE_DIR) + "/studies/plots/" + script + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) std::cerr << "interlock: warning: plot failed (" << cmd << "); the CSV is written\n";
  return rc == 0;
}

}  // namespace interlock::studies
