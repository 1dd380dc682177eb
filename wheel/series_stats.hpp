// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Statistics of a correlated time series (the rig's DP, sinkage, torque and Fz samples).
///
/// The rig's samples are 5 ms averages of a wheel that bounces on the bed (period ~40–60 ms
/// under 110 N) and ploughs through grains of ~10 ms passage time, so neighbouring samples are
/// strongly correlated: the naive standard error sd / sqrt(n) — and batch means with batches
/// shorter than the correlation — are too small. Here every standard error is
///
///     SE(mean) = sqrt(gamma_0 tau / n),   tau = 1 + 2 sum_k rho_k   (samples),
///
/// with tau from Geyer's (1992) initial monotone sequence estimator: the sums
/// Gamma_m = gamma_2m + gamma_2m+1 of the sample autocovariances are added while positive and
/// made non-increasing (for a reversible stationary process they are positive and decreasing, so
/// the truncation is data-driven, no window to tune). tau is floored at 1 (an anti-correlated
/// series is not credited with more information than independent samples). A confidence
/// interval is mean +- t_{dof} SE with dof = n / tau - 1, which the coverage tests
/// (tests/unit/wheel/test_series_stats.cpp: AR(1) series and a sinusoid plus noise, where the
/// truth is known) check at ~95 %.
///
/// Trends are ordinary least-squares slopes whose standard error is inflated by the residuals'
/// tau the same way (var(slope) = s_r^2 tau_r / S_xx).
#include <vector>

namespace interlock::wheel {

struct SeriesStats {
  double mean = 0;
  double sd = 0;       ///< sample standard deviation (n - 1)
  double tau = 1;      ///< integrated autocorrelation time in samples (>= 1)
  double n_eff = 0;    ///< n / tau: independent samples' worth
  double se = 0;       ///< standard error of the mean
  int n = 0;
};

/// Geyer's initial monotone sequence estimate of the integrated autocorrelation time (samples,
/// >= 1); 1 for n < 4 or a constant series.
double integratedAutocorrTime(const std::vector<double>& y);

/// Mean, sd, tau and the standard error of the mean.
SeriesStats seriesStats(const std::vector<double>& y);

/// The dominant oscillation period of a series in samples, from its autocorrelation: the first
/// first local maximum after the first negative lag (up to n / 2) that is above `min_rho` and
/// above 3 / sqrt(n) (white noise reaches it < 1 % of the time); 0 when the series shows no such
/// oscillation.
double dominantPeriod(const std::vector<double>& y, double min_rho = 0.2);

/// Ordinary least-squares slope dy/dx with an autocorrelation-aware standard error.
struct SeriesTrend {
  double slope = 0, se = 0, t = 0;  ///< t = slope / se (0 when undetermined)
};
SeriesTrend seriesTrend(const std::vector<double>& x, const std::vector<double>& y);

/// Cumulative distribution of Student's t (dof > 0, may be fractional).
double studentTCdf(double t, double dof);
/// Quantile of Student's t distribution (p in (0, 1), dof > 0; dof may be fractional).
double studentTQuantile(double p, double dof);

}  // namespace interlock::wheel
