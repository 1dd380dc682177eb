// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The narrowphase scorecard (contact/scorecard.hpp) as JSON, for `interlock scorecard --json`.
#include <string>
#include <vector>

#include "contact/scorecard.hpp"

namespace interlock::studies {

/// One object per supported row; keys name the units (`_deg`) and what is counted.
std::string scorecardJson(const std::vector<ScoreRow>& rows);

}  // namespace interlock::studies
