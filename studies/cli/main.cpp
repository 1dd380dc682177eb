// SPDX-License-Identifier: GPL-3.0-or-later
// interlock: command-line entry point. Each subcommand reports bad input with the file, the
// field and the fix, and exits non-zero.
#include <CLI/CLI.hpp>
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include "shapes/util/files.hpp"
#include "studies/cli/contact_json.hpp"
#include "bed/bedfile.hpp"
#include "bed/presets.hpp"
#include "studies/run/bed_study.hpp"
#include "studies/bench/bench_settle.hpp"
#include "studies/bench/bench_wheel.hpp"
#include "studies/sweep/wheel_jobs.hpp"
#include "studies/config/bed_config.hpp"
#include "studies/config/wheel_config.hpp"
#include "studies/run/wheel_study.hpp"
#include "studies/sweep/sweep.hpp"
#include "studies/calibrate/calibrate.hpp"
#include "studies/converge/converge.hpp"
#include "studies/verdict/verdict.hpp"
#include "studies/diagnose/diagnose.hpp"
#include "studies/config/yaml_check.hpp"
#include "studies/bench/scorecard_json.hpp"
#include "studies/table/table.hpp"
#include "studies/run/triaxial_study.hpp"

using namespace interlock;

namespace {
/// Runs a self-contained subcommand's body and exits with its code: 4 for an unstable run, 2 for
/// bad input (the message names the file, the field and the fix).
[[noreturn]] void exitWith(const std::function<int()>& body) {
  int rc = 0;
  try {
    rc = body();
  } catch (const InstabilityError& e) {
    std::cerr << "interlock: " << e.what() << "\n";
    rc = 4;
  } catch (const std::exception& e) {
    std::cerr << "interlock: error: " << e.what() << "\n";
    rc = 2;
  }
  std::cout.flush();
  std::exit(rc);
}
/// The flags every farm-run study shares (sweep, calibrate, converge, verdict): its config, the
/// output folder, jobs and threads, and (where the study has it) --report.
struct FarmFlags {
  std::string cfg, out;
  int jobs = 0, threads = 0;
  bool report = false;
};
CLI::App* addFarmCommand(CLI::App& app, const std::string& name, const std::string& help, const std::string& config_help,
                         FarmFlags& f, const std::string& report_help = "") {
  auto* c = app.add_subcommand(name, help);
  c->add_option("CONFIG", f.cfg, config_help)->required();
  c->add_option("--jobs", f.jobs, "cases at once on this machine (default: the config's; ignored under mpirun)");
  c->add_option("--threads", f.threads, "OpenMP threads per case");
  c->add_option("--out", f.out, "output folder (default: the config's)");
  if (!report_help.empty()) c->add_flag("--report", f.report, report_help);
  return c;
}

/// OpenMP threads that wait at a barrier spin before they sleep: libgomp's default is 300,000
/// turns (about a millisecond). With more runnable threads than cores (two interlock jobs on one
/// machine, a CI runner with tests in parallel) the waiting threads spend the time slices the
/// thread they wait for needs. On a 2-core VM beside two busy single-thread processes, the quick
/// sphere wheel case ran 23.5 us per grain-step under the default against 0.74 under 1,000 turns,
/// the polyhedral one 29.5 against 4.4; alone the two were within 3 % (docs/engine.md,
/// "OpenMP waits"). libgomp reads the setting once, as it loads, so it has to be in the
/// environment before this program starts: the program runs itself again, once, with it set.
/// A user's own OMP_WAIT_POLICY or GOMP_SPINCOUNT is left alone.
void boundOpenMpSpinning(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  if (setenv("GOMP_SPINCOUNT", "1000", 1) != 0) return;
  execv("/proc/self/exe", argv);
  // No /proc (or exec refused): go on with the default waits; results are the same, only the
  // speed under contention differs.
}
}  // namespace

// Large blocks always from mmap, so freed ones go back to the system. glibc otherwise raises its
// mmap threshold to the size of each large block freed (up to 32 MB), after which the neighbour
// list's arrays, rebuilt every few hundred steps at a slightly different size, come from the heap
// and leave freed holes there: peak RSS of 400,000 falling spheres after 2,000 steps was 1,018 B a
// sphere with the default and 825 B with this, at the same speed (docs/engine.md, 2026-12-21).
void keepLargeBlocksReturnable() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
#endif
}

int main(int argc, char** argv) {
  keepLargeBlocksReturnable();
  boundOpenMpSpinning(argv);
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
  double b_dt = 1e-5, b_size = 0, b_spacing = 0;
  settle->add_option("--shape", b_shape, "sphere | trisphere | polyhedron | ellipsoid")
      ->check(CLI::IsMember({"sphere", "trisphere", "polyhedron", "ellipsoid"}));
  settle->add_option("--particles", b_particles, "number of grains")->check(CLI::PositiveNumber);
  settle->add_option("--steps", b_steps, "time steps")->check(CLI::PositiveNumber);
  settle->add_option("--threads", b_threads, "OpenMP threads")->check(CLI::PositiveNumber);
  settle->add_option("--dt", b_dt, "time step [s] (benchmark A: 1e-5)")->check(CLI::PositiveNumber);
  settle->add_option("--size", b_size, "sphere radius / tri-sphere circumscribed radius / cube half-edge [m]");
  settle->add_option("--spacing", b_spacing, "lattice spacing [m] (default: the benchmark's, or 2.2 x the bounding radius)")
      ->check(CLI::PositiveNumber);
  auto* bwheel = bench->add_subcommand("wheel", "the quick wheel case on its settled bed, fixed steps from a cached state (one JSON line)");
  studies::WheelBenchParams bw;
  bwheel->add_option("--shape", bw.shape, "sphere | trisphere | polyhedron")
      ->check(CLI::IsMember({"sphere", "trisphere", "polyhedron"}));
  bwheel->add_option("--slip", bw.slip, "slip of the case")->check(CLI::Range(-0.95, 0.99));
  bwheel->add_option("--warmup-s", bw.warmup_s, "simulated seconds before the timed steps (default: ramp + spin-up)");
  bwheel->add_option("--steps", bw.steps, "timed steps")->check(CLI::PositiveNumber);
  bwheel->add_option("--threads", bw.threads, "OpenMP threads")->check(CLI::PositiveNumber);
  bwheel->add_option("--out", bw.out_dir, "folder for the cached beds and warm states")->default_str("out/bench-wheel");
  bwheel->add_option("--backend", bw.backend, "narrowphase backend (default: the production one)");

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
  bool bed_resume = false;
  bd->add_flag("--resume", bed_resume, "continue from the layer checkpoint OUT/bed.ilck of a killed run");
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
  auto* bt = app.add_subcommand("bed-tile", "copies of a prepared bed side by side: a settled column tiled to a full-size floor");
  std::string tile_in, tile_out = "out/bed-tiled";
  int tile_nx = 1, tile_ny = 1;
  bt->add_option("FILE", tile_in, "bed file (.ilbed) to tile")->required();
  bt->add_option("--nx", tile_nx, "copies along x (the wheel's travel)")->check(CLI::Range(1, 1000));
  bt->add_option("--ny", tile_ny, "copies along y")->check(CLI::Range(1, 1000));
  bt->add_option("--out", tile_out, "output folder (bed.ilbed, bed.json)")->default_str("out/bed-tiled");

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
  wh->add_option("--threads", wh_threads, "OpenMP threads per case");
  int wh_jobs = 0;
  wh->add_option("--jobs", wh_jobs, "cases at once, as processes (the bed uses jobs x threads)")->check(CLI::PositiveNumber);
  wh->add_flag("--resume", wh_resume, "continue from checkpoints; skip finished cases");
  wh->add_option("--stop-after-steps", wh_stop, "checkpoint and stop after this many wheel steps (split long runs into jobs)");
  bool wh_conv = false;
  wh->add_flag("--convergence", wh_conv,
               "convergence checks at the first slip: bed length, width, depth x1.5 and dt x0.5, each once");

  // interlock sweep / calibrate: many wheel cases over a task farm (local jobs or mpirun ranks).
  FarmFlags swf, calf, cvf, vdf;
  auto* sw = addFarmCommand(app, "sweep", "wheel cases (variants x slips) in parallel or under mpirun; resumable; one report",
                            "sweep config (YAML); see studies/configs/sweep_shapes.yaml", swf,
                            "run nothing: write the tables, plot and report from the cases finished so far");
  auto* sy = app.add_subcommand("synth-data", "synthetic measured data (CSV) from a finished sweep variant plus seeded noise");
  std::string sy_dir, sy_out, sy_source, sy_soil = "DEM bed of the sweep's config", sy_wheel;
  double sy_dp_sd = 2.0, sy_sink_sd_mm = 1.0, sy_tq_sd = 0;
  bool sy_same_bed = false;
  std::uint64_t sy_seed = 1;
  sy->add_option("SWEEP_DIR", sy_dir, "output folder of a finished interlock sweep")->required();
  std::vector<std::string> sy_variants;
  sy->add_option("--variant", sy_variants, "which variant (default: base); several: repeated runs, averaged (the data say runs: N)");
  sy->add_option("--dp-sd-N", sy_dp_sd, "noise and stated spread of DP [N]");
  sy->add_option("--sinkage-sd-mm", sy_sink_sd_mm, "noise and stated spread of sinkage [mm]");
  sy->add_option("--torque-sd-Nm", sy_tq_sd, "noise and stated spread of torque [N m] (default 0: no torque columns)");
  sy->add_flag("--same-bed", sy_same_bed,
               "accept variants that share a bed (their spread then misses the bed-to-bed scatter of a real repeat)");
  sy->add_option("--seed", sy_seed, "noise seed");
  sy->add_option("--source", sy_source, "source text for the header (default names the sweep and variant)");
  sy->add_option("--soil", sy_soil, "soil text for the header");
  sy->add_option("--wheel", sy_wheel, "wheel text for the header");
  sy->add_option("--out", sy_out, "CSV to write")->required();
  auto* cal = addFarmCommand(app, "calibrate", "grid over packing x friction against measured data, then prediction at the other slips",
                             "calibration config (YAML); see studies/configs/calibrate_quick.yaml", calf);
  auto* cv = addFarmCommand(app, "converge", "one factor at a time: does changing it move DP and sinkage beyond max(5 %, 2 SE)?",
                            "convergence config (YAML); see studies/configs/converge_quick.yaml", cvf,
                            "run nothing: analyse the cases finished so far");
  auto* vd = addFarmCommand(app, "verdict",
                            "the shape question: matched beds per column, realisations, low-slip differences with intervals",
                            "verdict config (YAML); see studies/configs/verdict_quick.yaml", vdf,
                            "run nothing: analyse the cases finished so far");

  // interlock diagnose: what the baseline gets wrong against measured data, the cause, the gain
  // (studies/diagnose/diagnose.hpp). Self-contained like triaxial below.
  {
    struct DiagnoseOptions {
      std::string measured, baseline, plan, out, runs;
      int jobs = 0, threads = 0;
      std::vector<double> fit_slips;
      bool no_triaxial = false;
      long long seed = -1;
    };
    auto o = std::make_shared<DiagnoseOptions>();
    auto* dg = app.add_subcommand("diagnose", "what the simulation gets wrong against measured data, the cause, the gain");
    dg->add_option("MEASURED", o->measured, "measured wheel data (CSV, studies/io/measured.hpp)")->required();
    dg->add_option("--baseline", o->baseline, "the baseline wheel config (YAML), e.g. studies/configs/wheel_quick.yaml")
        ->required();
    dg->add_option("--plan", o->plan, "diagnosis plan (YAML): fit slips, replicates, candidates, triaxial; see studies/diagnose/diagnose.hpp");
    dg->add_option("--out", o->out, "output folder (default: the plan's, else out/diagnose)");
    dg->add_option("--runs", o->runs, "folder of the case runs (default <out>/runs; share it to reuse runs)");
    dg->add_option("--jobs", o->jobs, "cases at once on this machine (ignored under mpirun)");
    dg->add_option("--threads", o->threads, "OpenMP threads per case");
    dg->add_option("--fit-slips", o->fit_slips, "slips that choose each candidate's level (default: measured slips <= 0.5)");
    dg->add_flag("--no-triaxial", o->no_triaxial, "skip the triaxial evidence");
    dg->add_option("--seed", o->seed, "seed of every bootstrap (p-value, gains, selection null); default: the plan's");
    dg->callback([o]() {
      exitWith([&]() {
        auto c = studies::loadDiagnoseConfig(o->measured, o->baseline, o->plan);
        if (!o->out.empty()) c.out_dir = o->out;
        if (!o->runs.empty()) c.runs_dir = o->runs;
        if (!o->fit_slips.empty()) {
          const auto m = studies::readMeasured(o->measured);
          for (double s : o->fit_slips)
            if (!m.at(s))
              throw std::invalid_argument("--fit-slips: slip " + std::to_string(s) + " is not in the measured data " + o->measured);
          c.fit_slips = o->fit_slips;
        }
        if (o->no_triaxial) c.triaxial = false;
        if (o->seed >= 0) c.seed = static_cast<std::uint64_t>(o->seed);
        return studies::runDiagnose(c, o->jobs, o->threads);
      });
    });
  }

  // interlock triaxial: the triaxial test per shape (bed/triaxial.hpp, studies/run/triaxial_study.hpp).
  // Self-contained: its callback runs the study once parsing is done and exits with its code, so
  // nothing else in main needs to know about it.
  {
    struct TriaxialOptions {
      std::string shape = "all", preset = "quick", out = "out/triaxial";
      int grains = 0, threads = 2;
      double confining_kPa = 0, friction = -1, prep_friction = -1;
      long seed = -1;
    };
    auto o = std::make_shared<TriaxialOptions>();
    auto* tx = app.add_subcommand("triaxial", "triaxial compression of the bed material per grain shape (Johnson et al. Fig. 7)");
    tx->add_option("--shape", o->shape, "sphere | trisphere | polyhedron | all")
        ->check(CLI::IsMember({"sphere", "trisphere", "polyhedron", "all"}));
    tx->add_option("--preset", o->preset, "quick");
    tx->add_option("--grains", o->grains, "grains in the sample (default: the preset's)")->check(CLI::PositiveNumber);
    tx->add_option("--confining-kPa", o->confining_kPa, "confining pressure sigma3 [kPa] (default 10)")->check(CLI::PositiveNumber);
    tx->add_option("--friction", o->friction, "interparticle friction while shearing (default 0.8)")->check(CLI::NonNegativeNumber);
    tx->add_option("--prep-friction", o->prep_friction, "interparticle friction while preparing (default 0.1)")
        ->check(CLI::NonNegativeNumber);
    tx->add_option("--out", o->out, "output folder")->default_str("out/triaxial");
    tx->add_option("--threads", o->threads, "OpenMP threads")->check(CLI::PositiveNumber);
    tx->add_option("--seed", o->seed, "seed of the deposit");
    tx->callback([o]() {
      exitWith([&]() {
        bed::TriaxialSpec s = studies::presetTriaxial(o->preset);
        if (o->grains > 0) s.grains = o->grains;
        if (o->confining_kPa > 0) s.confining_Pa = 1e3 * o->confining_kPa;
        if (o->friction >= 0) s.friction = o->friction;
        if (o->prep_friction >= 0) s.prep_friction = o->prep_friction;
        if (o->seed >= 0) s.seed = static_cast<std::uint64_t>(o->seed);
        s.threads = o->threads;
        s.validate("interlock triaxial");
        std::vector<bed::GrainKind> shapes;
        if (o->shape == "all")
          shapes = {bed::GrainKind::Sphere, bed::GrainKind::TriSphere, bed::GrainKind::Polyhedron};
        else
          shapes = {scenes::grainKindFromName(o->shape)};
        return studies::runTriaxialStudy(s, shapes, o->out);
      });
    });
  }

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
      ScorecardConfig cfg;
      cfg.pairs_per_type = pairs;
      cfg.seed = seed;
      std::cout << "interlock narrowphase scorecard: " << pairs
                << " seeded random pairs per type (grains 3-8 mm, up to 1 m from the origin, "
                   "most within 2 % of touching) + hard cases\n"
                << "reference: separating axes (polytopes), closed forms (spheres); default "
                   "backend: " << backendName(kDefaultBackend) << "\n\n";
      const auto rows = runScorecard(cfg);
      printScorecard(rows, std::cout);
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
      // Ellipsoids: semi-axes 2, 1.5, 1 mm (the settle box scales (1, 0.75, 0.5) by size).
      if (p.kind == scenes::GrainKind::Ellipsoid) p.size_m = 2e-3;
      if (b_size > 0) p.size_m = b_size, p.spacing_m = 0;
      if (b_spacing > 0) p.spacing_m = b_spacing;
      auto r = studies::runSettleBench(p, b_steps);
      r.shape = b_shape;
      std::cout << r.json() << std::endl;
      return 0;
    }
    if (*bwheel) {
      std::cout << studies::runWheelBench(bw).json() << std::endl;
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
      for (const auto& w : studies::slipResponseWarnings(cfg)) std::fprintf(stderr, "%s\n", w.c_str());
      return 0;
    }
    if (*bd) return studies::runBed(bedSpec(), bed_out, bed_resume);
    if (*sw) {
      auto plan = studies::loadSweepConfig(swf.cfg);
      if (!swf.out.empty()) plan.out_dir = swf.out;
      plan.report_only = swf.report;
      return studies::runSweep(plan, swf.jobs, swf.threads);
    }
    if (*sy) {
      if (sy_variants.empty()) sy_variants = {"base"};
      std::vector<studies::VariantResult> vs;
      std::string names;
      for (const auto& n : sy_variants) vs.push_back(studies::readVariant(sy_dir, n)), names += (names.empty() ? "" : "+") + n;
      // A repeat in the lab is a fresh bed: variants on one bed (the wheel started elsewhere)
      // miss the bed-to-bed scatter, and the data's spread would understate a real repeat's.
      std::map<std::string, std::string> bed_of;
      for (const auto& n : sy_variants) {
        const std::string b = studies::variantBed(sy_dir, n);
        if (b.empty()) continue;
        if (bed_of.count(b) && !sy_same_bed)
          throw std::invalid_argument("--variant " + n + " and --variant " + bed_of[b] + " ran on the same bed (" + b +
                                      "); a repeated run needs a fresh bed (a variant with another bed seed: set: {bed: "
                                      "{bed: {seed: N}}}), or pass --same-bed to accept a spread without bed-to-bed scatter");
        bed_of[b] = n;
      }
      if (vs.size() == 1)
        std::fprintf(stderr, "synth-data: one variant: the spread is the noise alone (a real repeat would also scatter "
                             "from bed to bed); give several variants on beds of other seeds\n");
      char src[512];
      std::snprintf(src, sizeof src, "synthetic: interlock sweep %s variant %s + Gaussian noise (sd %g N, %g mm%s, seed %llu)",
                    sy_dir.c_str(), names.c_str(), sy_dp_sd, sy_sink_sd_mm,
                    sy_tq_sd > 0 ? (", " + std::to_string(sy_tq_sd) + " N m").c_str() : "",
                    static_cast<unsigned long long>(sy_seed));
      const auto d = studies::synthesize(vs, sy_dp_sd, 1e-3 * sy_sink_sd_mm, sy_seed,
                                         {{"wheel", sy_wheel.empty() ? "the sweep's wheel" : sy_wheel},
                                          {"soil", sy_soil},
                                          {"source", sy_source.empty() ? std::string(src) : sy_source}},
                                         sy_tq_sd);
      util::writeFileAtomic(sy_out, studies::measuredCsv(d));
      std::printf("wrote %s: %zu slips\n", sy_out.c_str(), d.points.size());
      return 0;
    }
    if (*vd) {
      auto c = studies::loadVerdictConfig(vdf.cfg);
      if (!vdf.out.empty()) c.out_dir = vdf.out;
      c.report_only = vdf.report;
      return studies::runVerdict(c, vdf.jobs, vdf.threads);
    }
    if (*cv) {
      auto c = studies::loadConvergeConfig(cvf.cfg);
      if (!cvf.out.empty()) c.out_dir = cvf.out;
      c.report_only = cvf.report;
      return studies::runConverge(c, cvf.jobs, cvf.threads);
    }
    if (*cal) {
      auto c = studies::loadCalibrationConfig(calf.cfg);
      if (!calf.out.empty()) c.out_dir = calf.out;
      return studies::runCalibration(c, calf.jobs, calf.threads);
    }
    if (*wh) {
      if (!wh_cfg.empty() && !wh_preset.empty()) throw std::invalid_argument("give a CONFIG or --preset, not both");
      auto c = wh_cfg.empty() ? studies::presetWheel(wh_preset.empty() ? "quick" : wh_preset) : studies::loadWheelConfig(wh_cfg);
      for (double i : wh_slips)
        if (!(i > -1 && i <= 1)) throw std::invalid_argument("--slip " + std::to_string(i) + ": slip must be in (-1, 1]");
      if (!wh_slips.empty()) c.slips = wh_slips;
      if (wh_omega > 0) c.omegas = {wh_omega};
      if (!wh_out.empty()) c.out_dir = wh_out;
      if (wh_threads > 0) c.threads = wh_threads;
      if (wh_jobs > 0) c.jobs = wh_jobs;
      c.stop_after_steps = wh_stop;
      if (wh_conv) return studies::runWheelConvergence(c, c.slips.front());
      try {
        return studies::runWheelSweepJobs(c, wh_resume);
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
    if (*bt) return studies::runBedTile(tile_in, tile_nx, tile_ny, tile_out);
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
