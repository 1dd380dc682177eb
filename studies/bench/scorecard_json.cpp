// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/bench/scorecard_json.hpp"

#include <nlohmann/json.hpp>

namespace interlock::studies {

std::string scorecardJson(const std::vector<ScoreRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : rows) {
    if (!r.supported) continue;
    j.push_back({{"backend", r.backend}, {"pair_type", r.pair_type}, {"pairs", r.pairs},
                 {"failures", r.failures}, {"wrong_decisions", r.wrong_decisions},
                 {"ambiguous", r.ambiguous}, {"depth_over_1pct", r.depth_over_tol}, {"epa_fallbacks", r.fallbacks},
                 {"depth_err_p50", r.depth_err_p50}, {"depth_err_p99", r.depth_err_p99},
                 {"depth_err_max", r.depth_err_max}, {"normal_err_p99_deg", r.normal_err_p99},
                 {"normal_err_max_deg", r.normal_err_max}, {"examples", r.failure_examples}});
  }
  return j.dump(1);
}

}  // namespace interlock::studies
