// SPDX-License-Identifier: GPL-3.0-or-later
// interlock: command-line entry point. Each subcommand reports bad input with the file, the
// field and the fix, and exits non-zero.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "studies/cli/contact_json.hpp"
#include "bed/bedfile.hpp"
#include "bed/presets.hpp"
#include "studies/bed_study.hpp"
#include "studies/bench_settle.hpp"
#include "studies/config/bed_config.hpp"
#include "studies/config/wheel_config.hpp"
#include "studies/wheel_study.hpp"
#include "studies/config/yaml_check.hpp"
#include "studies/scorecard.hpp"
#include "studies/table.hpp"

using namespace interlock;

int main(int argc, char** argv) {
  CLI::App app{"interlock: DEM with polyhedral, tri-sphere and sphere grains"};
  app.require_subcommand(1);

  auto* sc = app.add_subcommand("scorecard", "verify every narrowphase backend against exact references");
  int pairs = 300;
  std::uint64_t seed = 1;
  std::string json_out;
  sc->add_option("--pairs", pairs, "random pairs per pair type")->check(CLI::PositiveNumber);
  sc->add_option("--seed", seed, "seed of the pair generator");
  sc->add_option("--json", json_out, "also write the scorecard as JSON to this file");

  auto* ct = app.add_subcommand("contact", "narrowphase queries from a JSON pair file");
  std::string pairs_file, backend_name = backendName(kDefaultBackend);
  bool generic = false;
  ct->add_option("PAIRS", pairs_file, "pair file")->required();
  ct->add_option("--backend", backend_name, "ccd-gjk-epa | ccd-mpr | fcl-libccd | fcl-indep | sat | ccd-gjk-epa-raw");
  ct->add_flag("--generic", generic, "use the backend also where an analytic override exists");

  auto* sh = app.add_subcommand("shape", "mass properties of a grain shape file (.obj/.stl/.xyz)");
  std::string shape_file;
  double scale = 1.0, density = 2875.0;
  sh->add_option("FILE", shape_file, "shape file")->required();
  sh->add_option("--scale", scale, "file units to metres (1e-3 for mm)");
  sh->add_option("--density", density, "kg/m^3");

  auto* tb = app.add_subcommand("table", "wheel performance table (DP, sinkage, torque vs slip and load)");
  std::string table_cfg;
  tb->add_option("CONFIG", table_cfg, "table config (YAML)")->required();

  auto* bench = app.add_subcommand("bench", "benchmarks");
  auto* settle = bench->add_subcommand("settle", "settling in a closed box under gravity (one JSON line)");
  bench->require_subcommand(1);
  std::string b_shape = "sphere";
  int b_particles = 20000, b_steps = 20000, b_threads = 2;
  double b_dt = 1e-5, b_size = 0;
  settle->add_option("--shape", b_shape, "sphere | trisphere | polyhedron")
      ->check(CLI::IsMember({"sphere", "trisphere", "polyhedron"}));
  settle->add_option("--particles", b_particles, "number of grains")->check(CLI::PositiveNumber);
  settle->add_option("--steps", b_steps, "time steps")->check(CLI::PositiveNumber);
  settle->add_option("--threads", b_threads, "OpenMP threads")->check(CLI::PositiveNumber);
  settle->add_option("--dt", b_dt, "time step [s] (benchmark A: 1e-5)")->check(CLI::PositiveNumber);
  settle->add_option("--size", b_size, "sphere radius / tri-sphere circumscribed radius / cube half-edge [m]");

  // Beds: one config/preset reader for bed, bed-fig3 and bed-matched.
  std::string bed_cfg, bed_preset, bed_out = "out/bed", bed_shapes = "sphere,trisphere,polyhedron";
  std::string bed_frictions = "0,0.1,0.2,0.4,0.6,0.9";
  int bed_threads = 2;
  long bed_seed = -1;
  auto bedOptions = [&](CLI::App* c, const char* out_default) {
    c->add_option("CONFIG", bed_cfg, "bed config (YAML); see studies/configs/bed_quick.yaml");
    c->add_option("--preset", bed_preset, "quick | paper (instead of a config)");
    c->add_option("--out", bed_out, "output folder")->default_str(out_default);
    c->add_option("--threads", bed_threads, "OpenMP threads")->check(CLI::PositiveNumber);
    c->add_option("--seed", bed_seed, "seed (overrides the config)");
  };
  auto* bd = app.add_subcommand("bed", "prepare a test bed: layered settling to a target packing density");
  bedOptions(bd, "out/bed");
  auto* bf3 = app.add_subcommand("bed-fig3", "packing reached vs settling friction per shape (Johnson et al. Fig. 3)");
  bedOptions(bf3, "out/fig3");
  bf3->add_option("--shapes", bed_shapes, "comma-separated shapes");
  bf3->add_option("--frictions", bed_frictions, "comma-separated friction coefficients");
  auto* bm = app.add_subcommand("bed-matched", "matched beds of several shapes for a shape comparison");
  bedOptions(bm, "out/matched");
  bm->add_option("--shapes", bed_shapes, "comma-separated shapes");
  auto* bi = app.add_subcommand("bed-info", "check a bed file and print its metadata");
  std::string bed_file;
  bi->add_option("FILE", bed_file, "bed file (.ilbed)")->required();

  auto* wh = app.add_subcommand("wheel", "single-wheel rig: one run or a slip sweep on one bed (the main job)");
  std::string wh_cfg, wh_preset, wh_out;
  std::vector<double> wh_slips;
  double wh_omega = 0;
  int wh_threads = 0;
  bool wh_resume = false;
  long wh_stop = 0;
  wh->add_option("CONFIG", wh_cfg, "wheel config (YAML); see studies/configs/wheel_quick.yaml");
  wh->add_option("--preset", wh_preset, "quick | paper (instead of a config)");
  wh->add_option("--slip", wh_slips, "slip(s) to run instead of the config's (driving > 0, braking < 0)");
  wh->add_option("--omega", wh_omega, "angular velocity [rad/s] instead of the config's");
  wh->add_option("--out", wh_out, "output folder");
  wh->add_option("--threads", wh_threads, "OpenMP threads");
  wh->add_flag("--resume", wh_resume, "continue from checkpoints; skip finished cases");
  wh->add_option("--stop-after-steps", wh_stop, "checkpoint and stop after this many wheel steps (split long runs into jobs)");
  bool wh_conv = false;
  wh->add_flag("--convergence", wh_conv,
               "convergence checks at the first slip: bed length, width, depth x1.5 and dt x0.5, each once");

  CLI11_PARSE(app, argc, argv);
  auto bedSpec = [&]() {
    if (!bed_cfg.empty() && !bed_preset.empty())
      throw std::invalid_argument("give a CONFIG or --preset, not both");
    bed::BedSpec s = bed_cfg.empty() ? bed::presetBed(bed_preset.empty() ? "quick" : bed_preset)
                                     : studies::loadBedSpec(bed_cfg);
    if (bed_seed >= 0) s.seed = static_cast<std::uint64_t>(bed_seed);
    s.threads = bed_threads;
    s.validate(bed_cfg.empty() ? "preset " + s.name : bed_cfg);
    return s;
  };
  auto splitList = [](const std::string& txt) {
    std::vector<std::string> v;
    std::stringstream ss(txt);
    for (std::string x; std::getline(ss, x, ',');)
      if (!x.empty()) v.push_back(x);
    return v;
  };
  auto shapeList = [&]() {
    std::vector<bed::GrainKind> v;
    for (const auto& x : splitList(bed_shapes)) v.push_back(scenes::grainKindFromName(x));
    return v;
  };
  try {
    if (*sc) {
      studies::ScorecardConfig cfg;
      cfg.pairs_per_type = pairs;
      cfg.seed = seed;
      std::cout << "interlock narrowphase scorecard: " << pairs
                << " seeded random pairs per type (grains 3-8 mm, up to 1 m from the origin, "
                   "most within 2 % of touching) + hard cases\n"
                << "reference: separating axes (polytopes), closed forms (spheres); default "
                   "backend: " << backendName(kDefaultBackend) << "\n\n";
      const auto rows = studies::runScorecard(cfg);
      studies::printScorecard(rows, std::cout);
      if (!json_out.empty()) {
        std::ofstream f(json_out);
        if (!f) throw std::runtime_error(json_out + ": cannot write the JSON output");
        f << studies::scorecardJson(rows) << "\n";
      }
      // The default backend serves the polytope pairs in production; sphere pairs use the
      // analytic overrides, for which the generic rows above are the cross-check.
      int bad = 0;
      for (const auto& r : rows)
        if (r.backend == backendName(kDefaultBackend) &&
            (r.pair_type == "poly-poly" || r.pair_type == "poly-triangle"))
          bad += r.failures + r.wrong_decisions + r.depth_over_tol;
      std::cout << "\nproduction path: " << backendName(kDefaultBackend)
                << " for polyhedron-polyhedron and polyhedron-triangle, analytic overrides for "
                   "sphere pairs (tri-spheres per sub-sphere)\n"
                << "default backend on polytope pairs: " << (bad ? "FAILS" : "passes")
                << " (zero failures, zero wrong decisions, depth within 1 %)\n";
      return bad ? 3 : 0;
    }
    if (*ct) {
      const auto b = backendFromName(backend_name);
      if (!b) {
        std::cerr << "interlock contact: unknown --backend '" << backend_name << "'; choose one of";
        for (Backend x : allBackends()) std::cerr << " " << backendName(x);
        std::cerr << "\n";
        return 2;
      }
      std::cout << cli::runContactJson(pairs_file, *b, generic) << "\n";
      return 0;
    }
    if (*settle) {
      scenes::SettleBoxParams p;
      p.kind = scenes::grainKindFromName(b_shape);
      p.particles = b_particles;
      p.world.threads = b_threads;
      p.world.dt = b_dt;
      // Benchmark A: spheres r = 2 mm, spacing 4.4 mm. Benchmark B: cubes of 4 mm, spacing 7.2 mm.
      if (p.kind == scenes::GrainKind::Sphere) p.size_m = 2e-3, p.spacing_m = 4.4e-3;
      if (p.kind == scenes::GrainKind::Polyhedron) p.size_m = 2e-3, p.spacing_m = 7.2e-3;
      if (p.kind == scenes::GrainKind::TriSphere) p.size_m = 3.9e-3;
      if (b_size > 0) p.size_m = b_size, p.spacing_m = 0;
      auto r = studies::runSettleBench(p, b_steps);
      r.shape = b_shape;
      std::cout << r.json() << std::endl;
      return 0;
    }
    if (*tb) {
      const auto cfg = studies::loadTableConfig(table_cfg);
      const auto rows = studies::buildTable(cfg);
      studies::writeTable(cfg, rows);
      std::printf("%10s %7s %10s %11s %11s %6s\n", "load_N", "slip", "DP_N", "sinkage_mm", "torque_Nm", "valid");
      for (const auto& r : rows)
        std::printf("%10.2f %7.3f %10.3f %11.3f %11.4f %6s\n", r.load_N, r.slip, r.dp_N,
                    1e3 * r.sinkage_m, r.torque_Nm, r.valid ? "yes" : "NO");
      std::printf("wrote %s and %s\n", cfg.csv_path.c_str(), cfg.json_path.c_str());
      return 0;
    }
    if (*bd) return studies::runBed(bedSpec(), bed_out);
    if (*wh) {
      if (!wh_cfg.empty() && !wh_preset.empty()) throw std::invalid_argument("give a CONFIG or --preset, not both");
      auto c = wh_cfg.empty() ? studies::presetWheel(wh_preset.empty() ? "quick" : wh_preset) : studies::loadWheelConfig(wh_cfg);
      for (double i : wh_slips)
        if (!(i > -1 && i <= 1)) throw std::invalid_argument("--slip " + std::to_string(i) + ": slip must be in (-1, 1]");
      if (!wh_slips.empty()) c.slips = wh_slips;
      if (wh_omega > 0) c.omegas = {wh_omega};
      if (!wh_out.empty()) c.out_dir = wh_out;
      if (wh_threads > 0) c.threads = wh_threads;
      c.stop_after_steps = wh_stop;
      if (wh_conv) return studies::runWheelConvergence(c, c.slips.front());
      try {
        return studies::runWheelSweep(c, wh_resume);
      } catch (const studies::StoppedEarly& e) {
        std::cerr << "interlock: " << e.what() << "\n";
        return 3;
      }
    }
    if (*bf3) {
      std::vector<double> mus;
      for (const auto& x : splitList(bed_frictions)) {
        std::size_t used = 0;
        double v = -1;
        try {
          v = std::stod(x, &used);
        } catch (const std::exception&) {
        }
        if (used != x.size() || v < 0) throw std::invalid_argument("--frictions: '" + x + "' is not a friction coefficient >= 0");
        mus.push_back(v);
      }
      return studies::runFig3(bedSpec(), shapeList(), mus, bed_out);
    }
    if (*bm) return studies::runMatched(bedSpec(), shapeList(), bed_out);
    if (*bi) {
      const auto b = bed::readBedFile(bed_file, 1);
      std::cout << b.meta << "\n{\"file\": \"" << bed_file << "\", \"grains\": " << b.world->state().size()
                << ", \"time_s\": " << b.world->time() << ", \"steps\": " << b.world->stepCount()
                << ", \"state_hash\": \"" << std::hex << b.world->stateHash() << std::dec << "\"}\n";
      return 0;
    }
    if (*sh) {
      const ConvexPolyhedron P = readPolyhedronFile(shape_file, scale);
      const MassProperties mp = P.massProperties(density);
      std::cout << "{\"vertices\": " << P.vertices().size() << ", \"faces\": " << P.numFaces()
                << ", \"volume_m3\": " << mp.volume_m3 << ", \"mass_kg\": " << mp.mass_kg
                << ", \"bounding_radius_m\": " << P.boundingRadius()
                << ", \"volume_equivalent_radius_m\": " << P.volumeEquivalentRadius()
                << ", \"principal_moments_kgm2\": [" << mp.principal_moments_kgm2[0] << ", "
                << mp.principal_moments_kgm2[1] << ", " << mp.principal_moments_kgm2[2] << "]}\n";
      return 0;
    }
  } catch (const InstabilityError& e) {
    std::cerr << "interlock: " << e.what() << "\n";
    return 4;
  } catch (const std::exception& e) {
    std::cerr << "interlock: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
