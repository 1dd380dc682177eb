// SPDX-License-Identifier: GPL-3.0-or-later
#include "studies/stats/realisations.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wheel/series_stats.hpp"

namespace interlock::studies::stats {

namespace {
// A run whose window holds fewer than 2 independent samples still gets 1 degree of freedom
// (its interval is then very wide, which is the truth about it).
constexpr double kMinDof = 1;

double meanOf(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}
double meanWithinVar(const std::vector<double>& se) {
  double s = 0;
  for (double v : se) s += v * v;
  return se.empty() ? 0 : s / static_cast<double>(se.size());
}
void check(const std::vector<double>& x, const std::vector<double>& se, const std::vector<double>& dof) {
  if (x.empty()) throw std::invalid_argument("stats::estimateOf: no realisations");
  if (se.size() != x.size() || dof.size() != x.size())
    throw std::invalid_argument("stats::estimateOf: one within-run SE and dof per realisation");
}
// A single run: its own window's variance and dof.
Estimate single(double x, double se, double dof) {
  Estimate e;
  e.mean = x, e.n = 1, e.var_run = se * se, e.dof = std::max(kMinDof, dof), e.between = false;
  return e;
}
}  // namespace

double Estimate::se() const { return std::sqrt(varMean()); }

void Pool::add(const std::vector<double>& x, const std::vector<double>& within_se) {
  if (x.size() >= 2) {
    const double m = meanOf(x);
    for (double v : x) ss += (v - m) * (v - m);
    dof += static_cast<double>(x.size()) - 1;
  }
  for (double s : within_se) within_var += s * s, ++within_n;
}

Estimate estimateOf(const std::vector<double>& x, const std::vector<double>& within_se,
                    const std::vector<double>& within_dof) {
  check(x, within_se, within_dof);
  if (x.size() == 1) return single(x[0], within_se[0], within_dof[0]);
  Pool p;
  p.add(x, within_se);
  return estimateOf(x, p, within_se, within_dof);
}

Estimate estimateOf(const std::vector<double>& x, const Pool& pool, const std::vector<double>& within_se,
                    const std::vector<double>& within_dof) {
  check(x, within_se, within_dof);
  if (!(pool.dof > 0)) {
    if (x.size() == 1) return single(x[0], within_se[0], within_dof[0]);
    throw std::invalid_argument("stats::estimateOf: several realisations but an empty pool");
  }
  Estimate e;
  e.mean = meanOf(x);
  e.n = static_cast<int>(x.size());
  const double floor = pool.within_n ? pool.within_var / pool.within_n : meanWithinVar(within_se);
  e.var_run = std::max(pool.ss / pool.dof, floor);
  e.dof = pool.dof;
  e.between = true;
  return e;
}

Difference differenceOf(const Estimate& a, const Estimate& b, double level) {
  if (!(level > 0 && level < 1)) throw std::invalid_argument("stats::differenceOf: level must be in (0, 1)");
  Difference r;
  r.level = level;
  r.d = a.mean - b.mean;
  const double va = a.varMean(), vb = b.varMean();
  r.se = std::sqrt(va + vb);
  // Welch–Satterthwaite: the dof of a sum of two scaled chi-square variances.
  const double den = (a.dof > 0 && va > 0 ? va * va / a.dof : 0) + (b.dof > 0 && vb > 0 ? vb * vb / b.dof : 0);
  r.dof = den > 0 ? (va + vb) * (va + vb) / den : std::numeric_limits<double>::infinity();
  r.dof = std::max(r.dof, kMinDof);
  if (!(r.se > 0)) {
    r.lo = r.hi = r.d;
    r.p = r.d == 0 ? 1 : 0;
    return r;
  }
  const double dof = std::min(r.dof, 1e6);  // the quantile's bisection needs a finite dof
  const double t = wheel::studentTQuantile(0.5 + 0.5 * level, dof);
  r.lo = r.d - t * r.se, r.hi = r.d + t * r.se;
  r.p = 2 * (1 - wheel::studentTCdf(std::abs(r.d) / r.se, dof));
  return r;
}

std::vector<double> holmAdjusted(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  for (std::size_t k = 0; k < m; ++k) order[k] = k;
  // Ties keep their input order (stable): the adjusted values do not depend on it.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adj(m);
  double run = 0;
  for (std::size_t k = 0; k < m; ++k) {
    run = std::max(run, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    adj[order[k]] = run;
  }
  return adj;
}

}  // namespace interlock::studies::stats
