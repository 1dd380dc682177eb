// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <string>

#include "contact/narrowphase.hpp"

namespace interlock::cli {

/// `interlock contact PAIRS.json`: reads the pair file, returns the result JSON text.
/// Throws std::runtime_error naming the file, the pair and the field on bad input.
std::string runContactJson(const std::string& path, Backend backend, bool generic);

}  // namespace interlock::cli
