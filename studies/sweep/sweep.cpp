// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/sweep/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>

#include "bed/bedfile.hpp"
#include "shapes/util/binio.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "studies/plots/run_plot.hpp"
#include "studies/run/bed_study.hpp"
#include "studies/config/yaml_check.hpp"
#include "studies/io/json_file.hpp"
#include "studies/table/table.hpp"

namespace interlock::studies {

using yamlcheck::relativeTo;
using nlohmann::json;
using yamlcheck::ConfigError;
using yamlcheck::Reader;
namespace fs = std::filesystem;

const CaseResult* caseAt(const VariantResult& v, double slip) {
  for (const auto& k : v.cases)
    if (k.omega_rad_s == v.cases.front().omega_rad_s && std::abs(k.slip - slip) < 1e-9) return &k;
  return nullptr;
}

Misfit misfitOf(const VariantResult& v, const MeasuredData& m, const std::vector<double>& slips) {
  Misfit f;
  double sdp = 0, ssk = 0;
  for (const auto& c : v.cases) {
    if (!v.cases.empty() && c.omega_rad_s != v.cases.front().omega_rad_s) continue;
    const MeasuredPoint* p = m.at(c.slip);
    if (!p) continue;
    if (!slips.empty() && std::none_of(slips.begin(), slips.end(), [&](double s) { return std::abs(s - c.slip) < 1e-9; }))
      continue;
    const auto& S = c.summary;
    Misfit::Point q{c.slip, S.dp_N, p->dp_N, std::hypot(m.se(p->dp_sd_N), S.dp_se_N), S.sinkage_m, p->sinkage_m,
                    std::hypot(m.se(p->sinkage_sd_m), S.sinkage_se_m), S.steady};
    // Only the quantities the data have (a DP-only or sinkage-only file scores on what it has).
    if (m.has_dp) {
      sdp += std::pow(q.dp_sim_N - q.dp_meas_N, 2);
      f.chi2 += std::pow((q.dp_sim_N - q.dp_meas_N) / q.dp_sigma_N, 2);
    }
    if (m.has_sinkage) {
      ssk += std::pow(q.sink_sim_m - q.sink_meas_m, 2);
      f.chi2 += std::pow((q.sink_sim_m - q.sink_meas_m) / q.sink_sigma_m, 2);
    }
    f.points.push_back(q);
  }
  if (!f.points.empty()) {
    f.rmse_dp_N = std::sqrt(sdp / f.points.size());
    f.rmse_sinkage_m = std::sqrt(ssk / f.points.size());
  }
  f.n = (m.has_dp + m.has_sinkage) * static_cast<int>(f.points.size());
  return f;
}

MeasuredData synthesize(const VariantResult& v, double dp_sd_N, double sinkage_sd_m, std::uint64_t seed,
                        std::map<std::string, std::string> meta, double torque_sd_Nm) {
  return synthesize(std::vector<VariantResult>{v}, dp_sd_N, sinkage_sd_m, seed, std::move(meta), torque_sd_Nm);
}

MeasuredData synthesize(const std::vector<VariantResult>& runs, double dp_sd_N, double sinkage_sd_m, std::uint64_t seed,
                        std::map<std::string, std::string> meta, double torque_sd_Nm) {
  if (!(dp_sd_N > 0) || !(sinkage_sd_m > 0)) throw std::invalid_argument("synthetic data: the spreads must be > 0");
  if (torque_sd_Nm < 0) throw std::invalid_argument("synthetic data: the torque spread must be > 0 (or 0: no torque)");
  if (runs.empty()) throw std::invalid_argument("synthetic data: no variant given");
  for (const auto& v : runs)
    if (v.cases.empty()) throw std::invalid_argument("synthetic data: variant '" + v.name + "' has no finished case");
  SeededGauss gauss(seed);
  MeasuredData d;
  d.meta = std::move(meta);
  d.load_N = runs.front().cases.front().summary.load_N;
  d.has_torque = torque_sd_Nm > 0;
  const int n = static_cast<int>(runs.size());
  if (n > 1) d.meta["runs"] = std::to_string(n), d.runs = n;
  // Each variant is one repeated run, measured with noise; a row is their mean and its spread
  // their standard deviation (never below the noise's), as a lab reports repeated tests.
  const auto& first = runs.front();
  for (const auto& c : first.cases) {
    if (c.omega_rad_s != first.cases.front().omega_rad_s) continue;
    std::vector<double> dp, sk, tq;
    for (const auto& v : runs)
      for (const auto& k : v.cases)
        if (std::abs(k.slip - c.slip) < 1e-9 && k.omega_rad_s == c.omega_rad_s) {
          dp.push_back(k.summary.dp_N + dp_sd_N * gauss());
          sk.push_back(k.summary.sinkage_m + sinkage_sd_m * gauss());
          // Drawn after DP and sinkage, so data without torque keep their noise draws.
          if (d.has_torque) tq.push_back(k.summary.torque_Nm + torque_sd_Nm * gauss());
          break;
        }
    if (static_cast<int>(dp.size()) != n) continue;  // a slip every run has
    auto meanSd = [&](const std::vector<double>& x, double floor_sd, double& sd) {
      double m = 0, ss = 0;
      for (double y : x) m += y / n;
      for (double y : x) ss += (y - m) * (y - m);
      sd = n > 1 ? std::max(floor_sd, std::sqrt(ss / (n - 1))) : floor_sd;
      return m;
    };
    MeasuredPoint p;
    p.slip = c.slip;
    p.dp_N = meanSd(dp, dp_sd_N, p.dp_sd_N);
    p.sinkage_m = meanSd(sk, sinkage_sd_m, p.sinkage_sd_m);
    if (d.has_torque) p.torque_Nm = meanSd(tq, torque_sd_Nm, p.torque_sd_Nm);
    d.points.push_back(p);
  }
  if (d.points.empty()) throw std::invalid_argument("synthetic data: the variants share no slip");
  std::sort(d.points.begin(), d.points.end(), [](auto& a, auto& b) { return a.slip < b.slip; });
  return d;
}

double SeededGauss::uniform() {
  std::uint64_t z = (x_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
}
double SeededGauss::operator()() {
  const double u = uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * uniform());
}

std::string variantBed(const std::string& dir, const std::string& variant) {
  const std::string p = dir + "/" + variant + "/variant.yaml";
  if (!fs::exists(p)) return "";
  try {
    const YAML::Node n = YAML::LoadFile(p);
    YAML::Emitter e;
    e << YAML::Flow << n["bed"];
    return e.c_str();
  } catch (const std::exception& ex) {
    throw std::runtime_error(p + ": cannot read the variant's config (" + std::string(ex.what()) + "); rerun the sweep");
  }
}

VariantResult readVariant(const std::string& dir, const std::string& variant) {
  const std::string p = dir + "/sweep.json";
  const json j = readJsonFile(p, "cannot open (give the output folder of a finished interlock sweep)");
  std::string names;
  for (const auto& v : j.at("variants")) {
    names += (names.empty() ? "" : ", ") + v.at("name").get<std::string>();
    if (v.at("name") != variant) continue;
    VariantResult r;
    r.name = variant;
    r.complete = v.value("complete", true);
    for (const auto& c : v.at("cases")) r.cases.push_back(readCaseSummary(c.at("dir").get<std::string>()));
    return r;
  }
  throw std::runtime_error(p + ": no variant '" + variant + "' (it has: " + names + ")");
}

namespace {


/// Maps merge key by key (recursively); anything else in `over` replaces.
YAML::Node mergeYaml(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string k = kv.first.as<std::string>();
    const YAML::Node cur = out[k];
    out[k] = cur.IsDefined() && !cur.IsNull() ? mergeYaml(cur, kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

/// "Now" on the clock that stamps files in `dir` (created if missing): the mtime of a marker
/// file written there and removed again. Comparable with other files' mtimes in that folder, to
/// the tick, where the process clock is not (see the bed-state check in runSweep).
fs::file_time_type filesystemNow(const std::string& dir, const std::string& host) {
  fs::create_directories(dir);
  const std::string marker = dir + "/.clock." + host + "." + std::to_string(getpid());
  std::ofstream(marker) << "\n";
  std::error_code ec, ignored;
  const auto t = fs::last_write_time(marker, ec);
  fs::remove(marker, ignored);
  return ec ? fs::file_time_type::clock::now() : t;  // a folder we cannot write: the process clock
}

std::string hex8(std::uint64_t h) {
  char b[20];
  std::snprintf(b, sizeof b, "%08llx", static_cast<unsigned long long>(h & 0xffffffffULL));
  return b;
}

}  // namespace

BaseConfig readBase(const Reader& r, const std::string& path) {
  BaseConfig b;
  b.path = path;
  if (r.has("base") && r.has("preset")) r.fail("preset", "give a base config or a preset, not both");
  if (r.has("base")) {
    b.path = relativeTo(path, r.text("base"));
    b.text = b.path;
    std::error_code ec;
    if (fs::is_directory(b.path, ec)) r.fail("base", "'" + b.path + "' is a folder; give a wheel config file");
    try {
      b.node = YAML::LoadFile(b.path);
    } catch (const YAML::BadFile&) {
      r.fail("base", "cannot open the wheel config '" + b.path + "' (paths are relative to " + path + ")");
    } catch (const YAML::Exception& e) {
      throw ConfigError(b.path + ": not valid YAML (" + e.what() + ") (base of " + path + ")");
    }
    if (!b.node.IsMap()) throw ConfigError(b.path + ": expected a wheel config (a map of sections) (base of " + path + ")");
  } else {
    b.node["preset"] = r.text("preset", "quick");
    b.text = "preset " + b.node["preset"].as<std::string>();
  }
  return b;
}

SweepVariant makeVariant(const std::string& path, const BaseConfig& b, const std::string& name, const YAML::Node& set) {
  SweepVariant v;
  v.name = name;
  const YAML::Node merged = mergeYaml(b.node, set);
  v.cfg = loadWheelConfig(Reader(path + " (variant '" + name + "' over " + b.text + ")", merged), b.path);
  v.cfg.source = path + " variant " + name;
  YAML::Node key = YAML::Clone(merged);
  key.remove("output"), key.remove("threads");  // where and how fast, not what
  if (key["rig"].IsMap()) key["rig"].remove("slips"), key["rig"].remove("omegas_rad_s");  // a case folder is one slip and omega
  YAML::Emitter e;
  e << key;
  v.config_yaml = std::string(e.c_str()) + "\n";
  return v;
}

SweepPlan loadSweepConfig(const std::string& path) {
  const Reader r = Reader::load(path);
  r.onlyKeys({"base", "preset", "slips", "omegas_rad_s", "measured", "variants", "output", "jobs", "threads"});
  SweepPlan plan;
  plan.source = path;
  BaseConfig B = readBase(r, path);
  YAML::Node& base = B.node;
  if (r.has("slips")) {
    const auto s = r.numbers("slips", -0.999, 1, "(slip; braking < 0)");
    auto t = s;
    std::sort(t.begin(), t.end());
    if (std::adjacent_find(t.begin(), t.end()) != t.end()) r.fail("slips", "a slip is listed twice");
    base["rig"]["slips"] = s;
  }
  if (r.has("omegas_rad_s")) base["rig"]["omegas_rad_s"] = r.numbers("omegas_rad_s", 1e-3, 100, "rad/s");
  if (r.has("measured")) {
    plan.measured_path = relativeTo(path, r.text("measured"));
    readMeasured(plan.measured_path, path, "measured");  // a bad file is named before anything runs
  }
  struct Spec {
    std::string name;
    YAML::Node set;
  };
  std::vector<Spec> specs;
  if (r.has("variants")) {
    const YAML::Node& vs = r.node()["variants"];
    if (!vs.IsSequence() || vs.size() == 0)
      r.fail("variants", "give a list of {name: NAME, set: {...overrides of the base config...}}");
    for (std::size_t k = 0; k < vs.size(); ++k) {
      const Reader v(r.file(), vs[k], "variants." + std::to_string(k) + ".");
      if (!vs[k].IsMap()) r.fail("variants." + std::to_string(k), "expected {name: NAME, set: {...}}");
      v.onlyKeys({"name", "set"});
      v.plainKeysThroughout("set");
      Spec s{v.text("name"), v.has("set") ? vs[k]["set"] : YAML::Node(YAML::NodeType::Map)};
      if (s.name.empty() || s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._+-") !=
                                std::string::npos || s.name == "beds" || s.name[0] == '.')
        v.fail("name", "'" + s.name + "' must be a folder name: letters, digits, '.', '_', '-', '+' (not 'beds')");
      for (const auto& o : specs)
        if (o.name == s.name) v.fail("name", "'" + s.name + "' names two variants; names must be unique");
      if (!s.set.IsMap()) v.fail("set", "expected a map of overrides, e.g. {bed: {grain: {shape: sphere}}}");
      specs.push_back(s);
    }
  } else {
    specs.push_back({"base", YAML::Node(YAML::NodeType::Map)});
  }
  for (const auto& s : specs) plan.variants.push_back(makeVariant(path, B, s.name, s.set));
  readFarmKeys(r, path, plan.out_dir, plan.jobs, plan.threads);
  return plan;
}

void readFarmKeys(const Reader& r, const std::string& path, std::string& out_dir, int& jobs, int& threads) {
  if (r.has("output")) {
    const Reader o = r.child("output");
    o.onlyKeys({"dir"});
    out_dir = relativeTo(path, o.text("dir"));
  }
  jobs = static_cast<int>(r.number("jobs", 1, 1024, "(count)", 1));
  threads = static_cast<int>(r.number("threads", 0, 256, "(count; 0: the base config's)", 0));
}

void planBeds(SweepPlan& plan) {
  for (auto& v : plan.variants) {
    v.cfg.out_dir = plan.out_dir + "/" + v.name;
    if (!v.cfg.bed_file.empty()) {
      v.bed_dir.clear();
      continue;
    }
    const std::string spec = json::parse(bedSpecJson(v.cfg.bed_spec)).dump();
    v.bed_dir = plan.out_dir + "/beds/" + v.cfg.bed_spec.name + "-" + hex8(binio::fnv1a(spec));
    v.cfg.bed_file = v.bed_dir + "/bed.ilbed";
  }
}

std::vector<VariantResult> runPlan(const SweepPlan& plan, Farm& farm) {
  // Beds: one task per distinct bed folder.
  std::vector<const SweepVariant*> beds;
  for (const auto& v : plan.variants)
    if (!v.bed_dir.empty() &&
        std::none_of(beds.begin(), beds.end(), [&](const SweepVariant* b) { return b->bed_dir == v.bed_dir; }))
      beds.push_back(&v);
  struct Case {
    int variant;
    double slip, omega;
    std::string dir;
  };
  std::vector<Case> cases;
  for (int k = 0; k < static_cast<int>(plan.variants.size()); ++k) {
    const auto& c = plan.variants[k].cfg;
    for (double omega : c.omegas)
      for (double slip : c.slips) cases.push_back({k, slip, omega, c.out_dir + "/" + caseFolder(slip, omega)});
  }
  auto finished = [](const std::string& dir) {
    return fs::exists(dir + "/summary.json") && !fs::exists(dir + "/checkpoint.ilck");
  };
  // A variant folder belongs to the config that made its cases: a changed config under the same
  // name would otherwise silently reuse results of the old one.
  for (const auto& v : plan.variants) {
    const std::string vf = v.cfg.out_dir + "/variant.yaml";
    if (fs::exists(vf)) {
      std::ifstream f(vf);
      std::stringstream old;
      old << f.rdbuf();
      if (old.str() != v.config_yaml)
        throw ConfigError(plan.source + ": variant '" + v.name + "': " + v.cfg.out_dir +
                          " holds cases of another config (" + vf +
                          "); give the variant a new name or another output dir, or move that folder away to rerun it");
    } else if (!plan.report_only && farm.root()) {
      fs::create_directories(v.cfg.out_dir);
      util::writeFileAtomic(vf, v.config_yaml);
    }
  }
  const int n = static_cast<int>(cases.size()), nb = static_cast<int>(beds.size());
  std::vector<char> before(n);
  for (int i = 0; i < n; ++i) before[i] = finished(cases[i].dir);
  // One farm run: the beds are tasks 0..nb-1, so they are all taken before any case; a case whose
  // bed is still being prepared waits for it (<bed>/state: "preparing HOST PID", "ready" or
  // "failed: why"), while cases of ready beds go ahead: no worker idles while a slow bed settles.
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  auto bedTask = [&](int i) {
    const std::string dir = beds[i]->bed_dir, state = dir + "/state";
    fs::create_directories(dir);
    util::writeFileAtomic(state, std::string("preparing ") + host + " " + std::to_string(getpid()) + "\n");
    WheelRunConfig c = beds[i]->cfg;
    c.bed_file.clear();
    c.out_dir = dir;
    try {
      ensureBed(c, true);  // like its cases, a sweep's bed continues from its layer checkpoint
    } catch (const std::exception& e) {
      std::cerr << "[bed " << dir << "] failed: " << e.what() << "\n";
      util::writeFileAtomic(state, std::string("failed: ") + e.what() + "\n");
      return false;
    }
    util::writeFileAtomic(state, "ready\n");
    return true;
  };
  // A state written before this run started is a killed or failed earlier run's: this run's bed
  // task (taken before any case) rewrites it, so a case waits instead of failing on it. The start
  // is read off the filesystem's own clock (a marker file's mtime), not the process clock: file
  // times come from the kernel's coarse clock (a tick of ~4 ms behind now()), so a state the bed
  // task wrote in the run's first milliseconds looked older than a now() start, was taken for an
  // earlier run's, and a dead preparer was never noticed: the case waited forever.
  const auto run_start =
      plan.report_only ? fs::file_time_type::clock::now() : filesystemNow(plan.out_dir, host);
  auto waitForBed = [&](const SweepVariant& v, const char* label) {
    if (v.bed_dir.empty()) return;
    bool said = false;
    for (;;) {
      const std::string sf = v.bed_dir + "/state";
      std::ifstream f(sf);
      std::string word, who;
      long pid = 0;
      f >> word >> who >> pid;
      if (word == "ready") return;
      std::error_code ec;
      const auto written = fs::last_write_time(sf, ec);
      if (ec || written < run_start) word.clear();  // no state yet, or an earlier run's
      if (word == "failed:") throw std::runtime_error("its bed " + v.bed_dir + " failed (see " + v.bed_dir + "/state)");
      if (word == "preparing" && who == host && pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
        throw std::runtime_error("the process preparing its bed " + v.bed_dir + " has died; rerun the sweep");
      if (!said) std::cerr << label << " waiting for its bed " << v.bed_dir << "\n", said = true;
      std::this_thread::sleep_for(std::chrono::seconds(2));
    }
  };
  const int failed = farm.run(
      plan.report_only ? 0 : nb + n,
      [&](int t) {
        if (t < nb) return bedTask(t);
        const Case& k = cases[t - nb];
        const SweepVariant& v = plan.variants[k.variant];
        char label[160];
        std::snprintf(label, sizeof label, "[%s slip %.2f omega %.1f]", v.name.c_str(), k.slip, k.omega);
        if (finished(k.dir)) {
          std::cerr << label << " finished earlier: " << k.dir << "/summary.json (kept)\n";
          return true;
        }
        try {
          waitForBed(v, label);
          if (!fs::exists(v.cfg.bed_file)) throw std::runtime_error("its bed " + v.cfg.bed_file + " is missing");
          WheelRunConfig cfg = v.cfg;
          cfg.threads_now = farmThreadsNow;  // the cores of workers with no case left
          const CaseResult r = runWheelCase(cfg, cfg.bed_file, k.slip, k.omega, k.dir, true, label);
          fs::remove(k.dir + "/error.txt");
          std::fprintf(stderr, "%s DP %.2f +- %.2f N, sinkage %.2f mm, %s in %s\n", label, r.summary.dp_N,
                       r.summary.dp_se_N, 1e3 * r.summary.sinkage_m, r.summary.steady ? "steady" : "NOT steady",
                       util::timeText(r.wall_s).c_str());
        } catch (const std::exception& e) {
          std::cerr << label << " failed: " << e.what() << "\n";
          fs::create_directories(k.dir);
          std::ofstream(k.dir + "/error.txt") << e.what() << "\n";
          return false;
        }
        return true;
      },
      "beds and cases");
  if (failed > 0 && farm.root()) std::cerr << "interlock sweep: " << failed << " task(s) failed (error.txt in their folders)\n";
  // Every process reads the merged results back (a sweep farm shares one filesystem), so a
  // study can decide its next cases the same way on every rank.
  std::vector<VariantResult> out;
  for (int k = 0; k < static_cast<int>(plan.variants.size()); ++k) {
    VariantResult vr;
    vr.name = plan.variants[k].name;
    for (int i = 0; i < n; ++i)
      if (cases[i].variant == k) {
        if (!finished(cases[i].dir)) {
          vr.complete = false;
          continue;
        }
        vr.cases.push_back(readCaseSummary(cases[i].dir));
        vr.cases.back().reused = before[i];
      }
    out.push_back(vr);
  }
  return out;
}

void writeSweepOutputs(const SweepPlan& plan, const std::vector<VariantResult>& res, double wall_s,
                       const std::string& farm_text) {
  fs::create_directories(plan.out_dir);
  MeasuredData meas;
  const bool have_meas = !plan.measured_path.empty();
  if (have_meas) meas = readMeasured(plan.measured_path);
  std::ostringstream csv, md;
  csv.precision(10);
  csv << "# interlock sweep " << plan.source << "; DP = soil x-force on the wheel (> 0 forward); torque = motor torque\n"
      << "variant,slip,omega_rad_s,dp_N,dp_se_N,sinkage_m,sinkage_se_m,torque_Nm,torque_se_Nm,fz_N,steady,wall_s,steps,"
         "grains,peak_rss_mb\n";
  json J{{"source", plan.source}, {"farm", farm_text}, {"wall_s", wall_s}, {"variants", json::array()}};
  std::vector<std::string> tables;
  double case_wall = 0;
  int ncase = 0, nreused = 0;
  std::printf("%-14s %6s %7s %10s %9s %12s %11s %11s %8s %7s  %s\n", "variant", "omega", "slip", "DP_N", "DP_se_N",
              "sinkage_mm", "sink_se_mm", "torque_Nm", "Fz_N", "wall_s", "steady");
  md << "# Wheel sweep\n\n`" << plan.source << "`, run on " << farm_text << ".\n\n";
  std::ostringstream rows_md;
  rows_md << "| variant | slip | omega [rad/s] | DP [N] | sinkage [mm] | torque [N m] | Fz [N] | steady | wall [s] |\n"
          << "|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream notes;
  for (std::size_t k = 0; k < res.size(); ++k) {
    const auto& v = res[k];
    const auto& cfg = plan.variants[k].cfg;
    json jv{{"name", v.name}, {"complete", v.complete}, {"bed", cfg.bed_file}, {"cases", json::array()}};
    std::vector<TableRow> rows;
    for (const auto& c : v.cases) {
      const auto& S = c.summary;
      case_wall += c.wall_s, ++ncase, nreused += c.reused;
      csv << v.name << "," << S.slip << "," << c.omega_rad_s << "," << S.dp_N << "," << S.dp_se_N << "," << S.sinkage_m
          << "," << S.sinkage_se_m << "," << S.torque_Nm << "," << S.torque_se_Nm << "," << S.fz_N << "," << S.steady
          << "," << c.wall_s << "," << c.steps << "," << c.grains << "," << c.peak_rss_mb << "\n";
      jv["cases"].push_back({{"slip", S.slip}, {"omega_rad_s", c.omega_rad_s}, {"dp_N", S.dp_N}, {"dp_se_N", S.dp_se_N},
                             {"sinkage_m", S.sinkage_m}, {"sinkage_se_m", S.sinkage_se_m}, {"torque_Nm", S.torque_Nm},
                             {"torque_se_Nm", S.torque_se_Nm}, {"fz_N", S.fz_N}, {"steady", S.steady},
                             {"steady_note", S.steady_note}, {"wall_s", c.wall_s}, {"dir", c.dir}});
      if (c.omega_rad_s == v.cases.front().omega_rad_s)
        rows.push_back({S.load_N, S.slip, S.dp_N, S.sinkage_m, S.torque_Nm, S.dp_se_N, S.sinkage_se_m, S.steady});
      std::printf("%-14s %6.2f %7.3f %10.2f %9.2f %12.2f %11.2f %11.3f %8.1f %7.0f  %s\n", v.name.c_str(), c.omega_rad_s,
                  S.slip, S.dp_N, S.dp_se_N, 1e3 * S.sinkage_m, 1e3 * S.sinkage_se_m, S.torque_Nm, S.fz_N, c.wall_s,
                  S.steady ? "yes" : "no");
      char row[320];
      std::snprintf(row, sizeof row, "| %s | %.2f | %.1f | %.2f ± %.2f | %.2f ± %.2f | %.3f | %.1f | %s | %.0f |\n",
                    v.name.c_str(), S.slip, c.omega_rad_s, S.dp_N, S.dp_se_N, 1e3 * S.sinkage_m, 1e3 * S.sinkage_se_m,
                    S.torque_Nm, S.fz_N, S.steady ? "yes" : "no", c.wall_s);
      rows_md << row;
      if (!S.steady) notes << "- " << v.name << " at slip " << S.slip << ": not steady (" << S.steady_note << ")\n";
    }
    if (!v.complete)
      notes << "- " << v.name << ": " << v.cases.size() << " of " << cfg.slips.size() * cfg.omegas.size()
            << " cases finished (a failed case has error.txt in its folder); rerun the sweep to run the rest\n";
    if (!rows.empty()) {
      TableConfig tc;
      tc.source = "dem " + v.name;
      tc.wheel.radius_m = cfg.rig.geometry.radius_m;
      tc.wheel.width_m = cfg.rig.geometry.width_m;
      tc.wheel.cleat_height_m = cfg.rig.geometry.cleats > 0 ? cfg.rig.geometry.cleat_height_m : 0;
      tc.csv_path = cfg.out_dir + "/sweep.csv";
      tc.json_path = cfg.out_dir + "/sweep.json";
      writeTable(tc, rows);
      tables.push_back(tc.json_path);
    }
    if (have_meas) {
      const Misfit f = misfitOf(v, meas);
      jv["misfit"] = {{"rmse_dp_N", f.rmse_dp_N}, {"rmse_sinkage_m", f.rmse_sinkage_m}, {"chi2", f.chi2}, {"n", f.n}};
    }
    J["variants"].push_back(jv);
  }
  std::vector<std::string> args = {plan.out_dir + "/sweep.png"};
  args.insert(args.end(), tables.begin(), tables.end());
  if (have_meas) args.insert(args.end(), {"--measured", plan.measured_path});
  const bool plotted = !tables.empty() && runPlot("plot_sweep.py", args);
  char head[256];
  std::snprintf(head, sizeof head, "%d cases (%d finished earlier and kept), %s in all, %s of case time.\n\n", ncase,
                nreused, util::timeText(wall_s).c_str(), util::timeText(case_wall).c_str());
  md << head;
  if (plotted) md << "![drawbar pull and sinkage versus slip](sweep.png)\n\n";
  // Variants side by side (shape comparison): one row per slip, DP and sinkage per variant.
  if (res.size() > 1) {
    std::vector<double> slips;
    for (const auto& v : res)
      for (const auto& c : v.cases)
        if (std::none_of(slips.begin(), slips.end(), [&](double x) { return x == c.slip; })) slips.push_back(c.slip);
    std::sort(slips.begin(), slips.end());
    md << "| slip |";
    for (const auto& v : res) md << " DP " << v.name << " [N] |";
    for (const auto& v : res) md << " sinkage " << v.name << " [mm] |";
    md << "\n|---|";
    for (std::size_t k = 0; k < 2 * res.size(); ++k) md << "---|";
    md << "\n";
    for (double sl : slips) {
      char b[64];
      std::snprintf(b, sizeof b, "| %.2f |", sl);
      md << b;
      for (int pass = 0; pass < 2; ++pass)
        for (const auto& v : res) {
          const CaseResult* c = nullptr;
          for (const auto& k : v.cases)
            if (k.slip == sl && k.omega_rad_s == v.cases.front().omega_rad_s) c = &k;
          if (!c) {
            md << " – |";
            continue;
          }
          const auto& S = c->summary;
          if (pass == 0)
            std::snprintf(b, sizeof b, " %.1f ± %.1f%s |", S.dp_N, S.dp_se_N, S.steady ? "" : "*");
          else
            std::snprintf(b, sizeof b, " %.1f ± %.1f%s |", 1e3 * S.sinkage_m, 1e3 * S.sinkage_se_m, S.steady ? "" : "*");
          md << b;
        }
      md << "\n";
    }
    md << "\n\\* not steady (see Notes).\n\nAll cases:\n\n";
  }
  md << rows_md.str() << "\nDP is the soil's x-force on the wheel (> 0 pulls forward), ± one standard error "
     << "(batch means over the steady window); sinkage is the undisturbed surface minus the wheel's lowest point.\n";
  if (have_meas) {
    md << "\n## Against measured data\n\n`" << plan.measured_path << "` (source: " << meas.meta["source"]
       << "; soil: " << meas.meta["soil"] << "; load " << meas.load_N << " N).\n\n"
       << "| variant | slips | RMSE DP [N] | RMSE sinkage [mm] | chi2 / n |\n|---|---|---|---|---|\n";
    for (const auto& v : res) {
      const Misfit f = misfitOf(v, meas);
      char row[200];
      std::snprintf(row, sizeof row, "| %s | %zu | %.2f | %.2f | %.2f |\n", v.name.c_str(), f.points.size(), f.rmse_dp_N,
                    1e3 * f.rmse_sinkage_m, f.n ? f.chi2 / f.n : 0.0);
      md << row;
    }
    md << "\nchi2 sums squared residuals over (measured spread² + simulation SE²) for DP and sinkage.\n";
  }
  if (!notes.str().empty()) md << "\n## Notes\n\n" << notes.str();
  util::writeFileAtomic(plan.out_dir + "/sweep.csv", csv.str());
  util::writeFileAtomic(plan.out_dir + "/sweep.json", J.dump(1) + "\n");
  util::writeFileAtomic(plan.out_dir + "/report.md", md.str());
  std::printf("sweep: %d cases in %s on %s; wrote %s/sweep.csv, sweep.json, %sreport.md\n", ncase,
              util::timeText(wall_s).c_str(), farm_text.c_str(), plan.out_dir.c_str(), plotted ? "sweep.png, " : "");
}

int runSweep(SweepPlan plan, int jobs_override, int threads_override) {
  if (jobs_override > 0) plan.jobs = jobs_override;
  if (threads_override > 0) plan.threads = threads_override;
  auto farm = Farm::make(plan.jobs);
  // Several local jobs share the cores: unless told, each case gets its share of them.
  const int threads = farm->threadsPerCase(plan.threads);
  for (auto& v : plan.variants)
    if (threads > 0) v.cfg.threads = threads;
  planBeds(plan);
  const util::Stopwatch t0;
  if (farm->root())
    std::cerr << "interlock sweep: " << plan.variants.size() << " variant(s) on " << farm->describe() << ", "
              << plan.variants.front().cfg.threads << " thread(s) per case; results in " << plan.out_dir << "\n";
  const auto res = runPlan(plan, *farm);
  if (!farm->root()) return 0;  // rank 0 writes the merged outputs
  const double wall = t0.seconds();
  writeSweepOutputs(plan, res, wall, farm->describe());
  const bool ok = std::all_of(res.begin(), res.end(), [](const VariantResult& v) { return v.complete; });
  return ok ? 0 : 6;
}

}  // namespace interlock::studies
