// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// One way to read a JSON file with errors that name it: the sweep's results, a case summary,
/// a pair file. `cannot_open` and `invalid_fix` say what to do about it.
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace interlock::studies {

/// Throws std::runtime_error "PATH: CANNOT_OPEN" or "PATH: not valid JSON (why)INVALID_FIX".
inline nlohmann::json readJsonFile(const std::string& path, const std::string& cannot_open,
                                   const std::string& invalid_fix = "") {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": " + cannot_open);
  nlohmann::json j;
  try {
    f >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON (" + std::string(e.what()) + ")" + invalid_fix);
  }
  return j;
}

}  // namespace interlock::studies
