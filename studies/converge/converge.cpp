// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/converge/converge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"

namespace interlock::studies {

using nlohmann::json;
using yamlcheck::ConfigError;
using yamlcheck::Reader;

namespace {
struct FactorInfo {
  ConvergeFactor f;
  const char* name;
  bool offset;
  double lo, hi;  // allowed level values
};
constexpr FactorInfo kFactors[] = {
    {ConvergeFactor::BedLength, "bed_length", false, 0.2, 10}, {ConvergeFactor::BedWidth, "bed_width", false, 0.2, 10},
    {ConvergeFactor::BedDepth, "bed_depth", false, 0.2, 10},   {ConvergeFactor::GrainSize, "grain_size", false, 0.1, 5},
    {ConvergeFactor::TimeStep, "time_step", false, 0.05, 2},   {ConvergeFactor::DriveTime, "drive_time", false, 0.2, 20},
    {ConvergeFactor::StartX, "start_x", true, -1, 1},
};
const FactorInfo& info(ConvergeFactor f) {
  for (const auto& i : kFactors)
    if (i.f == f) return i;
  throw std::logic_error("converge: unknown factor");
}
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

ConvergeFactor convergeFactorFromName(const std::string& name) {
  for (const auto& i : kFactors)
    if (name == i.name) return i.f;
  std::string all;
  for (const auto& i : kFactors) all += std::string(all.empty() ? "" : ", ") + i.name;
  throw std::invalid_argument("unknown factor '" + name + "' (one of: " + all + ")");
}
const char* convergeFactorName(ConvergeFactor f) { return info(f).name; }
bool convergeFactorIsOffset(ConvergeFactor f) { return info(f).offset; }

std::string ConvergeLevel::name() const {
  const std::string n = convergeFactorName(factor);
  return convergeFactorIsOffset(factor) ? n + (value >= 0 ? "+" : "") + fmt(value) : n + "-x" + fmt(value);
}

ConvergeConfig loadConvergeConfig(const std::string& path) {
  const Reader r = Reader::load(path);
  r.onlyKeys({"base", "preset", "slips", "realisations", "factors", "tolerance", "output", "jobs", "threads"});
  ConvergeConfig c;
  c.source = path;
  c.base = readBase(r, path);
  if (r.has("slips")) {
    c.slips = r.numbers("slips", -0.999, 1, "(slip)");
    auto s = c.slips;
    std::sort(s.begin(), s.end());
    if (std::adjacent_find(s.begin(), s.end()) != s.end()) r.fail("slips", "a slip is listed twice");
  }
  c.realisations = static_cast<int>(r.number("realisations", 1, 100, "(count)", c.realisations));
  if (!r.has("factors")) r.fail("factors", "list the factors to vary, e.g. {bed_length: [1.5], time_step: [0.5]}");
  const YAML::Node& fs = r.node()["factors"];
  if (!fs.IsMap() || fs.size() == 0) r.fail("factors", "expected a map of factor: [levels], e.g. {grain_size: [0.67]}");
  r.plainKeysThroughout("factors");
  const Reader fr = r.child("factors");
  for (const auto& kv : fs) {
    const std::string key = kv.first.as<std::string>();
    ConvergeFactor f;
    try {
      f = convergeFactorFromName(key);
    } catch (const std::invalid_argument& e) {
      fr.fail(key, e.what());
    }
    const auto& fi = info(f);
    for (double v : fr.numbers(key, fi.lo, fi.hi, fi.offset ? "m (added)" : "(factor)")) {
      if (fi.offset ? v == 0 : v == 1) fr.fail(key, "level " + fmt(v) + " is the baseline itself; list changed values");
      c.levels.push_back({f, v});
    }
  }
  if (r.has("tolerance")) {
    const Reader t = r.child("tolerance");
    t.onlyKeys({"relative", "se"});
    c.relative = t.number("relative", 0, 1, "(fraction of the baseline)", c.relative);
    c.se_factor = t.number("se", 0, 10, "(standard errors of the change)", c.se_factor);
  }
  readFarmKeys(r, path, c.out_dir, c.jobs, c.threads);
  return c;
}

YAML::Node convergeSet(const ConvergeLevel& l, const WheelRunConfig& b, YAML::Node& base_node) {
  YAML::Node set(YAML::NodeType::Map);
  const bed::BedSpec& s = b.bed_spec;
  const double x = l.value;
  switch (l.factor) {
    case ConvergeFactor::BedLength: set["bed"]["bed"]["length_m"] = s.length_m * x; break;
    case ConvergeFactor::BedWidth: set["bed"]["bed"]["width_m"] = s.width_m * x; break;
    case ConvergeFactor::BedDepth: set["bed"]["bed"]["depth_m"] = s.depth_m * x; break;
    case ConvergeFactor::GrainSize:
      // Sized by equivalent diameter whatever the base used: drop a circumscribed radius.
      if (base_node["bed"].IsMap() && base_node["bed"]["grain"].IsMap()) base_node["bed"]["grain"].remove("circumscribed_radius_m");
      set["bed"]["grain"]["equivalent_diameter_m"] = s.grain.size.d_m * x;
      break;
    case ConvergeFactor::TimeStep: set["rig"]["dt_scale"] = b.rig.dt_scale * x; break;
    case ConvergeFactor::DriveTime: {
      // The fastest case's extra travel, so that no case is cut short by the bed's end.
      double v_max = 0;
      for (double slip : b.slips)
        for (double w : b.omegas) {
          wheel::RigParams p = b.rig;
          p.slip = slip, p.omega_rad_s = w;
          v_max = std::max(v_max, p.carriageSpeed());
        }
      set["rig"]["drive_time_s"] = b.rig.drive_time_s * x;
      if (x > 1) set["bed"]["bed"]["length_m"] = s.length_m + v_max * b.rig.drive_time_s * (x - 1);
      break;
    }
    case ConvergeFactor::StartX:
      set["rig"]["start_x_m"] = b.rig.startX() + x;
      set["bed"]["bed"]["length_m"] = s.length_m + x;  // the far end keeps its distance
      break;
  }
  return set;
}

ConvergeResult analyseConvergence(const ConvergeConfig& c, const std::vector<std::string>& variant_level,
                                  const std::vector<VariantResult>& res) {
  std::vector<std::string> levels{"baseline"};
  for (const auto& l : c.levels) levels.push_back(l.name());
  ConvergeResult R;
  for (double slip : c.slips) {
    struct Group {
      std::vector<double> dp, dp_se, dp_dof, sk, sk_se, sk_dof, tq, tq_se, tq_dof;
      bool steady = true;
      double wall = 0, grains = 0;
    };
    std::vector<Group> g(levels.size());
    stats::Pool pdp, psk, ptq;
    for (std::size_t v = 0; v < res.size(); ++v) {
      const auto at = std::find(levels.begin(), levels.end(), variant_level[v]) - levels.begin();
      const CaseResult* k = caseAt(res[v], slip);
      if (!k || at == static_cast<long>(levels.size())) continue;
      const auto& S = k->summary;
      Group& G = g[at];
      G.dp.push_back(S.dp_N), G.dp_se.push_back(S.dp_se_N), G.dp_dof.push_back(S.n_eff_dp - 1);
      G.sk.push_back(S.sinkage_m), G.sk_se.push_back(S.sinkage_se_m), G.sk_dof.push_back(S.n_eff_sinkage - 1);
      // Torque's window is DP's (the same contacts), so DP's effective sample count stands in.
      G.tq.push_back(S.torque_Nm), G.tq_se.push_back(S.torque_se_Nm), G.tq_dof.push_back(S.n_eff_dp - 1);
      G.steady = G.steady && S.steady;
      G.wall += k->wall_s, G.grains = k->grains;
    }
    for (const auto& G : g) pdp.add(G.dp, G.dp_se), psk.add(G.sk, G.sk_se), ptq.add(G.tq, G.tq_se);
    const std::size_t first = R.rows.size();
    for (std::size_t L = 0; L < levels.size(); ++L) {
      ConvergeRow row;
      row.level = levels[L], row.slip = slip;
      const Group& G = g[L];
      row.complete = static_cast<int>(G.dp.size());
      row.steady = G.steady, row.wall_s = G.wall, row.grains = G.grains;
      if (row.complete > 0) {
        row.dp = stats::estimateOf(G.dp, pdp, G.dp_se, G.dp_dof);
        row.sinkage = stats::estimateOf(G.sk, psk, G.sk_se, G.sk_dof);
        row.torque = stats::estimateOf(G.tq, ptq, G.tq_se, G.tq_dof);
      }
      R.rows.push_back(row);
    }
    const ConvergeRow& B = R.rows[first];
    for (std::size_t L = 1; L < levels.size(); ++L) {
      ConvergeRow& row = R.rows[first + L];
      if (!row.complete || !B.complete) continue;
      auto check = [&](const stats::Estimate& a, const stats::Estimate& b) {
        ConvergeCheck k;
        k.base = b.mean, k.level = a.mean;
        k.diff = stats::differenceOf(a, b);
        k.allowed = std::max(c.relative * std::abs(b.mean), c.se_factor * k.diff.se);
        k.pass = std::abs(k.diff.d) <= k.allowed;
        return k;
      };
      row.ddp = check(row.dp, B.dp);
      row.dsinkage = check(row.sinkage, B.sinkage);
    }
  }
  for (const auto& l : c.levels) {
    const std::string f = convergeFactorName(l.factor);
    auto it = std::find_if(R.factors.begin(), R.factors.end(), [&](const auto& x) { return x.name == f; });
    if (it == R.factors.end()) R.factors.push_back({f}), it = R.factors.end() - 1;
    for (const auto& row : R.rows)
      if (row.level == l.name()) {
        it->complete = it->complete && row.complete == c.realisations;
        if (row.complete > 0) it->pass = it->pass && row.ddp.pass && row.dsinkage.pass;
      }
  }
  return R;
}

namespace {
json estimateJson(const stats::Estimate& e) {
  return {{"mean", e.mean}, {"se", e.se()}, {"var_run", e.var_run}, {"dof", e.dof}, {"n", e.n}, {"between", e.between}};
}
json checkJson(const ConvergeCheck& k) {
  return {{"change", k.diff.d}, {"se", k.diff.se}, {"dof", k.diff.dof}, {"ci95", {k.diff.lo, k.diff.hi}},
          {"p", k.diff.p},      {"allowed", k.allowed}, {"pass", k.pass}};
}

void writeOutputs(const ConvergeConfig& c, const ConvergeResult& R, double wall_s, const std::string& farm) {
  std::ostringstream csv, md;
  csv << "level,slip,realisations,dp_N,dp_se_N,sinkage_m,sinkage_se_m,torque_Nm,torque_se_Nm,ddp_N,ddp_se_N,ddp_allowed_N,"
         "dp_pass,dsinkage_m,dsinkage_se_m,dsinkage_allowed_m,sinkage_pass,between,steady,wall_s,grains\n";
  json J;
  J["source"] = c.source, J["base"] = c.base.text, J["realisations"] = c.realisations;
  J["tolerance"] = {{"relative", c.relative}, {"se", c.se_factor}};
  J["wall_s"] = wall_s, J["farm"] = farm;
  md << "# Convergence, one factor at a time\n\nBase: `" << c.base.text << "`; " << c.realisations
     << " realisation(s) per variant (bed seeds from the base's); a change passes when it is within max("
     << fmt(100 * c.relative) << " % of the baseline, " << fmt(c.se_factor)
     << " SE of the change). SEs are between realisations, pooled over the variants of a slip "
        "(each its own mean); with one realisation they are the runs' own window SEs and miss the "
        "bed-to-bed scatter. "
     << (c.report_only ? "Report of the cases finished so far (--report)" : "Wall " + util::timeText(wall_s) + " on " + farm)
     << ".\n\n"
     << "| variant | slip | DP [N] | dDP [N] (allowed) | sinkage [mm] | dsinkage [mm] (allowed) | steady | grains | wall [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : R.rows) {
    const bool base = row.level == "baseline";
    csv << row.level << "," << row.slip << "," << row.complete << "," << row.dp.mean << "," << row.dp.se() << ","
        << row.sinkage.mean << "," << row.sinkage.se() << "," << row.torque.mean << "," << row.torque.se() << ",";
    if (base || !row.complete)
      csv << ",,,,,,,";
    else
      csv << row.ddp.diff.d << "," << row.ddp.diff.se << "," << row.ddp.allowed << "," << row.ddp.pass << ","
          << row.dsinkage.diff.d << "," << row.dsinkage.diff.se << "," << row.dsinkage.allowed << "," << row.dsinkage.pass
          << ",";
    csv << row.dp.between << "," << row.steady << "," << row.wall_s << "," << row.grains << "\n";
    json jr = {{"level", row.level}, {"slip", row.slip},   {"realisations", row.complete}, {"steady", row.steady},
               {"wall_s", row.wall_s}, {"grains", row.grains}};
    if (row.complete) jr["dp_N"] = estimateJson(row.dp), jr["sinkage_m"] = estimateJson(row.sinkage),
                      jr["torque_Nm"] = estimateJson(row.torque);
    if (!base && row.complete) jr["ddp_N"] = checkJson(row.ddp), jr["dsinkage_m"] = checkJson(row.dsinkage);
    J["rows"].push_back(jr);
    char b[512];
    if (!row.complete) {
      std::snprintf(b, sizeof b, "| %s | %.2f | not run | | | | | | |\n", row.level.c_str(), row.slip);
    } else if (base) {
      std::snprintf(b, sizeof b, "| **%s** | %.2f | %.2f ± %.2f | | %.2f ± %.2f | | %s | %.0f | %.0f |\n", row.level.c_str(),
                    row.slip, row.dp.mean, row.dp.se(), 1e3 * row.sinkage.mean, 1e3 * row.sinkage.se(),
                    row.steady ? "yes" : "no", row.grains, row.wall_s);
    } else {
      std::snprintf(b, sizeof b,
                    "| %s | %.2f | %.2f ± %.2f | %+.2f ± %.2f (%.2f) %s | %.2f ± %.2f | %+.2f ± %.2f (%.2f) %s | %s | %.0f | %.0f |\n",
                    row.level.c_str(), row.slip, row.dp.mean, row.dp.se(), row.ddp.diff.d, row.ddp.diff.se,
                    row.ddp.allowed, row.ddp.pass ? "ok" : "**moved**", 1e3 * row.sinkage.mean,
                    1e3 * row.sinkage.se(), 1e3 * row.dsinkage.diff.d, 1e3 * row.dsinkage.diff.se,
                    1e3 * row.dsinkage.allowed, row.dsinkage.pass ? "ok" : "**moved**", row.steady ? "yes" : "no",
                    row.grains, row.wall_s);
    }
    md << b;
  }
  md << "\n| factor | converged at these levels |\n|---|---|\n";
  for (const auto& f : R.factors) {
    md << "| " << f.name << " | "
       << (!f.pass ? "**no**: a level moved DP or sinkage" : f.complete ? "yes" : "not yet: some cases have not finished")
       << " |\n";
    J["factors"][f.name] = f.converged();
  }
  std::filesystem::create_directories(c.out_dir);
  util::writeFileAtomic(c.out_dir + "/converge.csv", csv.str());
  util::writeFileAtomic(c.out_dir + "/converge.json", J.dump(2) + "\n");
  util::writeFileAtomic(c.out_dir + "/converge.md", md.str());
  std::cout << md.str();
}
}  // namespace

int runConverge(ConvergeConfig c, int jobs_override, int threads_override) {
  if (jobs_override > 0) c.jobs = jobs_override;
  if (threads_override > 0) c.threads = threads_override;
  auto farm = Farm::make(c.jobs);
  const int threads = farm->threadsPerCase(c.threads);
  const util::Stopwatch t0;
  // The base resolved once: the levels scale its values.
  const SweepVariant b0 = makeVariant(c.source, c.base, "baseline", YAML::Node(YAML::NodeType::Map));
  WheelRunConfig B = b0.cfg;
  B.slips = c.slips;  // the study's slips, not the base's: the drive-time level sizes its bed for them
  for (const auto& l : c.levels)
    if (!B.bed_file.empty() && l.factor != ConvergeFactor::TimeStep)
      throw ConfigError(c.source + ": factors: " + convergeFactorName(l.factor) +
                        " changes the bed, but the base names a bed file; give a bed spec (bed: {preset: ...}) instead");
  if (!B.bed_file.empty() && c.realisations > 1)
    throw ConfigError(c.source + ": realisations: new bed seeds need a bed spec, but the base names a bed file");
  SweepPlan plan;
  plan.source = c.source;
  plan.out_dir = c.out_dir;
  plan.report_only = c.report_only;
  std::vector<std::string> level_of;
  std::vector<ConvergeLevel> all{{ConvergeFactor::TimeStep, 1}};  // the baseline, by its name below
  all.insert(all.end(), c.levels.begin(), c.levels.end());
  for (std::size_t L = 0; L < all.size(); ++L) {
    BaseConfig base = c.base;
    base.node = YAML::Clone(c.base.node);
    YAML::Node set = L == 0 ? YAML::Node(YAML::NodeType::Map) : convergeSet(all[L], B, base.node);
    const std::string lname = L == 0 ? "baseline" : all[L].name();
    for (int k = 0; k < c.realisations; ++k) {
      const std::uint64_t seed = B.bed_spec.seed + static_cast<std::uint64_t>(k);
      YAML::Node s = YAML::Clone(set);
      if (B.bed_file.empty()) s["bed"]["bed"]["seed"] = seed;
      s["rig"]["slips"] = c.slips;
      plan.variants.push_back(makeVariant(c.source, base, lname + "-s" + std::to_string(seed), s));
      if (threads > 0) plan.variants.back().cfg.threads = threads;
      level_of.push_back(lname);
    }
  }
  planBeds(plan);
  if (farm->root())
    std::cerr << "interlock converge: " << c.levels.size() << " level(s) and the baseline x " << c.realisations
              << " realisation(s) x " << c.slips.size() << " slips = " << plan.variants.size() * c.slips.size()
              << " cases on " << farm->describe() << "; results in " << c.out_dir << "\n";
  const auto res = runPlan(plan, *farm);
  if (!farm->root()) return 0;
  const ConvergeResult R = analyseConvergence(c, level_of, res);
  writeOutputs(c, R, t0.seconds(), farm->describe());
  const bool ok = std::all_of(res.begin(), res.end(), [](const VariantResult& v) { return v.complete; });
  return ok ? 0 : 6;
}

}  // namespace interlock::studies
