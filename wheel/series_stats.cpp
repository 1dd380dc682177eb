// SPDX-License-Identifier: GPL-3.0-or-later
#include "wheel/series_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace interlock::wheel {

namespace {

double meanOf(const std::vector<double>& y) {
  double s = 0;
  for (double v : y) s += v;
  return y.empty() ? 0 : s / static_cast<double>(y.size());
}

/// Biased (1/n) sample autocovariances gamma_0 .. gamma_maxlag of y about its mean: the estimator
/// whose sequence is positive semi-definite, which Geyer's bound and the period search assume.
std::vector<double> autocov(const std::vector<double>& y, int maxlag) {
  const int n = static_cast<int>(y.size());
  const double m = meanOf(y);
  std::vector<double> d(n);
  for (int i = 0; i < n; ++i) d[i] = y[i] - m;
  std::vector<double> g(maxlag + 1, 0.0);
  for (int k = 0; k <= maxlag; ++k) {
    double s = 0;
    for (int i = 0; i + k < n; ++i) s += d[i] * d[i + k];
    g[k] = s / n;
  }
  return g;
}

/// Regularised incomplete beta I_x(a, b) by its continued fraction (modified Lentz), using the
/// symmetry relation where the fraction converges slowly.
double betaI(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double lbeta = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  const double front = std::exp(lbeta + a * std::log(x) + b * std::log1p(-x));
  auto cf = [](double a, double b, double x) {
    const double tiny = 1e-300;
    double c = 1, d = 1 - (a + b) * x / (a + 1);
    if (std::abs(d) < tiny) d = tiny;
    d = 1 / d;
    double h = d;
    for (int m = 1; m < 500; ++m) {
      const double m2 = 2.0 * m;
      double num = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
      d = 1 + num * d, c = 1 + num / c;
      if (std::abs(d) < tiny) d = tiny;
      if (std::abs(c) < tiny) c = tiny;
      d = 1 / d, h *= d * c;
      num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
      d = 1 + num * d, c = 1 + num / c;
      if (std::abs(d) < tiny) d = tiny;
      if (std::abs(c) < tiny) c = tiny;
      d = 1 / d;
      const double del = d * c;
      h *= del;
      if (std::abs(del - 1) < 1e-14) break;
    }
    return h;
  };
  if (x < (a + 1) / (a + b + 2)) return front * cf(a, b, x) / a;
  return 1 - front * cf(b, a, 1 - x) / b;
}

}  // namespace

double studentTCdf(double t, double dof) {
  const double x = dof / (dof + t * t);
  const double tail = 0.5 * betaI(0.5 * dof, 0.5, x);
  return t >= 0 ? 1 - tail : tail;
}

double integratedAutocorrTime(const std::vector<double>& y) {
  const int n = static_cast<int>(y.size());
  if (n < 4) return 1;
  const double m = meanOf(y);
  std::vector<double> d(n);
  for (int i = 0; i < n; ++i) d[i] = y[i] - m;
  // Autocovariances on demand: the sequence usually ends after a few tau, so a long series costs
  // O(n tau), not O(n^2). Lags stop at n/2: beyond that too few products enter an estimate.
  auto gamma = [&](int k) {
    double s = 0;
    for (int i = 0; i + k < n; ++i) s += d[i] * d[i + k];
    return s / n;
  };
  const double g0 = gamma(0);
  if (!(g0 > 0)) return 1;
  double sum = 0, prev = std::numeric_limits<double>::infinity();
  for (int k = 0; 2 * k + 1 <= n / 2; ++k) {
    double G = (k == 0 ? g0 : gamma(2 * k)) + gamma(2 * k + 1);
    if (!(G > 0)) break;    // the initial positive sequence ends
    G = std::min(G, prev);  // ... made monotone
    sum += G, prev = G;
  }
  return std::max(1.0, (-g0 + 2 * sum) / g0);
}

SeriesStats seriesStats(const std::vector<double>& y) {
  SeriesStats s;
  s.n = static_cast<int>(y.size());
  if (s.n == 0) return s;
  s.mean = meanOf(y);
  double ss = 0;
  for (double v : y) ss += (v - s.mean) * (v - s.mean);
  s.sd = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0;
  s.tau = integratedAutocorrTime(y);
  s.n_eff = s.n / s.tau;
  s.se = s.n > 1 ? s.sd * std::sqrt(s.tau / s.n) : 0;
  return s;
}

double dominantPeriod(const std::vector<double>& y, double min_rho) {
  const int n = static_cast<int>(y.size());
  if (n < 8) return 0;
  const std::vector<double> g = autocov(y, n / 2);
  if (!(g[0] > 0)) return 0;
  int k0 = -1;
  for (int k = 1; k < static_cast<int>(g.size()); ++k)
    if (g[k] < 0) {
      k0 = k;
      break;
    }
  if (k0 < 0) return 0;
  // The first local maximum that is significant as well as large (white noise's autocorrelations
  // scatter by ~1/sqrt(n); 3/sqrt(n) keeps false periods in white noise below 1 %). Not the largest one:
  // the peak at twice the period is damped only by (n - 2P)/(n - P) and noise can lift it above.
  const double thresh = std::max(min_rho, 3.0 / std::sqrt(static_cast<double>(n))) * g[0];
  int best = -1;
  for (int k = k0 + 1; k + 1 < static_cast<int>(g.size()); ++k)
    if (g[k] >= g[k - 1] && g[k] >= g[k + 1] && g[k] > thresh) {
      best = k;
      break;
    }
  if (best < 0) return 0;
  // Parabolic refinement of the peak: the period need not be a whole number of samples.
  const double a = g[best - 1], b = g[best], c = g[best + 1], den = a - 2 * b + c;
  const double off = den < 0 ? std::clamp(0.5 * (a - c) / den, -0.5, 0.5) : 0.0;
  return best + off;
}

SeriesTrend seriesTrend(const std::vector<double>& x, const std::vector<double>& y) {
  SeriesTrend t;
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 3) return t;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (!(sxx > 0)) return t;
  t.slope = sxy / sxx;
  std::vector<double> r(n);
  double ss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = y[i] - my - t.slope * (x[i] - mx);
    ss += r[i] * r[i];
  }
  const double s2 = ss / static_cast<double>(n - 2);
  t.se = std::sqrt(s2 * integratedAutocorrTime(r) / sxx);
  t.t = t.se > 0 ? t.slope / t.se : (t.slope != 0 ? std::numeric_limits<double>::infinity() : 0);
  return t;
}

double studentTQuantile(double p, double dof) {
  if (!(p > 0 && p < 1) || !(dof > 0)) throw std::invalid_argument("studentTQuantile: needs p in (0, 1) and dof > 0");
  if (p == 0.5) return 0;
  // Bisection on the CDF (monotone): 200 halvings of a bracket that certainly holds the answer.
  double lo = -1, hi = 1;
  while (studentTCdf(lo, dof) > p) lo *= 2;
  while (studentTCdf(hi, dof) < p) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * std::max(1.0, std::abs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (studentTCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace interlock::wheel
