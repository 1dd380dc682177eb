// SPDX-License-Identifier: GPL-3.0-or-later
// ns per narrowphase query, per backend and pair type, cold and warm-started.
//
// Scenes: 256 seeded pairs per type in the contact regime (scenes::randomPairs). "Warm" models a
// DEM step: the pair moves by 1e-4 of the grain size and turns by 1e-3 rad, and the query gets
// the previous step's normal or separating direction (an exact early out when it still
// separates, else GJK's first direction); "cold" runs the same moved poses without it.
#include <benchmark/benchmark.h>

#include <map>

#include "contact/scenes.hpp"

using namespace interlock;

namespace {
struct Set {
  std::vector<scenes::PairCase> cases;
  std::vector<Pose> moved_b;
  std::vector<Vec3> warm;
};

const Set& sceneSet(scenes::PairType t) {
  static std::map<scenes::PairType, Set> sets;
  auto it = sets.find(t);
  if (it != sets.end()) return it->second;
  Set s;
  scenes::RandomPairConfig rc;
  rc.seed = 99;
  rc.deep_fraction = 0.0;
  s.cases = scenes::randomPairs(t, 256, rc);
  for (const auto& pc : s.cases) {
    Pose X = pc.Xb;
    X.position_m += Vec3(1, -1, 0.5).normalized() * (1e-4 * pc.size_m);
    X.orientation = (Quat(Eigen::AngleAxisd(1e-3, Vec3::UnitZ())) * X.orientation).normalized();
    s.moved_b.push_back(X);
    // Previous step: the query at the unmoved pose leaves its normal or separating direction.
    Manifold m;
    NarrowphaseOptions o;
    o.analytic = false;
    Vec3 w = (pc.Xb.position_m - pc.Xa.position_m).normalized();
    o.warm_dir = &w;
    collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, o, m);
    s.warm.push_back(w);
  }
  return sets.emplace(t, std::move(s)).first->second;
}

void BM_Query(benchmark::State& state, Backend b, scenes::PairType t, bool warm, bool analytic) {
  const Set& s = sceneSet(t);
  std::vector<Vec3> w = s.warm;
  NarrowphaseOptions o;
  o.backend = b;
  o.analytic = analytic;
  size_t i = 0;
  long contacts = 0;
  const long q0 = narrowphaseCounters().queries;
  for (auto _ : state) {
    const auto& pc = s.cases[i];
    Manifold m;
    Vec3 wd = w[i];
    o.warm_dir = warm ? &wd : nullptr;
    collide(pc.a.ref(), pc.Xa, pc.b.ref(), s.moved_b[i], o, m);
    contacts += m.n;
    benchmark::DoNotOptimize(m);
    if (++i == s.cases.size()) i = 0;
  }
  state.counters["libccd_runs_per_query"] = benchmark::Counter(
      static_cast<double>(narrowphaseCounters().queries - q0) / static_cast<double>(state.iterations()));
  state.counters["contacts_per_query"] =
      benchmark::Counter(static_cast<double>(contacts) / static_cast<double>(state.iterations()));
}

int registerAll() {
  using scenes::PairType;
  for (PairType t : {PairType::PolyPoly, PairType::PolyTriangle, PairType::SpherePoly,
                     PairType::SphereTriangle, PairType::SphereSphere, PairType::TriSpherePoly}) {
    const bool poly = t == PairType::PolyPoly || t == PairType::PolyTriangle;
    for (Backend b : allBackends()) {
      if (b == Backend::CcdGjkEpaRaw) continue;
      if (b == Backend::Sat && !poly) continue;
      for (bool warm : {false, true}) {
        if (warm && (b == Backend::Sat || b == Backend::CcdMpr)) continue;  // no warm start
        const std::string name = std::string(scenes::pairTypeName(t)) + "/" + backendName(b) +
                                 (warm ? "/warm" : "/cold");
        benchmark::RegisterBenchmark(name.c_str(), BM_Query, b, t, warm, false);
      }
    }
    // The production cells: analytic overrides (poly-poly: the pruned SAT, cold and warm-started).
    if (t != PairType::PolyTriangle) {
      const std::string name = std::string(scenes::pairTypeName(t)) + "/analytic";
      benchmark::RegisterBenchmark(name.c_str(), BM_Query, kDefaultBackend, t, false, true);
      if (t == PairType::PolyPoly)
        benchmark::RegisterBenchmark((name + "/warm").c_str(), BM_Query, kDefaultBackend, t, true, true);
    }
  }
  return 0;
}
const int registered = registerAll();
}  // namespace

BENCHMARK_MAIN();
