// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// `interlock verdict VERDICT.yaml`: the shape question. The same wheel sweep on matched beds of
/// several grain columns (shapes, or a broader size distribution), each as realisations on
/// beds of new seeds; per column and slip the mean DP, sinkage and torque with its own
/// realisation variance; per compared pair (a, b) and slip the difference a - b with its
/// confidence interval and p-value (studies/stats/realisations.hpp); a plain sentence on the
/// low-slip difference; and the cost of each column in core-hours.
///
///   base: wheel_quick.yaml            # or preset: quick
///   slips: [0, 0.1, 0.3, 0.5, 0.7, 0.9]
///   realisations: 2                   # bed seeds per column (a column may say its own)
///   columns:                          # overrides of the base: only what makes the column
///     - {name: sphere, set: {bed: {grain: {shape: sphere}}}}
///     - {name: trisphere}
///     - {name: polyhedron, set: {bed: {grain: {shape: polyhedron}}, rig: {dt_scale: 0.5}}, realisations: 1}
///     - {name: lanes, set: {bed: {bed: {width_m: 0.66}}}, lanes: [0.11, 0.33, 0.55]}   # one wide bed
///   compare: [[polyhedron, trisphere], [trisphere, sphere]]
///   low_slip_max: 0.3                 # the verdict's slips
///   level: 0.95                       # of the intervals
///   output: {dir: ../../out/verdict}
///   jobs: 2
///   threads: 1
///
/// Matched beds: the columns share the base's box, layers, target packing and seed list;
/// what a column's `set` changes is the whole difference (the report lists each bed's reached
/// packing and grain count). Runs on the sweep's farm, resumable. Writes verdict.csv,
/// differences.csv, verdict.json, verdict.md and verdict.png.
#include <string>
#include <vector>

#include "studies/stats/realisations.hpp"
#include "studies/sweep/sweep.hpp"

namespace interlock::studies {

struct VerdictColumn {
  std::string name;
  YAML::Node set;
  int realisations = 0;  ///< 0: the config's
  /// Non-empty: the realisations are lanes of one bed (the base's seed), the wheel's mid-plane at
  /// these y [m] (rig.lane_y_m), instead of beds of new seeds.
  std::vector<double> lanes_y_m;
  std::vector<double> slips;  ///< empty: the config's (a costly column may run fewer)
};

struct VerdictConfig {
  std::string source;
  BaseConfig base;
  std::vector<double> slips{0, 0.1, 0.3, 0.5, 0.7, 0.9};
  int realisations = 2;
  std::vector<VerdictColumn> columns;
  std::vector<std::pair<std::string, std::string>> compare;
  double low_slip_max = 0.3, level = 0.95;
  std::string out_dir = "out/verdict";
  int jobs = 1, threads = 0;
  bool report_only = false;  ///< run nothing: analyse the cases finished so far
};

VerdictConfig loadVerdictConfig(const std::string& path);

struct ColumnPoint {
  double slip = 0;
  stats::Estimate dp, sinkage, torque;
  bool steady = true;  ///< every realisation steady
};
struct ColumnResult {
  std::string name;
  std::vector<ColumnPoint> points;  ///< slips with at least one finished realisation
  int realisations = 0;             ///< planned
  double bed_packing = 0;           ///< mean over its beds (as each bed's report measured it)
  int grains = 0;                   ///< of its first bed
  double bed_core_s = 0, case_core_s = 0;  ///< wall x threads, summed
  double us_per_grain_step = 0;            ///< cases' core time per grain-step [us]
  /// Costs are CPU seconds (else wall x threads: an upper bound when processes shared the cores).
  bool cost_measured = true;
};
struct PairPoint {
  double slip = 0;
  stats::Difference dp, sinkage;
  /// The DP p-value Holm-adjusted over the pair's slips <= low_slip_max (the family the sentence
  /// speaks of); -1 above it.
  double dp_p_holm = -1;
  /// Both columns' variances were measured between realisations (2 or more each). A column of
  /// one realisation has only its run's window SE, which misses the bed-to-bed scatter (one
  /// quick-scale tri-sphere run's DP scattered between beds by an sd of 2.5-13.6 N,
  /// docs/shape_question.md): its difference is reported, never called resolved.
  bool between = true;
};
struct PairResult {
  std::string a, b;
  std::vector<PairPoint> points;  ///< slips both columns have
  std::string sentence;           ///< the low-slip verdict in words
};
struct VerdictResult {
  std::vector<ColumnResult> columns;
  std::vector<PairResult> pairs;
};

/// The column statistics and pair differences from finished runs: `variant_column[v]` names the
/// column of res[v]. Costs and packings are left for the caller to fill.
VerdictResult analyseVerdict(const VerdictConfig& c, const std::vector<std::string>& variant_column,
                             const std::vector<VariantResult>& res);
/// The plain sentence on a pair's differences at slips <= low_slip_max: a slip's DP difference
/// counts as resolved when its Holm-adjusted p (dp_p_holm) is below 1 - level, so that the chance
/// of the sentence naming any difference where there is none stays <= 1 - level however many
/// low slips it speaks of; the intervals it quotes are each slip's own. A slip where a column has
/// a single realisation (PairPoint::between false) is never counted as resolved, and the
/// sentence says so.
std::string verdictSentence(const PairResult& p, double low_slip_max, double level);

int runVerdict(VerdictConfig c, int jobs_override, int threads_override);

}  // namespace interlock::studies
