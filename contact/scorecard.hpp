// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Narrowphase scorecard: every backend on every pair type against an exact reference
/// (separating axes for polyhedra and triangles, closed forms for spheres, certificates for
/// ellipsoids). `interlock scorecard` prints it; studies/bench/scorecard_json writes it as JSON.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "contact/scenes.hpp"

namespace interlock {

struct ScoreRow {
  std::string backend, pair_type;
  int pairs = 0;             ///< pairs scored
  int failures = 0;          ///< backend reported no-convergence / NaN / exception
  int wrong_decisions = 0;   ///< touch decision differs from the reference (outside the band)
  int ambiguous = 0;         ///< reference within +-1e-9 of the grain size of touching
  int depth_over_tol = 0;
  long fallbacks = 0;        ///< libccd EPA answers replaced by MPR (see backends.cpp)    ///< |depth error| > 1 % of depth + 1e-9 size
  double depth_err_p50 = 0, depth_err_p99 = 0, depth_err_max = 0;    ///< relative
  double normal_err_p50 = 0, normal_err_p99 = 0, normal_err_max = 0; ///< degrees
  bool supported = true;
  std::vector<std::string> failure_examples;  ///< first few failing cases, for the report
};

struct ScorecardConfig {
  int pairs_per_type = 1000;
  std::uint64_t seed = 1;
  bool hard_cases = true;
  std::vector<Backend> backends = allBackends();
  std::vector<scenes::PairType> types = scenes::allPairTypes();
};

std::vector<ScoreRow> runScorecard(const ScorecardConfig& cfg);
void printScorecard(const std::vector<ScoreRow>& rows, std::ostream& os);

}  // namespace interlock
