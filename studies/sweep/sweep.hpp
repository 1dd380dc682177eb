// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// `interlock sweep SWEEP.yaml`: many wheel cases (variants x slips x omegas) run in parallel on
/// one machine (--jobs) or as an MPI task farm (mpirun -n K), resumable, merged into one table,
/// one plot and a Markdown report. Sweep config:
///
///   base: wheel_quick.yaml          # a wheel config (interlock wheel), or  preset: quick
///   slips: [0, 0.3, 0.7]            # optional: replaces the base's rig.slips
///   omegas_rad_s: [2]               # optional
///   measured: data.csv              # optional: measured data (studies/io/measured.hpp) to compare with
///   variants:                       # optional (default: the base alone, named 'base')
///     - name: sphere                # a folder name: letters, digits, '.', '_', '-', '+'
///       set: {bed: {grain: {shape: sphere}}}   # merged over the base config (maps merge, the rest replaces)
///   output: {dir: ../../out/sweep}
///   jobs: 2                         # cases at once on this machine (ignored under MPI: one per rank)
///   threads: 1                      # OpenMP threads per case
///
/// Variants with the same bed spec share one bed (prepared once, as a task, in <dir>/beds/; the
/// bed tasks come first, a case waits only for its own bed).
/// Finished cases (summary.json) are kept and skipped; a case interrupted after a checkpoint
/// resumes from it. Paths in the sweep file are relative to it; paths inside `set` relative to
/// the base config.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "studies/config/wheel_config.hpp"
#include "studies/config/yaml_check.hpp"
#include "studies/sweep/farm.hpp"
#include "studies/io/measured.hpp"
#include "studies/run/wheel_study.hpp"

namespace interlock::studies {

struct SweepVariant {
  std::string name;
  WheelRunConfig cfg;   ///< the base with the variant's overrides; cfg.bed_file set once planned
  std::string bed_dir;  ///< where its bed is prepared (empty: the config names a bed file)
  /// The merged config that defines its cases' results (without output, threads and the slip and
  /// omega lists, since a case folder is one slip and omega), as YAML: kept as
  /// <out>/<name>/variant.yaml, so finished cases are reused only for the config that made them.
  std::string config_yaml;
};

struct SweepPlan {
  std::string source;   ///< the sweep file (or what built the plan)
  std::string out_dir = "out/sweep";
  std::vector<SweepVariant> variants;
  std::string measured_path;
  int jobs = 1;
  int threads = 0;      ///< > 0: threads per case for every variant
  bool report_only = false;  ///< run nothing: merge the finished cases into the outputs
};

/// One variant's finished cases (first omega's row per slip for tables; all in `cases`).
struct VariantResult {
  std::string name;
  std::vector<CaseResult> cases;
  bool complete = true;  ///< every case finished
};

/// The variant's case at this slip for its first omega (the tables' row), or null.
const CaseResult* caseAt(const VariantResult& v, double slip);

/// Residuals against measured data at the slips both have (first omega).
struct Misfit {
  struct Point {
    double slip, dp_sim_N, dp_meas_N, dp_sigma_N, sink_sim_m, sink_meas_m, sink_sigma_m;
    bool steady;
  };
  std::vector<Point> points;
  double rmse_dp_N = 0, rmse_sinkage_m = 0;
  double chi2 = 0;  ///< sum of squared residuals over (measured spread^2 + simulation SE^2), DP and sinkage
  int n = 0;        ///< residuals in chi2 (per slip: one for each of DP and sinkage the data have)
};
/// `slips` empty: every slip both have.
Misfit misfitOf(const VariantResult& v, const MeasuredData& m, const std::vector<double>& slips = {});

SweepPlan loadSweepConfig(const std::string& path);

/// The keys every farm-run config shares: output.dir (relative to `path`), jobs, threads.
void readFarmKeys(const yamlcheck::Reader& r, const std::string& path, std::string& out_dir, int& jobs, int& threads);

/// A sweep-like config's base wheel config (`base: FILE` or `preset: NAME`) as a YAML node.
struct BaseConfig {
  YAML::Node node;
  std::string path;  ///< resolves relative paths inside the base (the config itself for a preset)
  std::string text;  ///< names the base in messages
};
BaseConfig readBase(const yamlcheck::Reader& r, const std::string& path);
/// The base with `set` merged over it (maps merge key by key, the rest replaces), validated as a
/// wheel config; errors name `path`, the variant and the field.
SweepVariant makeVariant(const std::string& path, const BaseConfig& base, const std::string& name, const YAML::Node& set);
/// Assigns beds (variants with equal bed specs share one under <out>/beds/).
void planBeds(SweepPlan& plan);
/// Runs beds then cases on the farm (nothing when plan.report_only). Every process gets every variant's results, read back from
/// the case folders (cases that failed are missing and the variant marked incomplete).
std::vector<VariantResult> runPlan(const SweepPlan& plan, Farm& farm);
/// Writes sweep.csv/json, per-variant tables, sweep.png and report.md (root only); prints the table.
void writeSweepOutputs(const SweepPlan& plan, const std::vector<VariantResult>& res, double wall_s,
                       const std::string& farm_text);
/// The whole command: 0, or 6 when some case failed (the rest are written).
int runSweep(SweepPlan plan, int jobs_override, int threads_override);

/// Seeded standard normal numbers (splitmix64 + Box-Muller): the same sequence on every platform,
/// which std::normal_distribution does not promise.
class SeededGauss {
 public:
  explicit SeededGauss(std::uint64_t seed) : x_(seed) {}
  double uniform();     ///< in (0, 1)
  double operator()();  ///< N(0, 1)
 private:
  std::uint64_t x_;
};

/// Synthetic "measured" data from finished sweep variants (first omega). The noise model, as a lab
/// repeats a test: each variant is one repeated run on its own fresh bed (a new bed seed: the
/// CLI refuses variants that share a bed unless told), measured with independent Gaussian noise
/// of the given standard deviations; a row is the runs' mean and its spread their sample
/// standard deviation (at least the noise's), and the data say `runs: N`. So a row's standard
/// error sd / sqrt(N) carries both the measurement noise and the run-to-run (bed-to-bed) scatter;
/// from one variant the spread is the noise alone and understates a real repeat's. Torque is
/// written (with its noise) when torque_sd_Nm > 0. `meta` must name wheel, soil and source (say
/// it is synthetic).
MeasuredData synthesize(const VariantResult& v, double dp_sd_N, double sinkage_sd_m, std::uint64_t seed,
                        std::map<std::string, std::string> meta, double torque_sd_Nm = 0);
MeasuredData synthesize(const std::vector<VariantResult>& runs, double dp_sd_N, double sinkage_sd_m, std::uint64_t seed,
                        std::map<std::string, std::string> meta, double torque_sd_Nm = 0);
/// The bed a sweep variant ran on (its config's `bed` node as flow YAML; empty when the sweep
/// folder has no variant.yaml for it): variants with the same text share a bed.
std::string variantBed(const std::string& dir, const std::string& variant);
/// A finished sweep's variant read back from <dir>/sweep.json and its case folders.
VariantResult readVariant(const std::string& sweep_dir, const std::string& variant);

}  // namespace interlock::studies
