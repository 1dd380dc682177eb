// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/interaction/hertz_mindlin.hpp"

#include <algorithm>
#include <map>
#include <mutex>

namespace interlock::laws {

double dampingRatio(double e) {
  if (e >= 1) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + M_PI * M_PI);
}

double hertzRestitution(double beta) {
  // m y'' = -max(0, y^1.5 + g y^0.25 y'), m = 1, y(0) = 0, y'(0) = 1 (approach taken positive):
  // the Hertz law F = K delta^1.5 with S_n = 1.5 K delta^0.5 in units where K = m = v0 = 1.
  const double g = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(1.5);
  auto acc = [&](double y, double v) {
    if (y <= 0) return 0.0;
    return -std::max(0.0, std::pow(y, 1.5) + g * std::pow(y, 0.25) * v);
  };
  // RK4; the contact lasts ~3.2 time units at most for beta = 0.
  const double h = 5e-4;
  double y = 0, v = 1;
  for (int k = 0; k < 200000; ++k) {
    const double k1y = v, k1v = acc(y, v);
    const double k2y = v + 0.5 * h * k1v, k2v = acc(y + 0.5 * h * k1y, v + 0.5 * h * k1v);
    const double k3y = v + 0.5 * h * k2v, k3v = acc(y + 0.5 * h * k2y, v + 0.5 * h * k2v);
    const double k4y = v + h * k3v, k4v = acc(y + h * k3y, v + h * k3v);
    y += h / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (y <= 0) return -v;
  }
  return 0.0;  // still in contact after 20 time units: over-damped, no rebound
}

double hertzDampingRatio(double e) {
  if (e >= 1) return 0.0;
  static std::mutex mu;
  static std::map<double, double> cache;
  {
    std::lock_guard<std::mutex> lock(mu);
    auto it = cache.find(e);
    if (it != cache.end()) return it->second;
  }
  // e(beta) decreases monotonically from 1 at beta = 0.
  double lo = -20.0, hi = 0.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (hertzRestitution(mid) > e ? hi : lo) = mid;
  }
  const double beta = 0.5 * (lo + hi);
  std::lock_guard<std::mutex> lock(mu);
  cache[e] = beta;
  return beta;
}

double rayleighTime(double R, double rho, double G, double nu) {
  return M_PI * R * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

double hertzCollisionTime(double m, double R, double E, double v) {
  return 2.868 * std::pow(m * m / (R * E * E * v), 0.2);
}

}  // namespace interlock::laws
