// SPDX-License-Identifier: GPL-3.0-or-later
// Time-series statistics of the rig (wheel/series_stats.hpp): standard errors and trend tests
// that cover the truth on synthetic series whose answer is known, and the naive estimators that
// the same checks reject (so the checks can fail).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "wheel/series_stats.hpp"

using namespace interlock::wheel;

namespace {

/// AR(1) series x_t = phi x_{t-1} + e_t started from its stationary law, mean `mu`.
std::vector<double> ar1(std::mt19937_64& rng, int n, double phi, double mu = 0) {
  std::normal_distribution<double> N(0, 1);
  std::vector<double> y(n);
  double x = N(rng) / std::sqrt(1 - phi * phi);
  for (int i = 0; i < n; ++i) {
    y[i] = mu + x;
    x = phi * x + N(rng);
  }
  return y;
}

/// Fraction of `trials` series whose 95 % interval (mean +- t SE, dof n_eff - 1) holds `truth`.
template <class Make>
double coverage(Make make, double truth, int trials, bool naive = false) {
  int hit = 0;
  for (int k = 0; k < trials; ++k) {
    const std::vector<double> y = make(k);
    const SeriesStats s = seriesStats(y);
    double se = s.se, dof = std::max(1.0, s.n_eff - 1);
    if (naive) se = s.sd / std::sqrt(static_cast<double>(s.n)), dof = s.n - 1;
    hit += std::abs(s.mean - truth) <= studentTQuantile(0.975, dof) * se;
  }
  return static_cast<double>(hit) / trials;
}

}  // namespace

TEST(StudentT, QuantilesMatchTheClosedFormsAtOneAndTwoDegreesOfFreedom) {
  for (double p : {0.6, 0.9, 0.975, 0.995}) {
    // dof 1 is the Cauchy law, F^-1(p) = tan(pi (p - 1/2)); dof 2: (2p - 1) / sqrt(2 p (1 - p)).
    EXPECT_NEAR(studentTQuantile(p, 1), std::tan(M_PI * (p - 0.5)), 1e-8 * std::tan(M_PI * (p - 0.5)));
    EXPECT_NEAR(studentTQuantile(p, 2), (2 * p - 1) / std::sqrt(2 * p * (1 - p)), 1e-9);
    EXPECT_NEAR(studentTQuantile(1 - p, 2), -(2 * p - 1) / std::sqrt(2 * p * (1 - p)), 1e-9);
  }
  // Large dof tends to the normal quantile: Phi^-1(0.975) from erfc.
  const double z = studentTQuantile(0.975, 1e7);
  EXPECT_NEAR(0.5 * std::erfc(-z / std::sqrt(2.0)), 0.975, 1e-7);
}

TEST(SeriesStats, AutocorrelationTimeOfAr1IsOnePlusPhiOverOneMinusPhi) {
  std::mt19937_64 rng(7);
  for (double phi : {0.0, 0.5, 0.8}) {
    const double want = (1 + phi) / (1 - phi);
    const double got = integratedAutocorrTime(ar1(rng, 100000, phi));
    EXPECT_NEAR(got, want, 0.06 * want) << "phi " << phi;
  }
}

TEST(SeriesStats, StandardErrorCoversTheTrueMeanOfCorrelatedSeries) {
  // AR(1) series of 400 samples (tau = 1, 3, 9): mean +- t SE must hold the true mean ~95 % of
  // the time; sd / sqrt(n), which ignores the correlation, must not (for phi > 0).
  for (double phi : {0.0, 0.5, 0.8}) {
    std::mt19937_64 rng(11 + static_cast<int>(10 * phi));
    auto make = [&](int) { return ar1(rng, 400, phi, 3.0); };
    const double c = coverage(make, 3.0, 3000);
    std::printf("[coverage] AR(1) phi %.1f, n 400: %.3f\n", phi, c);  // docs/statistics.md quotes these
    EXPECT_GE(c, 0.925) << "phi " << phi;
    EXPECT_LE(c, 0.975) << "phi " << phi;
    if (phi >= 0.5) {
      std::mt19937_64 rng2(99);
      auto make2 = [&](int) { return ar1(rng2, 400, phi, 3.0); };
      const double cn = coverage(make2, 3.0, 3000, true);
      std::printf("[coverage] AR(1) phi %.1f, n 400, naive sd/sqrt(n): %.3f\n", phi, cn);
      EXPECT_LT(cn, 0.85) << "the naive SE should under-cover at phi " << phi;
    }
  }
}

TEST(SeriesStats, ShortWindowsOfTheRigsLengthStillCoverWithTheTInterval) {
  // The quick preset's window is ~45 samples of 5 ms; with tau ~3 that is ~15 independent
  // samples. Geyer's estimate is biased low at such n; the t interval with n_eff - 1 degrees of
  // freedom keeps the coverage near nominal (measured here, asserted to stay >= 90 %).
  std::mt19937_64 rng(5);
  auto make = [&](int) { return ar1(rng, 45, 0.5, -2.0); };
  const double c = coverage(make, -2.0, 4000);
  std::printf("[coverage] AR(1) phi 0.5, n 45: %.3f\n", c);
  EXPECT_GE(c, 0.90);
  EXPECT_LE(c, 0.98);
}

TEST(SeriesStats, BounceOfKnownPeriodIsFoundAndWholePeriodMeansCover) {
  // Fz-like series: a bounce of period 9.4 samples and amplitude 2 sd on white noise, random
  // phase. The period comes back from the autocorrelation; averaging a whole number of periods
  // (as the rig does) the interval covers the true mean ~95 % (or more: a sinusoid's residual
  // over whole periods is below the 1/n a correlated-noise estimate allows for).
  const double P = 9.4, A = 2.0, mu = 110;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 2 * M_PI);
  auto series = [&](int n) {
    const double ph = U(rng);
    std::vector<double> y(n);
    for (int i = 0; i < n; ++i) y[i] = mu + A * std::sin(2 * M_PI * i / P + ph) + N(rng);
    return y;
  };
  int found = 0;
  for (int k = 0; k < 200; ++k) found += std::abs(dominantPeriod(series(120)) - P) < 0.05 * P;
  EXPECT_GE(found, 190);
  auto whole = [&](int) {
    std::vector<double> y = series(120);
    const double p = dominantPeriod(y);
    if (p > 0) {
      const auto keep = static_cast<std::size_t>(std::lround(std::floor(y.size() / p) * p));
      y.erase(y.begin(), y.end() - keep);
    }
    return y;
  };
  const double c = coverage(whole, mu, 3000);
  std::printf("[coverage] sinusoid (P 9.4, A 2 sd) + noise, n 120, whole periods: %.3f; period found %d/200\n", c, found);
  EXPECT_GE(c, 0.93);
  // White noise alone shows no period.
  int none = 0;
  for (int k = 0; k < 200; ++k) {
    std::vector<double> y(120);
    for (double& v : y) v = N(rng);
    none += dominantPeriod(y) == 0;
  }
  EXPECT_GE(none, 190);
}

TEST(SeriesStats, TrendTestHoldsItsFalseAlarmRateOnCorrelatedNoise) {
  // No trend in AR(1) noise (phi 0.8): |t| > t_0.975 should happen ~5 % of the time with the
  // autocorrelation-aware slope error; the plain OLS error would flag far more.
  std::mt19937_64 rng(21);
  int alarms = 0, naive = 0;
  const int trials = 2000, n = 300;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = 0.005 * i;
  for (int k = 0; k < trials; ++k) {
    const auto y = ar1(rng, n, 0.8);
    const SeriesTrend t = seriesTrend(x, y);
    alarms += std::abs(t.t) > 1.96;
    // Plain OLS: the same slope over an SE that assumes independent residuals.
    double mx = 0, my = 0;
    for (int i = 0; i < n; ++i) mx += x[i], my += y[i];
    mx /= n, my /= n;
    double sxx = 0, ss = 0;
    for (int i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx);
    for (int i = 0; i < n; ++i) {
      const double r = y[i] - my - t.slope * (x[i] - mx);
      ss += r * r;
    }
    naive += std::abs(t.slope / std::sqrt(ss / (n - 2) / sxx)) > 1.96;
  }
  std::printf("[coverage] trend test on AR(1) 0.8, n 300: false alarms %.3f (plain OLS %.3f)\n",
              static_cast<double>(alarms) / trials, static_cast<double>(naive) / trials);
  EXPECT_LE(alarms, 0.09 * trials);
  EXPECT_GE(alarms, 0.02 * trials);
  EXPECT_GT(naive, 0.25 * trials);
  // A real trend of 4 sd over the window is found.
  std::mt19937_64 rng2(22);
  int found = 0;
  for (int k = 0; k < 200; ++k) {
    auto y = ar1(rng2, n, 0.8);
    for (int i = 0; i < n; ++i) y[i] += 4.0 * 1.667 * i / n;  // stationary sd of AR(1) 0.8: 1.667
    found += std::abs(seriesTrend(x, y).t) > 3;
  }
  EXPECT_GE(found, 180);
}
