// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/bench/bench_settle.hpp"

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "shapes/util/resources.hpp"
#include "studies/io/results_json.hpp"

namespace interlock::studies {

std::string stateHashHex(std::uint64_t h) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::string SettleBenchResult::json() const { return nlohmann::json(*this).dump(); }

SettleBenchResult runSettleBench(const scenes::SettleBoxParams& p, int steps) {
  using clk = std::chrono::steady_clock;
  SettleBenchResult r;
  const auto t0 = clk::now();
  auto w = scenes::makeSettleBox(p);
  w->step(0);  // build neighbours and initial forces outside the timed loop
  r.setup_s = std::chrono::duration<double>(clk::now() - t0).count();
  const int dense = steps / 5;
  const int rebuilds0 = w->neighbourRebuilds();
  const auto t1 = clk::now();
  w->step(steps - dense);
  const auto t2 = clk::now();
  w->step(dense);
  const auto t3 = clk::now();
  r.wall_s = std::chrono::duration<double>(t3 - t1).count();
  const double n = static_cast<double>(w->state().size());
  r.particle_steps_per_s = n * steps / r.wall_s;
  r.dense_particle_steps_per_s = dense > 0 ? n * dense / std::chrono::duration<double>(t3 - t2).count() : 0;
  r.contacts_per_particle = w->contactsPerParticle();
  r.peak_rss_mb = util::peakRssMb();
  for (const auto& [part, bytes] : w->memoryUse()) r.bytes_per_particle.emplace_back(part, bytes / n);
  r.pairs_per_particle = w->listedPairs() / n;
  r.neighbour_rebuilds = w->neighbourRebuilds() - rebuilds0;
  r.particles = static_cast<int>(n);
  r.steps = steps;
  r.threads = p.world.threads;
  r.dt_s = w->dt();
  r.profile = w->profile();
  // The final state's hash: an optimisation that keeps the physics keeps this (bit for bit).
  r.state_hash = stateHashHex(w->stateHash());
  return r;
}

}  // namespace interlock::studies
