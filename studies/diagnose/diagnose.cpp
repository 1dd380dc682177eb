// SPDX-License-Identifier: GPL-3.0-or-later
// `interlock diagnose`: the plan (config reader, default candidates) and the command, which
// runs the named steps in order: simulate, score, select (decide), verify, report.
#include "studies/diagnose/diagnose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shapes/util/clock.hpp"
#include "studies/diagnose/detail.hpp"

namespace interlock::studies {

using namespace diag;
using yamlcheck::ConfigError;
using yamlcheck::Reader;
using yamlcheck::relativeTo;

namespace {
DiagnoseCandidate candidate(std::string name, std::vector<YAML::Node> levels, int parameters) {
  DiagnoseCandidate c;
  c.name = std::move(name), c.levels = std::move(levels), c.parameters = parameters;
  return c;
}

/// The grain_contact parameter every level of `d` sets alone, with its values and the baseline's
/// (rolling_friction, cohesion_Jm3, friction): then the magnitude can be fitted continuously.
void inferMagnitudes(DiagnoseCandidate& d, const WheelRunConfig& b) {
  d.magnitudes.clear(), d.magnitude_name.clear();
  std::string key;
  std::vector<double> v;
  for (const auto& l : d.levels) {
    if (!l.IsMap() || l.size() != 1 || !l["grain_contact"] || !l["grain_contact"].IsMap() || l["grain_contact"].size() != 1)
      return;
    const auto kv = *l["grain_contact"].begin();
    const std::string k = kv.first.as<std::string>();
    if (!key.empty() && k != key) return;
    key = k;
    try {
      v.push_back(kv.second.as<double>());
    } catch (const std::exception&) {
      return;
    }
  }
  const auto& g = b.rig.grain_contact;
  const auto& mat = b.bed_spec.material;
  double base = std::numeric_limits<double>::quiet_NaN();
  if (key == "rolling_friction") base = std::isfinite(g.rolling_friction) ? g.rolling_friction : mat.rolling_friction;
  else if (key == "cohesion_Jm3") base = std::isfinite(g.cohesion_Jm3) ? g.cohesion_Jm3 : mat.cohesion_Jm3;
  else if (key == "friction") base = runFriction(b);
  else return;
  d.magnitude_name = "grain_contact." + key, d.magnitudes = v, d.base_magnitude = base;
}
}  // namespace

std::vector<DiagnoseCandidate> defaultCandidates(const WheelRunConfig& b) {
  std::vector<DiagnoseCandidate> out;
  const bool spec = b.bed_file.empty();  // a bed file cannot be re-made with other grains
  if (spec && b.bed_spec.grain.kind != bed::GrainKind::Polyhedron) {
    // Angular grains at the same volume-equivalent size and target packing; half the step, since
    // the stiff wheel crushes corners (a polyhedron overlapped 0.54 d at the bed's step in the
    // quick shape comparison).
    YAML::Node s;
    s["bed"]["grain"]["shape"] = "polyhedron";
    s["rig"]["dt_scale"] = num(0.5 * b.rig.dt_scale);
    out.push_back(candidate("polyhedral-grains", {s}, 0));
  }
  if (spec && b.bed_spec.grain.size.kind == "mono") {
    // d_max / d_min = 2 about the same median: Johnson et al.'s "broader size distribution".
    YAML::Node s;
    s["bed"]["grain"]["distribution"] = "uniform";
    s["bed"]["grain"]["spread"] = num(2.0);
    // The largest class must fit a layer twice (BedSpec::validate): fewer, thicker layers if not.
    bed::SizeDistribution wide = b.bed_spec.grain.size;
    wide.kind = "uniform", wide.spread = 2.0;
    const double d_max = wide.classDiameters().back();
    const int layers = std::max(1, std::min(b.bed_spec.layers, static_cast<int>(std::floor(b.bed_spec.depth_m / (2 * d_max)))));
    if (layers != b.bed_spec.layers) s["bed"]["bed"]["layers"] = layers;
    out.push_back(candidate("size-distribution", {s}, 0));
  }
  {
    DiagnoseCandidate c = candidate("rolling-resistance", {}, 1);
    const double mr = std::isfinite(b.rig.grain_contact.rolling_friction) ? b.rig.grain_contact.rolling_friction
                                                                          : b.bed_spec.material.rolling_friction;
    for (double v : mr < 0.05 ? std::vector<double>{0.1, 0.3} : std::vector<double>{std::min(1.0, 2 * mr), std::min(1.0, 4 * mr)}) {
      YAML::Node s;
      s["grain_contact"]["rolling_friction"] = num(v);
      c.levels.push_back(s);
    }
    out.push_back(c);
  }
  {
    // Cohesion energy density as a fraction of the grains' Young's modulus: the SJKR force
    // 2 pi k R* delta over the Hertz force (4/3) E* sqrt(R*) delta^1.5 is
    // 3 pi k sqrt(R*) / (2 E* sqrt(delta)), so k / E fixes it at a given relative overlap,
    // whatever the grain size and stiffness.
    const double nu = b.bed_spec.material.nu;
    const double E = b.bed_spec.material.E_Pa > 0 ? b.bed_spec.material.E_Pa : 2 * b.bed_spec.shear_modulus_Pa * (1 + nu);
    DiagnoseCandidate c = candidate("cohesion", {}, 1);
    for (double f : {0.004, 0.016}) {
      YAML::Node s;
      s["grain_contact"]["cohesion_Jm3"] = num(f * E);
      c.levels.push_back(s);
    }
    out.push_back(c);
  }
  {
    const double mu = runFriction(b);
    DiagnoseCandidate c = candidate("refit", {}, 1);
    for (double f : {0.6, 1.4}) {
      YAML::Node s;
      s["grain_contact"]["friction"] = num(std::min(1.5, f * mu));
      c.levels.push_back(s);
    }
    out.push_back(c);
  }
  for (auto& d : out) inferMagnitudes(d, b);
  return out;
}

DiagnoseConfig loadDiagnoseConfig(const std::string& measured, const std::string& baseline, const std::string& plan) {
  DiagnoseConfig c;
  c.measured_path = measured;
  c.baseline_path = baseline;
  c.plan_path = plan;
  const MeasuredData m = readMeasured(measured);
  const WheelRunConfig base_cfg = loadWheelConfig(baseline);  // a bad baseline is named before anything runs
  if (plan.empty()) {
    c.candidate_replicates = c.replicates;
    return c;
  }
  const Reader r = Reader::load(plan);
  r.onlyKeys({"fit_slips", "replicates", "replicate_by", "candidate_replicates", "candidates", "candidates_if_fits", "triaxial", "p_value", "min_aic_gain", "seed", "include_unsteady", "runs_dir", "output", "jobs",
              "threads"});
  if (r.has("fit_slips")) {
    c.fit_slips = r.numbers("fit_slips", -0.999, 1, "(slip)");
    for (double s : c.fit_slips)
      if (!m.at(s)) r.fail("fit_slips", "slip " + std::to_string(s) + " is not in the measured data " + measured);
  }
  c.replicates = static_cast<int>(r.number("replicates", 1, 8, "(realisations of the baseline)", c.replicates));
  c.candidate_replicates = static_cast<int>(
      r.number("candidate_replicates", 1, 8, "(realisations of each candidate level)", c.replicates));
  if (r.has("replicate_by")) {
    const std::string b = r.text("replicate_by");
    if (b != "bed-seed" && b != "start-x") r.fail("replicate_by", "'" + b + "' is unknown; use bed-seed or start-x");
    c.replicate_by_start_x = b == "start-x";
  }
  if (r.has("candidates")) {
    c.candidates_given = true;
    const YAML::Node& cs = r.node()["candidates"];
    if (!cs.IsSequence() || cs.size() == 0)
      r.fail("candidates", "give a list of {name: NAME, levels: [{...overrides...}, ...]}");
    for (std::size_t k = 0; k < cs.size(); ++k) {
      const std::string where = "candidates." + std::to_string(k);
      if (!cs[k].IsMap()) r.fail(where, "expected {name: NAME, levels: [{...}, ...]} or {name: NAME, set: {...}}");
      const Reader v(r.file(), cs[k], where + ".");
      v.onlyKeys({"name", "levels", "set", "parameters"});
      v.plainKeysThroughout("set");
      v.plainKeysThroughout("levels");
      DiagnoseCandidate d;
      d.name = v.text("name");
      if (d.name.empty() || d.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos ||
          d.name.rfind("baseline", 0) == 0)
        v.fail("name", "'" + d.name + "' must be lower-case letters, digits and '-' (e.g. rolling-resistance), not baseline*");
      for (const auto& o : c.candidates)
        if (o.name == d.name) v.fail("name", "'" + d.name + "' names two candidates");
      if (v.has("levels") == v.has("set")) v.fail("levels", "give either levels: [{...}, ...] or set: {...}");
      if (v.has("set")) {
        if (!cs[k]["set"].IsMap()) v.fail("set", "expected a map of overrides of the baseline config");
        d.levels.push_back(cs[k]["set"]);
      } else {
        const YAML::Node& ls = cs[k]["levels"];
        if (!ls.IsSequence() || ls.size() == 0) v.fail("levels", "expected a non-empty list of override maps");
        for (std::size_t j = 0; j < ls.size(); ++j) {
          if (!ls[j].IsMap()) v.fail("levels." + std::to_string(j), "expected a map of overrides of the baseline config");
          d.levels.push_back(ls[j]);
        }
      }
      d.parameters = static_cast<int>(v.number("parameters", 0, 10, "(fitted parameters)", d.levels.size() > 1 ? 1 : 0));
      inferMagnitudes(d, base_cfg);
      c.candidates.push_back(d);
    }
  }
  if (r.has("candidates_if_fits")) {
    const std::string s = r.text("candidates_if_fits");
    if (s != "false" && s != "true") r.fail("candidates_if_fits", "give true or false");
    c.candidates_if_fits = s == "true";
  }
  c.include_unsteady = r.flag("include_unsteady", c.include_unsteady);
  if (r.has("triaxial")) {
    const YAML::Node& t = r.node()["triaxial"];
    if (t.IsScalar()) {
      const std::string s = r.text("triaxial");
      if (s != "false" && s != "true") r.fail("triaxial", "give false, true or {grains: N, max_strain: E, confining_kPa: P}");
      c.triaxial = s == "true";
    } else {
      const Reader t2 = r.child("triaxial");
      t2.onlyKeys({"grains", "max_strain", "confining_kPa"});
      c.triaxial_grains = static_cast<int>(t2.number("grains", 20, 100000, "(count)", c.triaxial_grains));
      c.triaxial_max_strain = t2.number("max_strain", 0.01, 0.5, "(axial strain)", c.triaxial_max_strain);
      c.triaxial_confining_Pa = 1e3 * t2.number("confining_kPa", 0.01, 1e4, "kPa", 1e-3 * c.triaxial_confining_Pa);
    }
  }
  c.p_value = r.number("p_value", 1e-6, 0.5, "(probability)", c.p_value);
  c.min_aic_gain = r.number("min_aic_gain", 0, 1e3, "(chi2 units)", c.min_aic_gain);
  c.seed = static_cast<std::uint64_t>(r.number("seed", 0, 9.0e15, "(integer)", static_cast<double>(c.seed)));
  if (r.has("runs_dir")) c.runs_dir = relativeTo(plan, r.text("runs_dir"));
  readFarmKeys(r, plan, c.out_dir, c.jobs, c.threads);
  return c;
}

int runDiagnose(DiagnoseConfig c, int jobs_override, int threads_override) {
  if (jobs_override > 0) c.jobs = jobs_override;
  if (threads_override > 0) c.threads = threads_override;
  if (c.candidate_replicates <= 0) c.candidate_replicates = c.replicates;  // like with like
  const util::Stopwatch t0;
  // 1. simulate: the baseline's realisations, then the candidates' unless the baseline fits.
  Simulation S = simulate(c, t0);
  // 2. score: every candidate level's prediction from its own realisations.
  const std::vector<CandidateInput> cands = candidateInputs(S);
  // 3. select: scores, magnitudes, AIC gains against the selection null, the cause.
  const Decision D = decide(S.meas_scored, S.baseline.base, S.baseline.complete, S.slips_scored, S.fit_scored,
                            S.held_scored, cands, c.p_value, c.min_aic_gain, c.seed);
  if (!S.farm->root()) return S.all_done ? 0 : 6;
  // 4. verify: the material's triaxial curves, baseline and cause.
  const Verification V = verifyMaterial(c, S, D);
  // 5. report: diagnosis.json, diagnosis.md, the plots.
  report(c, S, D, V, t0);
  return S.all_done ? 0 : 6;
}

}  // namespace interlock::studies
