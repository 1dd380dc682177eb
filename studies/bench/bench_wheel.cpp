// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/bench/bench_wheel.hpp"

#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "bed/scenes.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "shapes/util/resources.hpp"
#include "studies/bench/bench_settle.hpp"
#include "studies/config/wheel_config.hpp"
#include "studies/io/results_json.hpp"
#include "studies/run/wheel_study.hpp"

namespace interlock::studies {

namespace fs = std::filesystem;

std::string WheelBenchResult::json() const { return nlohmann::json(*this).dump(); }

namespace {
// The counters are per thread (no atomics in the pair loop); OpenMP keeps its pool, so the same
// threads that ran the steps report here.
NarrowphaseCounters allThreadCounters(int threads) {
  NarrowphaseCounters s;
#pragma omp parallel num_threads(threads)
  {
    const NarrowphaseCounters c = narrowphaseCounters();
#pragma omp critical
    {
      s.queries += c.queries;
      s.epa_fallbacks += c.epa_fallbacks;
      s.sat_queries += c.sat_queries;
      s.sat_fallbacks += c.sat_fallbacks;
      s.sat_coherent += c.sat_coherent;
      s.sat_hinted += c.sat_hinted;
    }
  }
  return s;
}

World::Profile minus(const World::Profile& a, const World::Profile& b) {
  World::Profile d;
  d.integrate = a.integrate - b.integrate, d.neighbours = a.neighbours - b.neighbours;
  d.pairs = a.pairs - b.pairs, d.particles = a.particles - b.particles, d.serial = a.serial - b.serial;
  d.guard = a.guard - b.guard, d.mesh_thread = a.mesh_thread - b.mesh_thread;
  d.mesh_queries = a.mesh_queries - b.mesh_queries;
  return d;
}
}  // namespace

WheelBenchResult runWheelBench(const WheelBenchParams& p) {
  WheelRunConfig c = presetWheel("quick");
  // The shape comparison's matched beds: the quick box and layers, one volume-equivalent size.
  c.bed_spec.grain.kind = scenes::grainKindFromName(p.shape);  // names the shapes it knows if not one
  // Polyhedra under the 70 GPa wheel need half the bed's step (studies/configs/sweep_shapes.yaml).
  if (c.bed_spec.grain.kind == bed::GrainKind::Polyhedron) c.rig.dt_scale = 0.5;
  c.threads = p.threads;
  c.out_dir = p.out_dir + "/" + p.shape;
  const std::string bed_path = ensureBed(c, true);

  wheel::RigParams rp = c.rig;
  rp.slip = p.slip;
  rp.omega_rad_s = c.omegas.at(0);
  const double warmup_s = p.warmup_s >= 0 ? p.warmup_s : rp.ramp_time_s + rp.spinup_time_s;
  char name[96];
  std::snprintf(name, sizeof name, "/warm_slip%+.3f_t%.4f.ilck", p.slip, warmup_s);
  const std::string warm = c.out_dir + name;
  std::unique_ptr<wheel::Rig> rig;
  // A warm state older than the bed was made on another bed: made again.
  if (fs::exists(warm) && fs::last_write_time(warm) >= fs::last_write_time(bed_path)) {
    rig = wheel::Rig::resume(util::readFileBytes(warm), warm, rp, p.threads);
  } else {
    rig = rigOnBed(bed_path, rp, p.threads);
    const util::Stopwatch sw;
    std::cerr << "bench wheel: driving the wheel " << warmup_s << " s (simulated) to the timed state " << warm << "\n";
    while (rig->progress() * rig->plannedTime() < warmup_s)
      if (!rig->advance(50)) throw std::runtime_error("bench wheel: the run ended before the warm-up did");
    util::writeFileAtomic(warm, rig->checkpoint());
    std::cerr << "bench wheel: warm state written after " << util::timeText(sw.seconds()) << "\n";
  }
  World& w = rig->world();
  if (!p.backend.empty()) {
    const auto b = backendFromName(p.backend);
    if (!b) throw std::invalid_argument("bench wheel: unknown --backend '" + p.backend + "'");
    NarrowphaseOptions o = w.config().narrowphase;
    o.backend = *b;
    w.setNarrowphase(o);
  }
  WheelBenchResult r;
  r.shape = p.shape;
  r.backend = backendName(w.config().narrowphase.backend);
  r.warm_state = warm;
  r.slip = p.slip;
  r.warmup_s = warmup_s;
  r.warmup_steps = rig->stepsTaken();
  r.threads = p.threads;
  r.grains = static_cast<int>(w.state().size());
  r.dt_s = w.dt();
  // The first step after a load builds the neighbour list and the force tables: not timed.
  rig->advance(1);
  const World::Profile prof0 = w.profile();
  const NarrowphaseCounters nc0 = allThreadCounters(p.threads);
  const int reb0 = w.neighbourRebuilds();
  double contacts = 0, wheel = 0;
  const util::Stopwatch sw;
  for (long s = 0; s < p.steps; ++s) {
    if (!rig->advance(1)) throw std::runtime_error("bench wheel: the run ended during the timed steps; use fewer --steps");
    contacts += w.contactsPerParticle();
    wheel += w.meshLoad(rig->meshIndex()).contacts;
  }
  r.wall_s = sw.seconds();
  const NarrowphaseCounters nc1 = allThreadCounters(p.threads);
  r.steps = p.steps;
  r.profile = minus(w.profile(), prof0);
  r.generic_queries = nc1.queries - nc0.queries;
  r.epa_fallbacks = nc1.epa_fallbacks - nc0.epa_fallbacks;
  r.sat_queries = nc1.sat_queries - nc0.sat_queries;
  r.sat_fallbacks = nc1.sat_fallbacks - nc0.sat_fallbacks;
  r.sat_coherent = nc1.sat_coherent - nc0.sat_coherent;
  r.sat_hinted = nc1.sat_hinted - nc0.sat_hinted;
  r.neighbour_rebuilds = w.neighbourRebuilds() - reb0;
  r.us_per_grain_step = 1e6 * r.wall_s / (static_cast<double>(r.grains) * p.steps);
  r.contacts_per_particle = contacts / p.steps;
  r.wheel_contacts = wheel / p.steps;
  r.peak_rss_mb = util::peakRssMb();
  if (!rig->samples().empty()) r.wheel_x_m = rig->samples().back().x_m, r.sinkage_m = rig->samples().back().sinkage_m;
  r.state_hash = stateHashHex(w.stateHash());
  return r;
}

}  // namespace interlock::studies
