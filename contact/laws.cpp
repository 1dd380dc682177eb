// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/laws.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

namespace interlock::laws {

void Material::validate(const std::string& where) const {
  auto bad = [&](const std::string& f, const std::string& fix) {
    throw std::invalid_argument(where + ": material '" + name + "' field '" + f + "': " + fix);
  };
  if (!(E_Pa > 0)) bad("E_Pa", "Young's modulus must be positive (Pa)");
  if (!(nu > -1 && nu < 0.5)) bad("nu", "Poisson's ratio must be in (-1, 0.5)");
  if (!(density_kgm3 > 0)) bad("density_kgm3", "must be positive (kg/m^3)");
  if (!(restitution > 0 && restitution <= 1)) bad("restitution", "must be in (0, 1]");
  if (!(friction >= 0)) bad("friction", "must be >= 0");
  if (!(rolling_friction >= 0)) bad("rolling_friction", "must be >= 0");
  if (!(rolling_damping >= 0)) bad("rolling_damping", "must be >= 0");
  if (!(cohesion_Jm3 >= 0)) bad("cohesion_Jm3", "must be >= 0 (J/m^3)");
}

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

PairParams PairParams::mix(const Material& a, const Material& b) {
  PairParams p;
  p.E_star = 1.0 / ((1 - a.nu * a.nu) / a.E_Pa + (1 - b.nu * b.nu) / b.E_Pa);
  p.G_star = 1.0 / (2 * (2 - a.nu) * (1 + a.nu) / a.E_Pa + 2 * (2 - b.nu) * (1 + b.nu) / b.E_Pa);
  p.restitution = std::min(a.restitution, b.restitution);
  p.beta = hertzDampingRatio(p.restitution);
  p.mu = std::min(a.friction, b.friction);
  p.mu_r = std::min(a.rolling_friction, b.rolling_friction);
  p.eta_r = std::min(a.rolling_damping, b.rolling_damping);
  p.k_coh = std::sqrt(a.cohesion_Jm3 * b.cohesion_Jm3);
  return p;
}

NormalLinear::Params NormalLinear::Params::fromCollisionTime(double t_c, double e, double m) {
  // Damped oscillator: t_c = pi / sqrt(k/m - (c/2m)^2), e = exp(-c t_c / 2m).
  Params p;
  const double l = -std::log(e);
  p.k = m * (M_PI * M_PI + l * l) / (t_c * t_c);
  p.c = 2 * m * l / t_c;
  return p;
}

Vec3 TangentialMindlin::force(History& h, const Vec3& n, const Vec3& v_t, double dt, double S_t,
                              double c_t, double mu, double Fn) {
  const double len = h.xi.norm();
  Vec3 xi = h.xi - h.xi.dot(n) * n;
  const double l2 = xi.norm();
  if (l2 > 0) xi *= len / l2;
  xi += v_t * dt;
  Vec3 F = -S_t * xi - c_t * v_t;
  const double Fmax = mu * std::max(Fn, 0.0);
  const double Fm = F.norm();
  if (Fm > Fmax) {
    // Gross sliding: force on the Coulomb cone along the trial direction; the spring holds what
    // the cone allows, and damping does not act (no elastic recovery while slipping).
    F *= Fmax / Fm;
    xi = S_t > 0 ? Vec3(-F / S_t) : Vec3::Zero();
  }
  h.xi = xi;
  return F;
}

Vec3 RollingEPSD::torque(History& h, const Vec3& n, const Vec3& omega_rel, double dt, double S_n,
                         double R, double mu_r, double eta_r, double I_r, double Fn) {
  if (mu_r <= 0) return Vec3::Zero();
  const Vec3 w = omega_rel - omega_rel.dot(n) * n;  // rolling part (twisting excluded)
  const double k_r = 2.25 * S_n * mu_r * mu_r * R * R;
  const double Mmax = mu_r * R * std::max(Fn, 0.0);
  Vec3 M = h.M_spring - h.M_spring.dot(n) * n;
  M -= k_r * w * dt;
  bool limit = false;
  if (M.norm() > Mmax) {
    M *= Mmax / M.norm();
    limit = true;
  }
  h.M_spring = M;
  const double c_r = eta_r * 2.0 * std::sqrt(I_r * k_r);
  // Model C: the dashpot acts while the spring is elastic, not at full mobilisation.
  return limit ? M : Vec3(M - c_r * w);
}

double rayleighTime(double R, double rho, double G, double nu) {
  return M_PI * R * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

double hertzCollisionTime(double m, double R, double E, double v) {
  return 2.868 * std::pow(m * m / (R * E * E * v), 0.2);
}

}  // namespace interlock::laws
