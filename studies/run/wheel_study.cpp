// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/run/wheel_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bed/bedfile.hpp"
#include "bed/picture.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "shapes/util/resources.hpp"
#include "studies/io/results_json.hpp"
#include "studies/plots/run_plot.hpp"
#include "studies/run/bed_study.hpp"
#include "studies/io/json_file.hpp"
#include "studies/table/table.hpp"

namespace interlock::studies {

using nlohmann::json;
namespace fs = std::filesystem;

std::string caseFolder(double slip, double omega) {
  char b[64];
  std::snprintf(b, sizeof b, "slip_%+.3f_w%.2f", slip, omega);
  return b;
}

CaseResult readCaseSummary(const std::string& dir) {
  const std::string p = dir + "/summary.json";
  const json j = readJsonFile(p, "cannot open the case summary", "; delete the case folder to rerun it");
  CaseResult r;
  try {
    // The fields a case cannot be scored without; the rest default when missing (older files).
    for (const char* k : {"slip", "omega_rad_s", "load_N", "dp_N", "dp_se_N", "sinkage_m", "sinkage_se_m", "torque_Nm",
                          "fz_N", "steady", "wall_s", "steps", "grains", "peak_rss_mb"})
      if (!j.contains(k))
        throw std::runtime_error(p + ": the field '" + k + "' is missing; delete the case folder to rerun it");
    r = j.get<CaseResult>();
  } catch (const json::exception& e) {
    throw std::runtime_error(p + ": a field is missing or mistyped (" + std::string(e.what()) +
                             "); delete the case folder to rerun it");
  }
  r.dir = dir;
  return r;
}

std::string bedPath(const WheelRunConfig& c) { return c.bed_file.empty() ? c.out_dir + "/bed.ilbed" : c.bed_file; }

std::unique_ptr<wheel::Rig> rigOnBed(const std::string& bed_path, wheel::RigParams p, int threads) {
  auto b = bed::readBedFile(bed_path, threads);
  const json meta = json::parse(b.meta);
  const double L = meta["spec"]["length_m"], W = meta["spec"]["width_m"];
  p.grain_size_m = meta["spec"]["grain"]["equivalent_diameter_m"];
  return std::make_unique<wheel::Rig>(std::move(b.world), p, L, W);
}

std::string ensureBed(const WheelRunConfig& c, bool resume) {
  if (!c.bed_file.empty()) {
    bed::readBedFile(c.bed_file, 1);  // validate now: a bad file is named before any run starts
    return c.bed_file;
  }
  fs::create_directories(c.out_dir);
  const std::string path = bedPath(c);
  const std::string want = json::parse(bedSpecJson(c.bed_spec)).dump();
  if (fs::exists(path)) {
    try {
      const auto b = bed::readBedFile(path, 1);
      if (json::parse(b.meta)["spec"].dump() == want) {
        std::cerr << "interlock wheel: reusing the bed " << path << " (same spec)\n";
        return path;
      }
      std::cerr << "interlock wheel: " << path << " was prepared from another spec; preparing it again\n";
    } catch (const std::exception& e) {
      std::cerr << "interlock wheel: " << e.what() << "; preparing the bed again\n";
    }
  }
  bed::BedSpec s = c.bed_spec;
  s.threads = c.threads;
  bed::BedReport rep;
  const bed::LayerCheckpoints ck{c.out_dir + "/bed.ilck", want, resume};
  auto w = bed::prepareBed(s, rep, stderrProgress(s), ck);
  bed::writeBedFile(path, *w, bedReportJson(s, rep));
  util::writeFileAtomic(c.out_dir + "/bed.json", bedReportJson(s, rep) + "\n");
  fs::remove(ck.path);
  std::cerr << "interlock wheel: bed ready: " << rep.grains << " grains, packing " << rep.packing << " in "
            << util::timeText(rep.wall_s) << "\n";
  return path;
}

std::string caseJson(const CaseResult& r, const WheelRunConfig& c) {
  json j = r;
  j["config"] = c.source;
  j["conventions"] =
      "DP = x-force of the soil on the wheel (> 0 pulls forward); torque = motor torque about the axle; "
      "sinkage = undisturbed surface (bed height map) minus the wheel's lowest point; slip from the rim radius";
  return j.dump(2);
}

CaseResult runWheelCase(const WheelRunConfig& c, const std::string& bed_path, double slip, double omega,
                        const std::string& dir, bool resume, const std::string& label) {
  fs::create_directories(dir);
  wheel::RigParams p = c.rig;
  p.slip = slip;
  p.omega_rad_s = omega;
  const std::string ck = dir + "/checkpoint.ilck";
  const util::Stopwatch t0;
  const double cpu0 = util::processCpuSeconds();
  std::unique_ptr<wheel::Rig> rig;
  if (resume && fs::exists(ck)) {
    rig = wheel::Rig::resume(util::readFileBytes(ck), ck, p, c.threads);
    std::cerr << label << " resuming from " << ck << " at t = " << rig->world().time() << " s\n";
  } else {
    rig = rigOnBed(bed_path, p, c.threads);
  }
  const double dt = rig->world().dt();
  std::cerr << label << ": " << rig->world().state().size() << " grains, " << rig->world().timeStepReport() << "; "
            << rig->plannedTime() << " s to simulate (" << static_cast<long>(rig->plannedTime() / dt) << " steps)\n";
  util::Stopwatch since_print, since_ck;
  int snap = 0;
  const double snap_every = c.vtk_snapshots > 0 ? rig->plannedTime() / c.vtk_snapshots : 1e300;
  const double tstart = rig->world().time() - rig->progress() * rig->plannedTime();
  snap = static_cast<int>((rig->world().time() - tstart) / snap_every);
  const double prog0 = rig->progress();
  int threads_max = rig->world().config().threads;
  auto shareCores = [&] {
    if (!c.threads_now) return;
    const int t = c.threads_now(c.threads);
    if (t != rig->world().config().threads) rig->world().setThreads(t);
    threads_max = std::max(threads_max, t);
  };
  shareCores();
  while (rig->advance(100)) {
    shareCores();
    const double el = t0.seconds();
    if ((rig->world().time() - tstart) >= (snap + 1) * snap_every) {
      ++snap;
      char b[32];
      std::snprintf(b, sizeof b, "/vtk_%03d", snap);
      bed::writeVtk(dir + b, rig->world());
    }
    // No sample yet (a slow machine can pass 5 s before the first output interval): nothing to print.
    if (since_print.seconds() > 5 && !rig->samples().empty()) {
      since_print.restart();
      const double pr = rig->progress();
      const auto& s = rig->samples().back();
      std::fprintf(stderr, "%s %3.0f%% t %.3f of %.3f s, DP %.1f N, sinkage %.1f mm, Fz %.0f N, about %s left\n",
                   label.c_str(), 100 * pr, s.t_s, rig->plannedTime(), s.dp_N, 1e3 * s.sinkage_m, s.fz_N,
                   util::timeText(el * (1 - pr) / std::max(1e-9, pr - prog0)).c_str());
    }
    if (c.checkpoint_every_s > 0 && since_ck.seconds() > c.checkpoint_every_s) {
      since_ck.restart();
      util::writeFileAtomic(ck, rig->checkpoint());
    }
    if (c.stop_after_steps > 0 && rig->stepsTaken() >= c.stop_after_steps) {
      util::writeFileAtomic(ck, rig->checkpoint());
      throw StoppedEarly(label + ": stopped at step " + std::to_string(rig->stepsTaken()) +
                         " as asked (--stop-after-steps); checkpoint " + ck + "; continue with --resume");
    }
  }
  CaseResult r;
  r.slip = slip, r.omega_rad_s = omega, r.dir = dir;
  r.summary = rig->summary();
  r.wall_s = t0.seconds();
  r.cpu_s = util::processCpuSeconds() - cpu0;
  r.peak_rss_mb = util::peakRssMb();
  r.steps = rig->stepsTaken();
  r.grains = static_cast<int>(rig->world().state().size());
  r.threads_max = threads_max;
  // Outputs.
  {
    std::ostringstream os;
    os.precision(10);
    os << "# interlock wheel run " << label << "; DP = soil x-force on the wheel (> 0 forward); torque = motor torque\n"
       << "t_s,x_m,z_m,vx_m_s,vz_m_s,omega_rad_s,angle_rad,dp_N,fz_N,torque_Nm,sinkage_m,load_N,contacts,driving\n";
    for (const auto& s : rig->samples())
      os << s.t_s << "," << s.x_m << "," << s.z_m << "," << s.vx_m_s << "," << s.vz_m_s << "," << s.omega_rad_s << ","
         << s.angle_rad << "," << s.dp_N << "," << s.fz_N << "," << s.torque_Nm << "," << s.sinkage_m << ","
         << s.load_N << "," << s.contacts << "," << (s.driving ? 1 : 0) << "\n";
    util::writeFileAtomic(dir + "/series.csv", os.str());
    std::ostringstream cs;
    cs.precision(10);
    cs << "# contact forces on the wheel at the last step (force on the wheel, world frame)\nparticle,x_m,y_m,z_m,fx_N,fy_N,fz_N\n";
    for (const auto& k : rig->world().meshContacts(rig->meshIndex()))
      cs << k.particle << "," << k.point_m.x() << "," << k.point_m.y() << "," << k.point_m.z() << "," << k.force_N.x()
         << "," << k.force_N.y() << "," << k.force_N.z() << "\n";
    util::writeFileAtomic(dir + "/contacts.csv", cs.str());
  }
  bed::writeVtk(dir + "/final", rig->world());
  {
    const MeshWall& M = rig->world().mesh(rig->meshIndex());
    const double R = p.geometry.radius_m, xc = M.X.position_m.x(), zc = M.X.position_m.z();
    bed::writeSection(dir + "/fig8.png", rig->world(), M.X.position_m.y(), xc - 1.4 * R, xc + 1.4 * R,
                      std::max(0.0, zc - 1.8 * R), zc - 0.3 * R, bed::SectionColour::ContactForce, 900,
                      {{xc, zc, R}, {xc, zc, p.geometry.outerRadius()}});
  }
  // summary.json last, the checkpoint removed right after: a case counts as finished when it has
  // a summary and no checkpoint, so a run killed anywhere before this point resumes from its
  // checkpoint and writes every output again. The plot reads the summary from a temporary copy.
  const std::string summary = caseJson(r, c) + "\n";
  util::writeFileAtomic(dir + "/summary.plot.json", summary);
  runPlot("plot_wheel.py", {dir + "/series.csv", dir + "/summary.plot.json", dir + "/timeseries.png"});
  fs::remove(dir + "/summary.plot.json");
  util::writeFileAtomic(dir + "/summary.json", summary);
  fs::remove(ck);
  return r;
}

std::vector<WheelCaseSpec> wheelCases(const WheelRunConfig& c) {
  std::vector<WheelCaseSpec> v;
  const int ncase = static_cast<int>(c.slips.size() * c.omegas.size());
  for (double omega : c.omegas)
    for (double slip : c.slips) {
      WheelCaseSpec k;
      k.slip = slip, k.omega = omega;
      k.dir = c.out_dir + "/" + caseFolder(slip, omega);
      char label[96];
      std::snprintf(label, sizeof label, "[case %d/%d slip %.2f omega %.1f]", static_cast<int>(v.size()) + 1, ncase,
                    slip, omega);
      k.label = label;
      v.push_back(k);
    }
  return v;
}

bool caseFinished(const std::string& dir) {
  return fs::exists(dir + "/summary.json") && !fs::exists(dir + "/checkpoint.ilck");
}

int runWheelSweep(const WheelRunConfig& c, bool resume) {
  const util::Stopwatch t0;
  const std::string bed_path = ensureBed(c, resume);
  const util::Stopwatch t_cases;
  int ran = 0;
  std::vector<CaseResult> res;
  const auto cases = wheelCases(c);
  const int ncase = static_cast<int>(cases.size());
  for (int k = 0; k < ncase; ++k) {
    const auto& kc = cases[k];
    if (resume && caseFinished(kc.dir)) {
      res.push_back(readCaseSummary(kc.dir));
      res.back().reused = true;
      std::cerr << kc.label << " finished earlier: " << kc.dir << "/summary.json\n";
      continue;
    }
    res.push_back(runWheelCase(c, bed_path, kc.slip, kc.omega, kc.dir, resume, kc.label));
    ++ran;
    const double el = t_cases.seconds();
    std::cerr << kc.label << " done in " << util::timeText(res.back().wall_s) << "; sweep about "
              << util::timeText(el / ran * (ncase - k - 1)) << " left\n";
  }
  return writeWheelSweep(c, res, bed_path, t0.seconds());
}

int writeWheelSweep(const WheelRunConfig& c, const std::vector<CaseResult>& res, const std::string& bed_path,
                    double wall_s) {
  const int ncase = static_cast<int>(res.size());
  // Sweep table in the `interlock table` format (plot_sweep.py and `table` read it).
  TableConfig tc;
  tc.source = "dem";
  tc.wheel.radius_m = c.rig.geometry.radius_m;
  tc.wheel.width_m = c.rig.geometry.width_m;
  tc.wheel.cleat_height_m = c.rig.geometry.cleats > 0 ? c.rig.geometry.cleat_height_m : 0;
  tc.csv_path = c.out_dir + "/sweep.csv";
  tc.json_path = c.out_dir + "/sweep.json";
  std::vector<TableRow> rows;
  std::printf("%6s %7s %10s %9s %12s %11s %11s %8s %7s  %s\n", "omega", "slip", "DP_N", "DP_se_N", "sinkage_mm",
              "sink_se_mm", "torque_Nm", "Fz_N", "wall_s", "steady");
  for (const auto& r : res) {
    const auto& S = r.summary;
    if (c.omegas.size() == 1 || r.omega_rad_s == c.omegas.front())
      rows.push_back({S.load_N, S.slip, S.dp_N, S.sinkage_m, S.torque_Nm, S.dp_se_N, S.sinkage_se_m, S.steady});
    std::printf("%6.2f %7.3f %10.2f %9.2f %12.2f %11.2f %11.3f %8.1f %7.0f  %s\n", r.omega_rad_s, S.slip, S.dp_N,
                S.dp_se_N, 1e3 * S.sinkage_m, 1e3 * S.sinkage_se_m, S.torque_Nm, S.fz_N, r.wall_s,
                S.steady ? "yes" : ("NO: " + S.steady_note).c_str());
  }
  writeTable(tc, rows);
  if (rows.size() > 1) runPlot("plot_sweep.py", {c.out_dir + "/sweep.png", tc.json_path});
  if (c.omegas.size() > 1) {
    // Rate check (Johnson et al. Fig. 4): each slip at every omega against the first omega.
    std::ostringstream rc;
    rc << "# rate check: change from omega = " << c.omegas.front() << " rad/s on the same bed\n"
       << "slip,omega_rad_s,dp_N,dp_se_N,sinkage_m,sinkage_se_m,ddp_N,ddp_se_N,dsinkage_m,dsinkage_se_m\n";
    std::printf("rate check (change from omega = %.2f rad/s):\n", c.omegas.front());
    for (const auto& r : res)
      for (const auto& b : res)
        if (b.slip == r.slip && b.omega_rad_s == c.omegas.front()) {
          const auto &S = r.summary, &B = b.summary;
          rc << S.slip << "," << r.omega_rad_s << "," << S.dp_N << "," << S.dp_se_N << "," << S.sinkage_m << ","
             << S.sinkage_se_m << "," << S.dp_N - B.dp_N << "," << std::hypot(S.dp_se_N, B.dp_se_N) << ","
             << S.sinkage_m - B.sinkage_m << "," << std::hypot(S.sinkage_se_m, B.sinkage_se_m) << "\n";
          if (r.omega_rad_s != c.omegas.front())
            std::printf("  slip %.2f omega %.2f: dDP %+.2f +- %.2f N, dsinkage %+.2f +- %.2f mm\n", S.slip, r.omega_rad_s,
                        S.dp_N - B.dp_N, std::hypot(S.dp_se_N, B.dp_se_N), 1e3 * (S.sinkage_m - B.sinkage_m),
                        1e3 * std::hypot(S.sinkage_se_m, B.sinkage_se_m));
        }
    util::writeFileAtomic(c.out_dir + "/rate_check.csv", rc.str());
  }
  std::printf("sweep of %d cases in %s (bed %s); wrote %s/sweep.csv, sweep.json, sweep.png\n", ncase,
              util::timeText(wall_s).c_str(), bed_path.c_str(), c.out_dir.c_str());
  return 0;
}

int runWheelConvergence(const WheelRunConfig& base, double slip) {
  struct Variant {
    std::string name;
    double length = 1, width = 1, depth = 1, dt = 1;
  };
  const std::vector<Variant> vars = {{"baseline"}, {"length x1.5", 1.5}, {"width x1.5", 1, 1.5},
                                     {"depth x1.5", 1, 1, 1.5}, {"dt x0.5", 1, 1, 1, 0.5}};
  std::vector<CaseResult> res;
  std::string bed_base;
  for (const auto& v : vars) {
    WheelRunConfig c = base;
    const std::string tag = v.name == "baseline" ? "baseline" : v.name.substr(0, v.name.find(' '));
    c.out_dir = base.out_dir + "/convergence/" + tag;
    if (v.length != 1 || v.width != 1 || v.depth != 1) {
      if (!base.bed_file.empty())
        throw std::invalid_argument("wheel-convergence varies the bed: give a bed spec in the config, not a bed file");
      c.bed_spec.length_m *= v.length, c.bed_spec.width_m *= v.width, c.bed_spec.depth_m *= v.depth;
      c.bed_spec.name += "-" + tag;
    }
    // The wheel starts the same distance from the bed's start; a longer bed only moves the far end.
    c.rig.dt_scale = v.dt;
    const std::string bed = (v.dt != 1 && !bed_base.empty()) ? bed_base : ensureBed(c);
    if (v.name == "baseline") bed_base = bed;
    res.push_back(runWheelCase(c, bed, slip, c.omegas.front(), c.out_dir + "/run", false, "[convergence " + v.name + "]"));
  }
  std::ostringstream csv, md;
  csv << "variant,dp_N,dp_se_N,sinkage_m,sinkage_se_m,ddp_N,ddp_se_N,dsinkage_m,dsinkage_se_m,steady,wall_s\n";
  md << "# Convergence checks at slip " << slip << "\n\nEach row changes one thing from the baseline (";
  md << base.bed_spec.length_m << " x " << base.bed_spec.width_m << " x " << base.bed_spec.depth_m
     << " m bed); the change in DP and sinkage is given with its standard error.\n\n"
     << "| variant | DP [N] | sinkage [mm] | dDP [N] | dsinkage [mm] | steady | wall [s] |\n|---|---|---|---|---|---|---|\n";
  const auto& B = res.front().summary;
  for (size_t k = 0; k < res.size(); ++k) {
    const auto& S = res[k].summary;
    const double ddp = S.dp_N - B.dp_N, edp = std::hypot(S.dp_se_N, B.dp_se_N);
    const double dsk = S.sinkage_m - B.sinkage_m, esk = std::hypot(S.sinkage_se_m, B.sinkage_se_m);
    csv << vars[k].name << "," << S.dp_N << "," << S.dp_se_N << "," << S.sinkage_m << "," << S.sinkage_se_m << "," << ddp
        << "," << edp << "," << dsk << "," << esk << "," << S.steady << "," << res[k].wall_s << "\n";
    char row[256];
    std::snprintf(row, sizeof row, "| %s | %.2f +- %.2f | %.2f +- %.2f | %+.2f +- %.2f | %+.2f +- %.2f | %s | %.0f |\n",
                  vars[k].name.c_str(), S.dp_N, S.dp_se_N, 1e3 * S.sinkage_m, 1e3 * S.sinkage_se_m, ddp, edp, 1e3 * dsk,
                  1e3 * esk, S.steady ? "yes" : "no", res[k].wall_s);
    md << row;
  }
  util::writeFileAtomic(base.out_dir + "/convergence.csv", csv.str());
  util::writeFileAtomic(base.out_dir + "/convergence.md", md.str());
  std::cout << md.str();
  return 0;
}

}  // namespace interlock::studies
