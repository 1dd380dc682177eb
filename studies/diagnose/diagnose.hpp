// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// `interlock diagnose MEASURED.csv --baseline CONFIG.yaml [--plan DIAG.yaml]`: what the baseline
/// simulation gets wrong against measured wheel data, which model extension explains it, and the
/// gain, measured.
///
///  1. The baseline (a wheel config) is run at the measured slips and load, as `replicates`
///     realisations (bed seeds seed, seed+1, ..., or wheel start positions): their mean is the
///     baseline prediction and their scatter the simulation's own noise (pooled over slips; per
///     slip, floored at a quarter of the pooled, with 3 or more realisations). Residuals per
///     slip and per mobility regime: low (i < 0.3, peak soil strength), intermediate
///     (0.3 <= i <= 0.6, residual strength), high (i > 0.6, residual strength and sinkage).
///  2. Evidence: is the misfit systematic or within noise (chi2 and its p-value, with
///     sigma^2 = (measured spread / sqrt(runs))^2 + realisation variance / realisations; `runs`
///     from the data's `# runs:` line, default 1), where it is (the regime
///     with the largest share of chi2, the sign of the DP and sinkage residuals there), the sinkage
///     pattern (the slope of sinkage with slip, simulated against measured), and the triaxial curve
///     of the baseline material (strain at peak, peak against residual friction angle).
///  3. Candidate extensions, each a list of config overrides ("levels") over the baseline:
///     polyhedral-grains, size-distribution, rolling-resistance, cohesion, refit (friction and/or
///     packing). Defaults are derived from the baseline (size-distribution: uniform, d_max/d_min
///     2, in fewer layers if a layer would be under two of its largest grains); a plan file may
///     replace them. A candidate's level is chosen on the fit slips; it is then scored on the
///     held-back slips as well as the fitted ones. They run after the baseline, and only if it
///     does not fit within noise (unless candidates_if_fits).
///  4. The cause. Every model (baseline and each candidate level) is scored with its own
///     realisations: chi2 = sum over slips of r' S^-1 r over the quantities the data have (DP,
///     sinkage, torque), S = the measured mean's uncertainty^2 + the model's realisation
///     covariance (its runs' pooled scatter and correlations over the runs averaged; one run
///     borrows the baseline's per-run covariance). The baseline fits within noise when the
///     parametric-bootstrap p-value (estimated variances redrawn with their degrees of freedom)
///     is > p_value: verdict "no systematic discrepancy", with the smallest uniform effect the data
///     could have shown. Otherwise AIC gain = (chi2 + ln det S)_baseline - (chi2 + ln det S +
///     2 x fitted parameters)_candidate, and a candidate is warranted when: AIC gain >=
///     min_aic_gain, above the 95 % point of the best AIC gain that the same candidates reach
///     with no effect (the selection null: each an inert copy of the baseline with its own
///     noise, best level chosen as the real ones are), a gain above twice its bootstrap sd, the
///     held-back slips predicted no worse than by the baseline, and a smaller misfit in the regime
///     where the baseline's was largest. The cause is the warranted one with the largest AIC gain;
///     "ambiguous" names two when the runner-up is within twice the sd of their difference, with
///     the measurement that would separate them; "insufficient evidence" when a candidate gains
///     >= min_aic_gain but is not warranted; "unexplained" when none gains. Bootstraps are seeded
///     (`seed`).
///  5. diagnosis.json, diagnosis.md with diagnosis.png (and triaxial.png when run).
///
/// Plan file (all keys optional; paths relative to it):
///
///   fit_slips: [0, 0.1, 0.3, 0.5]   # default: measured slips <= 0.5 (all but the largest if none is above)
///   replicates: 2                   # baseline realisations (1: no scatter estimate; SE only)
///   replicate_by: bed-seed          # or start-x: the same bed, the wheel started k grain sizes
///                                   # further on (no new bed; misses bed-to-bed scatter)
///   candidate_replicates: 2         # realisations of each candidate level, made the same way
///                                   # (default: replicates); their mean is scored with their own
///                                   # scatter (one realisation borrows the baseline's)
///   candidates:                     # replaces the defaults
///     - name: rolling-resistance
///       levels: [{grain_contact: {rolling_friction: 0.1}}, {grain_contact: {rolling_friction: 0.3}}]
///       parameters: 1               # fitted parameters (default: 1 if several levels, else 0)
///   include_unsteady: false         # true: also score slips where the baseline is not steady
///   candidates_if_fits: false       # true: run the candidates even when the baseline fits within
///                                   # noise (by default they are then not run: none is warranted)
///   triaxial: {grains: 300, max_strain: 0.2, confining_kPa: 10}   # or false
///   p_value: 0.05
///   min_aic_gain: 4
///   seed: 1597845525                # of every bootstrap (default 0x5eed2015; --seed overrides)
///   runs_dir: runs                  # case folders (default <out>/runs); share it between diagnoses
///                                   # of the same baseline and candidates to reuse their runs
///   output: {dir: ../../out/diagnose}
///   jobs: 2
///   threads: 1
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "studies/sweep/sweep.hpp"

namespace interlock::studies {

struct DiagnoseCandidate {
  std::string name;
  std::vector<YAML::Node> levels;  ///< each a `set` merged over the baseline
  int parameters = 0;              ///< fitted parameters (AIC penalty 2 each)
  /// When every level sets one grain_contact parameter (rolling_friction, cohesion_Jm3 or
  /// friction): its value per level and the baseline's, so the magnitude is fitted continuously.
  std::string magnitude_name;
  std::vector<double> magnitudes;
  double base_magnitude = std::numeric_limits<double>::quiet_NaN();
};

struct DiagnoseConfig {
  std::string measured_path, baseline_path, plan_path;
  std::string out_dir = "out/diagnose", runs_dir;  ///< runs_dir empty: <out_dir>/runs
  std::vector<double> fit_slips;                   ///< empty: the default rule
  int replicates = 2;
  bool replicate_by_start_x = false;  ///< else by bed seed
  int candidate_replicates = 0;       ///< realisations of each candidate level (0: as many as the baseline's)
  bool candidates_given = false;
  std::vector<DiagnoseCandidate> candidates;
  /// The baseline runs first; when it fits within noise the verdict is "none" whatever the
  /// candidates would give, so they are run only if this is set (to see their gains anyway).
  bool candidates_if_fits = false;
  bool include_unsteady = false;  ///< score slips where the baseline is not steady (left out by default)
  bool triaxial = true;
  int triaxial_grains = 300;
  double triaxial_max_strain = 0.2, triaxial_confining_Pa = 10e3;
  double p_value = 0.05, min_aic_gain = 4;
  std::uint64_t seed = 0x5eed2015;  ///< of every bootstrap (the same seed gives the same report)
  int jobs = 1, threads = 0;
};

/// Reads the plan file (empty path: all defaults) for `measured` and `baseline`; validates both.
DiagnoseConfig loadDiagnoseConfig(const std::string& measured, const std::string& baseline, const std::string& plan);

/// The default candidates for a baseline wheel config (see the file comment).
std::vector<DiagnoseCandidate> defaultCandidates(const WheelRunConfig& baseline);

/// A model's prediction per slip with its variance (realisation noise of this prediction).
struct Prediction {
  std::vector<double> slip, dp_N, sink_m, var_dp, var_sink;  ///< var_*: of the mean [N^2, m^2]
  std::vector<char> steady;
  /// Optional (empty: zero): torque [N m] and its variance; covariances of the mean between the
  /// quantities (from the realisations' joint scatter; the data's uncertainties are independent).
  std::vector<double> tq_Nm, var_tq, cov_dp_sink, cov_dp_tq, cov_sink_tq;
  std::vector<double> run_var_dp, run_var_sink, run_var_tq;  ///< variance of one realisation (var_* x runs)
  std::vector<int> runs;                                     ///< realisations behind each mean
  /// Degrees of freedom of the realisation variance (0: not estimated from realisations: one run's
  /// within-run SE, or borrowed). The p-value redraws the variance with these.
  int dof = 0;
};
/// A model's prediction from the realisations `vars` of `res` at `slips`: per slip the mean of
/// the runs, and as its variance the model's own per-run variance (pooled between its
/// realisations; per slip with 3 or more; never below the mean within-run SE^2) over the number
/// of runs. With one realisation there is no own scatter: it takes `borrow`'s per-run variance
/// (the baseline's) when given.
Prediction realisationPrediction(const std::vector<VariantResult>& res, const std::vector<int>& vars,
                                 const std::vector<double>& slips, double omega, const Prediction* borrow);
/// Mobility regime of a slip: "low" (< 0.3), "intermediate" (0.3..0.6), "high" (> 0.6).
std::string regimeOf(double slip);
/// Chi-square survival function P(X >= x) for k degrees of freedom.
double chi2Survival(double x, int k);

/// Misfit of a prediction against the data on the slips in `slips` (empty: all it has).
/// chi2 = sum over slips of r' S^-1 r, r the residuals of the quantities the data have (DP,
/// sinkage, torque), S = diag(measured mean's uncertainty^2) + the prediction's covariance (its
/// realisation noise, DP-sinkage-torque correlations included).
struct Score {
  double chi2 = 0;
  double logdet = 0;  ///< sum of ln det S: with chi2, -2 ln L up to a constant (AIC compares these)
  int n = 0;  ///< residuals (per slip, one for each quantity the data have)
  double rmse_dp_N = 0, rmse_sinkage_m = 0, rmse_torque_Nm = 0;
  double mean_dp_resid_N = 0, mean_sink_resid_m = 0, mean_torque_resid_Nm = 0;  ///< simulated minus measured
};
Score scoreOf(const Prediction& p, const MeasuredData& m, const std::vector<double>& slips);

/// RMSE and chi2 of one model against the data over a set of slips.
struct ModelFit {
  double rmse_dp_N = 0, rmse_sinkage_m = 0, chi2 = 0;
};
/// Metrics of a baseline / candidate pair against the data, each model's residuals weighted by
/// its own S (the data's uncertainty plus that model's realisation noise). One struct holds the
/// observed values, another the parametric-bootstrap standard deviations of the same fields.
struct PairMetrics {
  ModelFit baseline, candidate;  ///< over every scored slip
  double gain = 0;               ///< 1 - sqrt(chi2_candidate / chi2_baseline): share of the normalised misfit removed
  double gain_dp_N = 0;          ///< RMSE DP baseline - candidate [N]
  double gain_sinkage_m = 0;     ///< RMSE sinkage baseline - candidate [m]
  struct Regime {
    ModelFit baseline, candidate;
  } regime[3];  ///< per mobility regime: low, intermediate, high (zero where it has no slip)

  /// Calls f(field of m0, field of m1, ...) for every value, the same fields of each in turn (the
  /// bootstrap's sums and the standard deviations go through this, so no field can be missed).
  template <class F, class... M>
  static void forEach(F&& f, M&... m) {
    auto fit = [&](auto pick) {
      f(pick(m).rmse_dp_N...), f(pick(m).rmse_sinkage_m...), f(pick(m).chi2...);
    };
    fit([](auto& x) -> auto& { return x.baseline; });
    fit([](auto& x) -> auto& { return x.candidate; });
    f(m.gain...), f(m.gain_dp_N...), f(m.gain_sinkage_m...);
    for (int r = 0; r < 3; ++r) {
      fit([r](auto& x) -> auto& { return x.regime[r].baseline; });
      fit([r](auto& x) -> auto& { return x.regime[r].candidate; });
    }
  }
};

/// A candidate's predictions, one per level (complete: every measured slip finished).
struct CandidateInput {
  std::string name;
  int parameters = 0;
  std::vector<Prediction> levels;
  /// Optional: the value of the one parameter each level sets (same order as levels), and the
  /// baseline's value of it (NaN: unknown). Given, the magnitude is fitted continuously: the
  /// prediction interpolated piecewise-linearly between baseline and levels, minimised on the
  /// fit slips, reported with its interval, instead of picking a rung of the ladder.
  std::vector<double> magnitudes;
  double base_magnitude = std::numeric_limits<double>::quiet_NaN();
  std::string magnitude_name;
  std::vector<char> complete;
  std::string incomplete_note;  ///< appended to "its runs did not finish"
  std::string not_run;          ///< non-empty: the candidate was deliberately not run, and why
};
/// A continuous fit of one parameter: minimum of chi2 + ln det S on the fit slips over the range the
/// nodes span (piecewise-linear interpolation of every per-slip mean and variance between nodes);
/// interval where it is within 1 of the minimum (68 %); at_edge: the interval reaches the range's end.
struct MagnitudeFit {
  bool ok = false, at_edge = false;
  double value = 0, lo = 0, hi = 0;
  Prediction pred;
};
MagnitudeFit fitMagnitude(const std::vector<std::pair<double, const Prediction*>>& nodes, const MeasuredData& m,
                          const std::vector<double>& fit);
struct CandidateScore {
  MagnitudeFit magnitude;  ///< when the candidate has magnitudes (else not ok)
  int best_level = -1;
  std::vector<double> chi2_fit_levels;
  Prediction pred;
  Score fit, held, all;
  double aic_gain = 0;
  bool complete = false, warranted = false, where_ok = false;
  bool beats_null = false;  ///< AIC gain above the 95 % point of the best-of-k gain with no effect
  std::string why;
  PairMetrics metric, metric_sd;  ///< against the baseline: observed, and bootstrap sd
};
struct Decision {
  Score b_all, b_fit, b_held;
  double p_base = 1;                 ///< parametric bootstrap, estimated variances redrawn
  double p_chi2 = 1;                 ///< the chi-square tail (every variance taken as known)
  bool fits = false;                 ///< the baseline fits within noise
  double regime_chi2[3] = {0, 0, 0};
  std::vector<double> regime_slips[3];
  int worst = -1;                    ///< the regime with the largest share of the baseline's chi2
  PairMetrics base_metric, base_sd;  ///< the baseline against itself (its sd: the noise floor)
  std::vector<CandidateScore> scores;
  int cause = -1;                    ///< index into the candidates, or -1 (none)
  /// The best AIC gain the candidates reach on these data if none has an effect (bootstrap).
  double null_gain_mean = 0, null_gain_sd = 0, null_gain_q95 = -std::numeric_limits<double>::infinity();
  int runner_up = -1;                ///< the next warranted candidate, when there is one
  bool ambiguous = false;            ///< cause and runner-up within twice the sd of their difference
  double gain_difference = 0, gain_difference_sd = 0;
  std::string separate;              ///< what measurement would separate cause and runner-up
  double detectable[3] = {0, 0, 0};  ///< smallest uniform DP [N], sinkage [m], torque [N m] shift detectable
  std::string verdict;
};
/// Chi-square quantile: the x with P(X >= x) = p_upper for k degrees of freedom.
double chi2Quantile(double p_upper, int k);
/// The decision of step 4 from the predictions (pure; tested directly).
Decision decide(const MeasuredData& meas, const Prediction& base, bool base_complete, const std::vector<double>& slips,
                const std::vector<double>& fit, const std::vector<double>& held, const std::vector<CandidateInput>& cands,
                double p_value, double min_aic_gain, std::uint64_t seed = 0x5eed2015);

/// The whole command; returns 0, 6 when some case failed (the diagnosis uses what finished).
int runDiagnose(DiagnoseConfig c, int jobs_override, int threads_override);

}  // namespace interlock::studies
