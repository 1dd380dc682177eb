// SPDX-License-Identifier: GPL-3.0-or-later
#include "wheel/wong_reece.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace interlock::terra {

double SoilParams::pressureModulus(double b) const {
  if (form == Form::Bekker) return k_c / b + k_phi;
  const double bp = b_plate_m > 0 ? b_plate_m : b;
  return k_eq_Pa / std::pow(bp, n);
}

double velocityRatio(double i) {
  if (i >= 0) return 1.0 - i;
  if (i <= -1) return std::numeric_limits<double>::infinity();
  return 1.0 / (1.0 + i);
}

namespace {
struct Arc {
  double r, b, K, th1, th2, thm, vr, slip;
  bool linear;
};

Arc arcOf(const WheelParams& w, const SoilParams& s, double slip, double z) {
  Arc a;
  a.r = w.effectiveRadius();
  a.b = w.width_m;
  a.K = s.pressureModulus(a.b);
  a.th1 = std::acos(std::clamp(1.0 - z / a.r, -1.0, 1.0));
  a.th2 = s.theta2_deg * M_PI / 180.0;
  a.thm = std::clamp((s.c1 + s.c2 * slip) * a.th1, a.th2, a.th1);
  a.vr = velocityRatio(slip);
  a.slip = slip;
  a.linear = w.linear_shear_displacement;
  return a;
}

Stress stress(const Arc& a, const SoilParams& s, double th) {
  // Normal stress: front from the sinkage under the rim; rear mirrored onto the front profile
  // (Wong-Reece), peaking at theta_m.
  double thf = th;
  if (th < a.thm)
    thf = a.th1 - (th - a.th2) / (a.thm - a.th2) * (a.th1 - a.thm);
  const double depth = a.r * (std::cos(thf) - std::cos(a.th1));
  const double sigma = depth > 0 ? a.K * std::pow(depth, s.n) : 0.0;
  // Shear displacement j = r (th1 - th) - (v / w)(sin th1 - sin th); braking makes it negative.
  double tau_max = s.c_Pa + sigma * std::tan(s.phi_deg * M_PI / 180.0);
  double tau;
  if (a.linear) {
    const double j = a.r * a.slip * (a.th1 - th);
    tau = std::copysign(tau_max * (1.0 - std::exp(-std::abs(j) / s.K_m)), j);
  } else if (std::isinf(a.vr)) {
    tau = -tau_max;  // locked wheel (i = -1): full shear mobilised backwards
  } else {
    const double j = a.r * ((a.th1 - th) - a.vr * (std::sin(a.th1) - std::sin(th)));
    tau = std::copysign(tau_max * (1.0 - std::exp(-std::abs(j) / s.K_m)), j);
  }
  return {sigma, tau};
}

// Composite Gauss-Legendre over [th2, thm] and [thm, th1]: the stresses are smooth on each
// part and kinked at theta_m.
template <class F>
void integrate(const Arc& a, F&& f) {
  static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                              0.9061798459386640};
  static const double wq[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};
  const int panels = 64;
  for (auto [lo, hi] : {std::pair{a.th2, a.thm}, std::pair{a.thm, a.th1}}) {
    if (!(hi > lo)) continue;
    const double h = (hi - lo) / panels;
    for (int p = 0; p < panels; ++p)
      for (int k = 0; k < 5; ++k) f(lo + h * (p + 0.5 + 0.5 * x[k]), 0.5 * h * wq[k]);
  }
}
}  // namespace

Stress stressAt(const WheelParams& w, const SoilParams& s, double slip, double z, double th) {
  return stress(arcOf(w, s, slip, z), s, th);
}

WheelResult wongReeceAtSinkage(const WheelParams& w, const SoilParams& s, double slip, double z) {
  const Arc a = arcOf(w, s, slip, z);
  double Wv = 0, thrust = 0, comp = 0, tq = 0, lift_tau = 0;
  integrate(a, [&](double th, double wt) {
    const Stress st = stress(a, s, th);
    Wv += wt * (st.sigma_Pa * std::cos(th));
    lift_tau += wt * (st.tau_Pa * std::sin(th));
    thrust += wt * st.tau_Pa * std::cos(th);
    comp += wt * st.sigma_Pa * std::sin(th);
    tq += wt * st.tau_Pa;
  });
  WheelResult r;
  r.slip = slip;
  r.sinkage_m = z;
  r.vertical_force_N = a.r * a.b * (Wv + lift_tau);
  r.thrust_N = a.r * a.b * thrust;
  r.compaction_resistance_N = a.r * a.b * comp;
  r.drawbar_pull_N = r.thrust_N - r.compaction_resistance_N;
  r.torque_Nm = a.r * a.r * a.b * tq;
  r.theta1_rad = a.th1;
  r.theta2_rad = a.th2;
  r.theta_m_rad = a.thm;
  r.load_N = r.vertical_force_N;
  r.converged = true;
  return r;
}

WheelResult wongReece(const WheelParams& w, const SoilParams& s, double slip, double load) {
  if (!(slip >= -1 && slip <= 1)) throw std::invalid_argument("wong-reece: slip must be in [-1, 1]");
  if (!(load > 0)) throw std::invalid_argument("wong-reece: load must be positive (N)");
  // Vertical force grows with sinkage; bracket and bisect (robust; 200 halvings reach rounding).
  const double rr = w.effectiveRadius();
  double lo = 0, hi = 1e-4 * rr;
  while (wongReeceAtSinkage(w, s, slip, hi).vertical_force_N < load) {
    lo = hi;
    hi *= 2;
    if (hi >= rr) {
      WheelResult r = wongReeceAtSinkage(w, s, slip, rr);
      r.converged = false;  // the soil cannot carry the load within one radius of sinkage
      r.load_N = load;
      return r;
    }
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * rr; ++it) {
    const double mid = 0.5 * (lo + hi);
    (wongReeceAtSinkage(w, s, slip, mid).vertical_force_N < load ? lo : hi) = mid;
  }
  WheelResult r = wongReeceAtSinkage(w, s, slip, 0.5 * (lo + hi));
  r.load_N = load;
  r.converged = std::abs(r.vertical_force_N - load) <= 1e-6 * load;
  return r;
}

SlipResponse drivingSlipResponse(const WheelParams& w, const SoilParams& s, double load_N) {
  SlipResponse out;
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 99; ++k) {
    const double i = 0.01 * k;
    const double dp = wongReece(w, s, i, load_N).drawbar_pull_N;
    if (dp > best) {
      best = dp;
      out.slip_at_max = i;
    }
    out.dp_drop_N = std::max(out.dp_drop_N, best - dp);
  }
  out.dp_max_N = best;
  const WheelResult z0 = wongReece(w, s, 0.0, load_N);
  const double r = w.effectiveRadius();
  out.j0_m = r * ((z0.theta1_rad - z0.theta2_rad) - (std::sin(z0.theta1_rad) - std::sin(z0.theta2_rad)));
  out.j0_over_K = out.j0_m / s.K_m;
  return out;
}

}  // namespace interlock::terra
