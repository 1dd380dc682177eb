// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A quantity (DP, sinkage, torque) of one model at one slip from its realisations, and the
/// difference of two models with its confidence interval: what `interlock converge` and
/// `interlock verdict` report.
///
/// A realisation is one wheel run on its own bed (a new bed seed) or its own lane. Its mean over
/// the steady window carries two errors: the within-run error (the rig's autocorrelation-aware
/// SE, wheel/series_stats.hpp) and the realisation's own offset (which grains lie under this
/// track). Only the spread between realisations measures both, so:
///  - n >= 2 realisations: the variance of one run is their sample variance (n - 1 degrees of
///    freedom), floored at the mean within-run SE^2 (two runs that agree by chance do not make a
///    run more precise than its own window says); the mean's variance is that over n.
///  - n == 1: the within-run SE^2 with the run's own degrees of freedom (n_eff - 1). This misses
///    the bed-to-bed scatter and says so (`between` false): a single run's interval is too
///    narrow whenever realisations differ.
///  - `pooled`: realisation variances of several slips (or models) assumed equal are pooled,
///    sum of squares over sum of dof, which buys degrees of freedom when each has few runs.
/// A difference a - b has variance var_a/n_a + var_b/n_b and Welch–Satterthwaite degrees of
/// freedom; its interval is d +- t_{dof} SE, and its p-value is the two-sided t probability of
/// a difference at least that large if the models agreed. Coverage of these intervals on
/// synthetic realisations with a known difference: tests/unit/studies/test_realisations.cpp.
#include <string>
#include <vector>

namespace interlock::studies::stats {

struct Estimate {
  double mean = 0;
  double var_run = 0;   ///< variance of one realisation
  double dof = 0;       ///< degrees of freedom of var_run
  int n = 0;            ///< realisations
  bool between = false; ///< var_run measured between realisations (else within-run only)
  double varMean() const { return n > 0 ? var_run / n : 0; }
  double se() const;
};

/// Realisations' means x and their within-run SEs and degrees of freedom (n_eff - 1).
Estimate estimateOf(const std::vector<double>& x, const std::vector<double>& within_se,
                    const std::vector<double>& within_dof);

/// Sums of squares about each group's own mean, pooled: pass the groups' values.
struct Pool {
  double ss = 0, dof = 0, within_var = 0;
  int within_n = 0;
  void add(const std::vector<double>& x, const std::vector<double>& within_se);
};
/// As estimateOf, with var_run from the pool (floored at the pool's mean within-run SE^2) when
/// the pool has dof > 0.
Estimate estimateOf(const std::vector<double>& x, const Pool& pool, const std::vector<double>& within_se,
                    const std::vector<double>& within_dof);

struct Difference {
  double d = 0, se = 0, dof = 0;
  double lo = 0, hi = 0;  ///< the `level` interval
  double p = 1;           ///< two-sided p-value of d against 0
  double level = 0.95;
};
Difference differenceOf(const Estimate& a, const Estimate& b, double level = 0.95);

/// Holm's step-down adjustment of a family of m p-values (Holm 1979): sorted ascending, the k-th
/// (k = 1..m) becomes max over j <= k of min(1, (m - j + 1) p_(j)). Rejecting where the adjusted
/// p < alpha keeps the chance of any false rejection in the family <= alpha under any dependence
/// between the tests (the verdict's slips share beds). Returned in the input's order.
std::vector<double> holmAdjusted(const std::vector<double>& p);

}  // namespace interlock::studies::stats
