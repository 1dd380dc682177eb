// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// `interlock bench wheel`: the quick wheel case on its settled bed, timed for a fixed number of
/// steps from a fixed state, so that two builds (or two backends) are compared on the same work.
///
/// The bed is the quick preset's with the chosen shape at the same volume-equivalent size (the
/// shape comparison's matched footing: studies/configs/sweep_shapes.yaml), prepared once and
/// cached in OUT/bed.ilbed. The wheel is placed and driven for `warmup_s` simulated seconds
/// (default: the load ramp and the spin-up, so the timed steps are at full speed, slip and load);
/// that state is cached as a rig checkpoint (OUT/warm_*.ilck), so every later run, by any build
/// that reads the format, starts from the same bits. Then `steps` steps are timed.
#include <string>

#include "contact/narrowphase.hpp"
#include "integrate/world.hpp"

namespace interlock::studies {

struct WheelBenchParams {
  std::string shape = "polyhedron";  ///< sphere | trisphere | polyhedron
  double slip = 0.3;
  double warmup_s = -1;              ///< simulated seconds before timing (< 0: ramp + spin-up)
  long steps = 1000;                 ///< timed steps
  int threads = 2;
  std::string out_dir = "out/bench-wheel";
  std::string backend;               ///< empty: the production default
};

struct WheelBenchResult {
  std::string shape, backend, state_hash, warm_state;
  int grains = 0, threads = 0;
  long steps = 0, warmup_steps = 0, neighbour_rebuilds = 0;
  double slip = 0, dt_s = 0, warmup_s = 0, wall_s = 0, us_per_grain_step = 0, peak_rss_mb = 0;
  double contacts_per_particle = 0, wheel_contacts = 0;  ///< mean over the timed steps
  double wheel_x_m = 0, sinkage_m = 0;                   ///< at the end (the state was the same)
  World::Profile profile;                                ///< over the timed steps only [s]
  long generic_queries = 0, epa_fallbacks = 0;           ///< narrowphase counters, all threads
  long sat_queries = 0, sat_fallbacks = 0;               ///< polyhedron pairs by the pruned SAT
  long sat_coherent = 0;                                 ///< ... answered by last step's certified facet
  long sat_hinted = 0;                                   ///< ... of which found by the pair's kept facet index
  std::string json() const;
};

WheelBenchResult runWheelBench(const WheelBenchParams& p);

}  // namespace interlock::studies
