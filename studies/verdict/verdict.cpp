// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/verdict/verdict.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "shapes/util/clock.hpp"
#include "shapes/util/files.hpp"
#include "studies/plots/run_plot.hpp"

namespace interlock::studies {

using nlohmann::json;
using yamlcheck::ConfigError;
using yamlcheck::Reader;

namespace {
bool validName(const std::string& s) {
  return !s.empty() && s[0] != '.' && s != "beds" &&
         s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._+-") == std::string::npos;
}
std::string num(double v, const char* f = "%.2f") {
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string signedNum(double v) { return num(v, "%+.1f"); }
/// In the verdict's low-slip family (slip <= low_slip_max, to rounding of the configured slips).
bool lowSlip(double slip, double low_slip_max) { return slip <= low_slip_max + 1e-12; }
}  // namespace

VerdictConfig loadVerdictConfig(const std::string& path) {
  const Reader r = Reader::load(path);
  r.onlyKeys({"base", "preset", "slips", "realisations", "columns", "compare", "low_slip_max", "level", "output", "jobs",
              "threads"});
  VerdictConfig c;
  c.source = path;
  c.base = readBase(r, path);
  if (r.has("slips")) {
    c.slips = r.numbers("slips", -0.999, 1, "(slip)");
    auto s = c.slips;
    std::sort(s.begin(), s.end());
    if (std::adjacent_find(s.begin(), s.end()) != s.end()) r.fail("slips", "a slip is listed twice");
  }
  c.realisations = static_cast<int>(r.number("realisations", 1, 100, "(count)", c.realisations));
  const YAML::Node& cs = r.node()["columns"];
  if (!cs || !cs.IsSequence() || cs.size() < 2)
    r.fail("columns", "list at least two columns: {name: NAME, set: {...overrides of the base...}}");
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const std::string key = "columns." + std::to_string(k);
    if (!cs[k].IsMap()) r.fail(key, "expected {name: NAME, set: {...}, realisations: N}");
    const Reader v(r.file(), cs[k], key + ".");
    v.onlyKeys({"name", "set", "realisations", "lanes", "slips"});
    v.plainKeysThroughout("set");
    VerdictColumn col;
    col.name = v.text("name");
    if (!validName(col.name))
      v.fail("name", "'" + col.name + "' must be a folder name: letters, digits, '.', '_', '-', '+' (not 'beds')");
    for (const auto& o : c.columns)
      if (o.name == col.name) v.fail("name", "'" + col.name + "' names two columns");
    col.set = v.has("set") ? YAML::Clone(cs[k]["set"]) : YAML::Node(YAML::NodeType::Map);
    if (!col.set.IsMap()) v.fail("set", "expected a map of overrides, e.g. {bed: {grain: {shape: sphere}}}");
    if (col.set["bed"].IsMap() && col.set["bed"]["bed"].IsMap() && col.set["bed"]["bed"]["seed"])
      v.fail("set", "bed.bed.seed: the realisations choose the seeds; remove it from the column");
    col.realisations = static_cast<int>(v.number("realisations", 1, 100, "(count)", 0));
    if (v.has("slips")) {
      col.slips = v.numbers("slips", -0.999, 1, "(slip)");
      for (double x : col.slips)
        if (std::none_of(c.slips.begin(), c.slips.end(), [&](double y) { return std::abs(x - y) < 1e-9; }))
          v.fail("slips", "slip " + num(x, "%g") + " is not in the study's slips (a column runs a subset of them)");
    }
    if (v.has("lanes")) {
      if (v.has("realisations")) v.fail("lanes", "give lanes or realisations, not both (each lane is one realisation)");
      col.lanes_y_m = v.numbers("lanes", 1e-3, 100, "m (the wheel's mid-plane across the bed)");
      if (col.lanes_y_m.size() < 2) v.fail("lanes", "give at least two lanes: one lane is one realisation");
      col.realisations = static_cast<int>(col.lanes_y_m.size());
      if (col.set["rig"].IsMap() && col.set["rig"]["lane_y_m"]) v.fail("set", "rig.lane_y_m: the lanes set it; remove it");
    }
    c.columns.push_back(col);
  }
  auto known = [&](const std::string& n) {
    return std::any_of(c.columns.begin(), c.columns.end(), [&](const VerdictColumn& x) { return x.name == n; });
  };
  const YAML::Node& cmp = r.node()["compare"];
  if (cmp) {
    if (!cmp.IsSequence()) r.fail("compare", "expected a list of [a, b] pairs of column names");
    for (std::size_t k = 0; k < cmp.size(); ++k) {
      if (!cmp[k].IsSequence() || cmp[k].size() != 2 || !cmp[k][0].IsScalar() || !cmp[k][1].IsScalar())
        r.fail("compare." + std::to_string(k), "expected [a, b]: the difference a - b of two column names");
      const std::string a = cmp[k][0].as<std::string>(), b = cmp[k][1].as<std::string>();
      if (!known(a) || !known(b) || a == b)
        r.fail("compare." + std::to_string(k), "[" + a + ", " + b + "]: two different names from columns");
      c.compare.push_back({a, b});
    }
  } else {
    for (std::size_t k = 1; k < c.columns.size(); ++k) c.compare.push_back({c.columns[k].name, c.columns[k - 1].name});
  }
  c.low_slip_max = r.number("low_slip_max", -1, 1, "(slip)", c.low_slip_max);
  c.level = r.number("level", 0.5, 0.999, "(confidence level)", c.level);
  readFarmKeys(r, path, c.out_dir, c.jobs, c.threads);
  return c;
}

VerdictResult analyseVerdict(const VerdictConfig& c, const std::vector<std::string>& variant_column,
                             const std::vector<VariantResult>& res) {
  VerdictResult R;
  for (const auto& col : c.columns) {
    ColumnResult cr;
    cr.name = col.name;
    cr.realisations = col.realisations > 0 ? col.realisations : c.realisations;
    for (double slip : c.slips) {
      std::vector<double> dp, dps, dpd, sk, sks, skd, tq, tqs;
      bool steady = true;
      for (std::size_t v = 0; v < res.size(); ++v) {
        if (variant_column[v] != col.name) continue;
        const CaseResult* k = caseAt(res[v], slip);
        if (!k) continue;
        const auto& S = k->summary;
        dp.push_back(S.dp_N), dps.push_back(S.dp_se_N), dpd.push_back(S.n_eff_dp - 1);
        sk.push_back(S.sinkage_m), sks.push_back(S.sinkage_se_m), skd.push_back(S.n_eff_sinkage - 1);
        tq.push_back(S.torque_Nm), tqs.push_back(S.torque_se_Nm);
        steady = steady && S.steady;
      }
      if (dp.empty()) continue;
      ColumnPoint p;
      p.slip = slip, p.steady = steady;
      // Each column its own variance: its realisations' spread at this slip.
      p.dp = stats::estimateOf(dp, dps, dpd);
      p.sinkage = stats::estimateOf(sk, sks, skd);
      p.torque = stats::estimateOf(tq, tqs, dpd);
      cr.points.push_back(p);
    }
    R.columns.push_back(cr);
  }
  auto column = [&](const std::string& n) -> const ColumnResult& {
    return *std::find_if(R.columns.begin(), R.columns.end(), [&](const ColumnResult& x) { return x.name == n; });
  };
  for (const auto& [a, b] : c.compare) {
    PairResult pr;
    pr.a = a, pr.b = b;
    for (const auto& pa : column(a).points)
      for (const auto& pb : column(b).points)
        if (pa.slip == pb.slip) {
          pr.points.push_back({pa.slip, stats::differenceOf(pa.dp, pb.dp, c.level),
                               stats::differenceOf(pa.sinkage, pb.sinkage, c.level)});
          pr.points.back().between = pa.dp.between && pb.dp.between;
        }
    std::vector<PairPoint*> low;
    std::vector<double> low_p;
    for (auto& q : pr.points)
      if (lowSlip(q.slip, c.low_slip_max)) low.push_back(&q), low_p.push_back(q.dp.p);
    const std::vector<double> adj = stats::holmAdjusted(low_p);
    for (std::size_t j = 0; j < low.size(); ++j) low[j]->dp_p_holm = adj[j];
    pr.sentence = verdictSentence(pr, c.low_slip_max, c.level);
    R.pairs.push_back(pr);
  }
  return R;
}

std::string verdictSentence(const PairResult& p, double low_slip_max, double level) {
  std::vector<const PairPoint*> low;
  for (const auto& q : p.points)
    if (lowSlip(q.slip, low_slip_max)) low.push_back(&q);
  const std::string lv = num(100 * level, "%.0f") + " %";
  if (low.empty()) return p.a + " vs " + p.b + ": no slip <= " + num(low_slip_max) + " finished in both.";
  std::vector<std::string> up, down, unresolved, single;
  std::string detail;
  const double alpha = 1 - level;
  for (const auto* q : low) {
    const auto& d = q->dp;
    const std::string at = "i = " + num(q->slip, "%g");
    const bool resolved = q->between && q->dp_p_holm >= 0 && q->dp_p_holm < alpha;
    if (!q->between) single.push_back(at);
    (resolved && d.d > 0 ? up : resolved && d.d < 0 ? down : unresolved).push_back(at);
    detail += std::string(detail.empty() ? "" : "; ") + at + ": " + signedNum(d.d) + " N [" + signedNum(d.lo) + ", " +
              signedNum(d.hi) + "], Holm p " + num(q->dp_p_holm, "%.3f");
  }
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t k = 0; k < v.size(); ++k) s += (k ? (k + 1 == v.size() ? " and " : ", ") : "") + v[k];
    return s;
  };
  std::string s = p.a + " - " + p.b + ", DP at slips <= " + num(low_slip_max, "%g") + ": ";
  if (up.size() == low.size())
    s += p.a + " raises DP at every one of them";
  else if (down.size() == low.size())
    s += p.a + " lowers DP at every one of them";
  else if (up.empty() && down.empty())
    s += std::string("no difference is resolved at the ") + (low.size() > 1 ? "family-wise " : "") +
         num(100 * alpha, "%g") + " % level";
  else {
    std::vector<std::string> parts;
    if (!up.empty()) parts.push_back("raises DP at " + list(up));
    if (!down.empty()) parts.push_back("lowers DP at " + list(down));
    if (!unresolved.empty()) parts.push_back("is not resolved at " + list(unresolved));
    s += p.a + " " + list(parts);
  }
  const std::string family =
      low.size() > 1 ? "Holm-adjusted p over the " + std::to_string(low.size()) + " slips < " + num(alpha, "%g")
                     : "p < " + num(alpha, "%g");
  s += " (resolved: " + family + "; " + lv + " intervals per slip: " + detail + ").";
  if (!single.empty())
    s += " At " + list(single) + " a column has a single realisation: its window SE misses the bed-to-bed "
         "scatter, so no difference there is called resolved.";
  return s;
}

namespace {
json estimateJson(const stats::Estimate& e) {
  return {{"mean", e.mean}, {"se", e.se()}, {"dof", e.dof}, {"n", e.n}, {"between", e.between}};
}
json diffJson(const stats::Difference& d) {
  return {{"d", d.d}, {"se", d.se}, {"dof", d.dof}, {"lo", d.lo}, {"hi", d.hi}, {"p", d.p}};
}

void writeVerdict(const VerdictConfig& c, const VerdictResult& R, double wall_s, const std::string& farm) {
  std::ostringstream csv, dcsv, md;
  json J;
  J["source"] = c.source, J["base"] = c.base.text, J["level"] = c.level, J["low_slip_max"] = c.low_slip_max;
  J["wall_s"] = wall_s, J["farm"] = farm;
  csv << "column,slip,realisations,dp_N,dp_se_N,sinkage_m,sinkage_se_m,torque_Nm,torque_se_Nm,between,steady\n";
  for (const auto& col : R.columns) {
    json jc = {{"name", col.name},           {"realisations", col.realisations}, {"bed_packing", col.bed_packing},
               {"grains", col.grains},       {"bed_core_h", col.bed_core_s / 3600}, {"case_core_h", col.case_core_s / 3600},
               {"us_per_grain_step", col.us_per_grain_step}, {"cost_is_cpu_time", col.cost_measured}};
    for (const auto& p : col.points) {
      csv << col.name << "," << p.slip << "," << p.dp.n << "," << p.dp.mean << "," << p.dp.se() << "," << p.sinkage.mean
          << "," << p.sinkage.se() << "," << p.torque.mean << "," << p.torque.se() << "," << p.dp.between << ","
          << p.steady << "\n";
      jc["points"].push_back({{"slip", p.slip},
                              {"dp_N", estimateJson(p.dp)},
                              {"sinkage_m", estimateJson(p.sinkage)},
                              {"torque_Nm", estimateJson(p.torque)},
                              {"steady", p.steady}});
    }
    J["columns"].push_back(jc);
  }
  dcsv << "a,b,slip,ddp_N,ddp_se_N,ddp_dof,ddp_lo_N,ddp_hi_N,ddp_p,ddp_p_holm,dsinkage_m,dsinkage_se_m,dsinkage_lo_m,"
          "dsinkage_hi_m,dsinkage_p\n";
  for (const auto& pr : R.pairs) {
    json jp = {{"a", pr.a}, {"b", pr.b}, {"sentence", pr.sentence}};
    for (const auto& q : pr.points) {
      dcsv << pr.a << "," << pr.b << "," << q.slip << "," << q.dp.d << "," << q.dp.se << "," << q.dp.dof << "," << q.dp.lo
           << "," << q.dp.hi << "," << q.dp.p << "," << (q.dp_p_holm >= 0 ? num(q.dp_p_holm, "%.6g") : "") << ","
           << q.sinkage.d << "," << q.sinkage.se << "," << q.sinkage.lo << ","
           << q.sinkage.hi << "," << q.sinkage.p << "\n";
      json jq = {{"slip", q.slip}, {"dp_N", diffJson(q.dp)}, {"sinkage_m", diffJson(q.sinkage)}};
      if (q.dp_p_holm >= 0) jq["dp_p_holm"] = q.dp_p_holm;
      jp["points"].push_back(jq);
    }
    J["pairs"].push_back(jp);
  }
  md << "# The shape question: " << c.base.text << "\n\nEach column: the base with only its `set` changed, run as "
     << "realisations on beds of new seeds; means with standard errors from the realisations' spread (one "
        "realisation: its own window's SE, which misses the bed-to-bed scatter, marked †). Differences: "
     << num(100 * c.level, "%.0f")
     << " % Welch intervals, each column its own variance. "
     << (c.report_only ? "Report of the cases finished so far (--report)" : "Wall " + util::timeText(wall_s) + " on " + farm)
     << "; each column's own cost is under Columns.\n\n## Verdict\n\n";
  for (const auto& pr : R.pairs) md << "- " << pr.sentence << "\n";
  md << "\n## Columns\n\n| column | realisations | bed packing | grains | bed core-h | cases core-h | µs per grain-step |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& col : R.columns)
    md << "| " << col.name << " | " << col.realisations << " | " << num(col.bed_packing, "%.4f") << " | " << col.grains
       << " | " << num(col.bed_core_s / 3600, "%.3f") << " | " << num(col.case_core_s / 3600, "%.3f") << " | "
       << num(col.us_per_grain_step, "%.2f") << (col.cost_measured ? "" : " ‡") << " |\n";
  if (std::any_of(R.columns.begin(), R.columns.end(), [](const ColumnResult& x) { return !x.cost_measured; }))
    md << "\n‡ from wall time x threads (runs written before CPU time was recorded): an upper bound "
          "whenever other processes shared the cores.\n";
  md << "\n## DP [N] and sinkage [mm] per slip\n\n| slip |";
  for (const auto& col : R.columns) md << " DP " << col.name << " |";
  for (const auto& col : R.columns) md << " sinkage " << col.name << " |";
  md << "\n|---|";
  for (std::size_t k = 0; k < 2 * R.columns.size(); ++k) md << "---|";
  md << "\n";
  for (double slip : c.slips) {
    md << "| " << num(slip, "%g") << " |";
    for (int q = 0; q < 2; ++q)
      for (const auto& col : R.columns) {
        const auto it = std::find_if(col.points.begin(), col.points.end(), [&](const ColumnPoint& p) { return p.slip == slip; });
        if (it == col.points.end()) {
          md << " – |";
          continue;
        }
        const auto& e = q == 0 ? it->dp : it->sinkage;
        const double f = q == 0 ? 1 : 1e3;
        md << " " << num(f * e.mean, "%.1f") << " ± " << num(f * e.se(), "%.1f") << (e.between ? "" : "†")
           << (it->steady ? "" : "*") << " |";
      }
    md << "\n";
  }
  md << "\n\\* not steady in at least one realisation.\n\n## Spread of one realisation\n\nThe standard "
        "deviation of one realisation's DP [N] and sinkage [mm] (degrees of freedom): between realisations "
        "(beds of new seeds, or lanes of one bed), or † a single run's window SE.\n\n| column | slip | DP sd | sinkage sd |\n"
        "|---|---|---|---|\n";
  for (const auto& col : R.columns)
    for (const auto& p : col.points)
      md << "| " << col.name << " | " << num(p.slip, "%g") << " | " << num(std::sqrt(p.dp.var_run), "%.2f") << " ("
         << num(p.dp.dof, "%.0f") << ")" << (p.dp.between ? "" : "†") << " | "
         << num(1e3 * std::sqrt(p.sinkage.var_run), "%.2f") << (p.sinkage.between ? "" : "†") << " |\n";
  md << "\n## Differences\n\nEach slip's own interval and p; Holm p: adjusted over the slips <= "
     << num(c.low_slip_max, "%g") << " (the verdict's family), what the sentence above goes by.\n\n"
        "| a − b | slip | dDP [N] | interval | p | Holm p | dsinkage [mm] | interval |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& pr : R.pairs)
    for (const auto& q : pr.points)
      md << "| " << pr.a << " − " << pr.b << " | " << num(q.slip, "%g") << " | " << signedNum(q.dp.d) << " ± "
         << num(q.dp.se, "%.1f") << " | [" << signedNum(q.dp.lo) << ", " << signedNum(q.dp.hi) << "] | "
         << num(q.dp.p, "%.3f") << " | " << (q.dp_p_holm >= 0 ? num(q.dp_p_holm, "%.3f") : "–") << " | "
         << signedNum(1e3 * q.sinkage.d) << " | [" << signedNum(1e3 * q.sinkage.lo)
         << ", " << signedNum(1e3 * q.sinkage.hi) << "] |\n";
  std::filesystem::create_directories(c.out_dir);
  util::writeFileAtomic(c.out_dir + "/verdict.csv", csv.str());
  util::writeFileAtomic(c.out_dir + "/differences.csv", dcsv.str());
  util::writeFileAtomic(c.out_dir + "/verdict.json", J.dump(2) + "\n");
  util::writeFileAtomic(c.out_dir + "/verdict.md", md.str());
  runPlot("plot_verdict.py", {c.out_dir + "/verdict.png", c.out_dir + "/verdict.json"});
  std::cout << md.str();
}
}  // namespace

int runVerdict(VerdictConfig c, int jobs_override, int threads_override) {
  if (jobs_override > 0) c.jobs = jobs_override;
  if (threads_override > 0) c.threads = threads_override;
  auto farm = Farm::make(c.jobs);
  const int threads = farm->threadsPerCase(c.threads);
  const util::Stopwatch t0;
  const SweepVariant b0 = makeVariant(c.source, c.base, "base", YAML::Node(YAML::NodeType::Map));
  if (!b0.cfg.bed_file.empty())
    throw ConfigError(c.source + ": base: the columns need beds of their own (matched by spec); give a bed spec "
                      "(bed: {preset: ...}), not a bed file");
  SweepPlan plan;
  plan.source = c.source;
  plan.out_dir = c.out_dir;
  plan.report_only = c.report_only;
  std::vector<std::string> column_of;
  for (const auto& col : c.columns) {
    const int n = col.realisations > 0 ? col.realisations : c.realisations;
    for (int k = 0; k < n; ++k) {
      const bool lanes = !col.lanes_y_m.empty();
      const std::uint64_t seed = b0.cfg.bed_spec.seed + static_cast<std::uint64_t>(lanes ? 0 : k);
      YAML::Node s = YAML::Clone(col.set);
      s["bed"]["bed"]["seed"] = seed;
      if (lanes) s["rig"]["lane_y_m"] = col.lanes_y_m[k];
      s["rig"]["slips"] = col.slips.empty() ? c.slips : col.slips;
      const std::string vname = col.name + (lanes ? "-l" + std::to_string(k + 1) : "-s" + std::to_string(seed));
      plan.variants.push_back(makeVariant(c.source, c.base, vname, s));
      if (threads > 0) plan.variants.back().cfg.threads = threads;
      column_of.push_back(col.name);
    }
  }
  planBeds(plan);
  if (farm->root())
    std::cerr << "interlock verdict: " << c.columns.size() << " columns, " << plan.variants.size() << " realisations x "
              << c.slips.size() << " slips on " << farm->describe() << "; results in " << c.out_dir << "\n";
  const auto res = runPlan(plan, *farm);
  if (!farm->root()) return 0;
  VerdictResult R = analyseVerdict(c, column_of, res);
  // Beds and cost: each bed's report (its packing as measured, its wall time) and each case's
  // wall time, times the threads it ran on.
  for (auto& col : R.columns) {
    int beds = 0;
    double grain_steps = 0;
    std::vector<std::string> seen;  // lanes share one bed: count it once
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      if (column_of[v] != col.name) continue;
      const auto& V = plan.variants[v];
      if (std::find(seen.begin(), seen.end(), V.bed_dir) == seen.end()) try {
        seen.push_back(V.bed_dir);
        if (!std::filesystem::exists(V.bed_dir + "/bed.json")) {
          std::cerr << "interlock verdict: the bed of " << V.name << " is not prepared yet (" << V.bed_dir << ")\n";
          continue;
        }
        const json b = json::parse(util::readFileBytes(V.bed_dir + "/bed.json"));
        col.bed_packing += b["report"]["packing"].get<double>(), ++beds;
        if (col.grains == 0) col.grains = b["report"]["grains"].get<int>();
        // CPU seconds where the bed measured them; else its wall time on the case's threads (an
        // upper bound when other processes shared the cores).
        const double cpu = b["report"].value("cpu_s", 0.0);
        col.bed_core_s += cpu > 0 ? cpu : b["report"]["wall_s"].get<double>() * V.cfg.threads;
        col.cost_measured = col.cost_measured && cpu > 0;
      } catch (const std::exception& e) {
        std::cerr << "interlock verdict: no bed report for " << V.name << " (" << e.what() << ")\n";
      }
      for (const auto& k : res[v].cases) {
        col.case_core_s += k.cpu_s > 0 ? k.cpu_s : k.wall_s * V.cfg.threads;
        col.cost_measured = col.cost_measured && k.cpu_s > 0;
        grain_steps += static_cast<double>(k.steps) * k.grains;
      }
    }
    if (beds) col.bed_packing /= beds;
    if (grain_steps > 0) col.us_per_grain_step = 1e6 * col.case_core_s / grain_steps;
  }
  writeVerdict(c, R, t0.seconds(), farm->describe());
  const bool ok = std::all_of(res.begin(), res.end(), [](const VariantResult& v) { return v.complete; });
  return ok ? 0 : 6;
}

}  // namespace interlock::studies
