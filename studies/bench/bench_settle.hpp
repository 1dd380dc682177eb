// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <cstdint>
#include <string>

#include "bed/scenes.hpp"

namespace interlock::studies {

/// `interlock bench settle`: the settling benchmark, as one JSON line.
struct SettleBenchResult {
  double wall_s = 0, particle_steps_per_s = 0, peak_rss_mb = 0, contacts_per_particle = 0;
  double dense_particle_steps_per_s = 0;  ///< over the last fifth of the steps (settled bed)
  double setup_s = 0, dt_s = 0;
  int particles = 0, steps = 0, threads = 0;
  int neighbour_rebuilds = 0;  ///< neighbour-list builds during the timed steps
  std::string shape;
  std::string state_hash;  ///< World::stateHash() after the last step, hex
  World::Profile profile;
  /// World::memoryUse() after the last step [bytes per particle], by part, and listed pairs per
  /// particle then: where the peak RSS goes.
  std::vector<std::pair<std::string, double>> bytes_per_particle;
  double pairs_per_particle = 0;
  std::string json() const;
};
SettleBenchResult runSettleBench(const scenes::SettleBoxParams& p, int steps);
/// World::stateHash() as the 16 hex digits the benchmarks print.
std::string stateHashHex(std::uint64_t h);

}  // namespace interlock::studies
