// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <string>

#include "wheel/wong_reece.hpp"

namespace interlock::terra {

/// Reads and validates a soil file (YAML, see wheel/soils/). Errors name the file, the field and
/// the fix; unknown fields are rejected.
SoilParams loadSoil(const std::string& path);

}  // namespace interlock::terra
