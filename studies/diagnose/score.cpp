// SPDX-License-Identifier: GPL-3.0-or-later
// Step 2 of `interlock diagnose`, score: chi2 of a model against the data with its own
// covariance, the paired metrics of a candidate against the baseline and their bootstrap, the
// p-value of the baseline's chi2 with estimated variances redrawn.
#include <algorithm>
#include <cmath>

#include "studies/diagnose/detail.hpp"

namespace interlock::studies {
namespace diag {
namespace {

// Regularised lower incomplete gamma P(a, x) by its series, upper Q by Lentz's continued
// fraction (each where it converges fast).
double gammaP(double a, double x) {
  if (x <= 0) return 0;
  const double lg = std::lgamma(a);
  if (x < a + 1) {
    double sum = 1 / a, term = sum;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return sum * std::exp(-x + a * std::log(x) - lg);
  }
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-15) break;
  }
  return 1 - std::exp(-x + a * std::log(x) - lg) * h;
}

}  // namespace

Weight weightOf(const V3& se, const M3& cov, const Use& u) {
  int idx[3], k = 0;
  for (int q = 0; q < 3; ++q)
    if (u.q[q]) idx[k++] = q;
  Weight w;
  if (k == 0) return w;
  Eigen::MatrixXd S(k, k);
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) S(a, b) = cov(idx[a], idx[b]) + (a == b ? se(idx[a]) * se(idx[a]) : 0.0);
  const Eigen::MatrixXd Si = S.inverse();
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) w.W(idx[a], idx[b]) = Si(a, b);
  w.logdet = std::log(std::max(S.determinant(), 1e-300));
  return w;
}

M3 choleskyOf(const M3& cov) {
  M3 c = cov;
  for (int q = 0; q < 3; ++q)
    if (!(c(q, q) > 0)) c.row(q).setZero(), c.col(q).setZero(), c(q, q) = 0;
  Eigen::LDLT<M3> ldlt(c);
  M3 L = ldlt.matrixL();
  const V3 d = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
  return ldlt.transpositionsP().transpose() * L * d.asDiagonal();
}

double chi2Ratio(SeededGauss& g, int dof) {
  if (dof <= 0) return 1;
  if (dof > 200) return std::max(1e-6, 1 + std::sqrt(2.0 / dof) * g());
  double s = 0;
  for (int k = 0; k < dof; ++k) {
    const double z = g();
    s += z * z;
  }
  return std::max(1e-6, s / dof);
}

PairMetrics pairMetrics(const PairInput& p, const std::vector<V3>& m, const std::vector<V3>& b, const std::vector<V3>& c) {
  PairMetrics out;
  double sdb = 0, sdc = 0, ssb = 0, ssc = 0, xb = 0, xc = 0;
  double rsdb[3] = {0}, rsdc[3] = {0}, rssb[3] = {0}, rssc[3] = {0}, rxb[3] = {0}, rxc[3] = {0};
  int rn[3] = {0};
  const std::size_t n = p.pts.size();
  for (std::size_t i = 0; i < n; ++i) {
    const PairPoint& q = p.pts[i];
    const V3 eb = b[i] - m[i], ec = c[i] - m[i];
    const double chib = eb.dot(q.Wb * eb), chic = ec.dot(q.Wc * ec);
    // RMSE of the quantities the data have (a quantity the data lack has no residual).
    const double eb0 = p.use.q[0] ? eb(0) : 0, ec0 = p.use.q[0] ? ec(0) : 0;
    const double kb = p.use.q[1] ? eb(1) : 0, kc = p.use.q[1] ? ec(1) : 0;
    sdb += eb0 * eb0, sdc += ec0 * ec0, ssb += kb * kb, ssc += kc * kc, xb += chib, xc += chic;
    const int r = q.regime;
    rsdb[r] += eb0 * eb0, rsdc[r] += ec0 * ec0, rssb[r] += kb * kb, rssc[r] += kc * kc, rxb[r] += chib, rxc[r] += chic;
    ++rn[r];
  }
  if (n == 0) return out;
  out.baseline = {std::sqrt(sdb / n), std::sqrt(ssb / n), xb};
  out.candidate = {std::sqrt(sdc / n), std::sqrt(ssc / n), xc};
  out.gain = xb > 0 ? 1 - std::sqrt(xc / xb) : 0;
  out.gain_dp_N = out.baseline.rmse_dp_N - out.candidate.rmse_dp_N;
  out.gain_sinkage_m = out.baseline.rmse_sinkage_m - out.candidate.rmse_sinkage_m;
  for (int r = 0; r < 3; ++r) {
    if (rn[r] == 0) continue;
    out.regime[r].baseline = {std::sqrt(rsdb[r] / rn[r]), std::sqrt(rssb[r] / rn[r]), rxb[r]};
    out.regime[r].candidate = {std::sqrt(rsdc[r] / rn[r]), std::sqrt(rssc[r] / rn[r]), rxc[r]};
  }
  return out;
}

void bootstrapMetrics(const PairInput& p, std::uint64_t seed, PairMetrics& value, PairMetrics& sd) {
  const std::size_t n = p.pts.size();
  std::vector<V3> m(n), b(n), c(n);
  for (std::size_t i = 0; i < n; ++i) m[i] = p.pts[i].m, b[i] = p.pts[i].b, c[i] = p.pts[i].c;
  value = pairMetrics(p, m, b, c);
  const int draws = 2000;
  PairMetrics s1, s2;  // sums of the draws and of their squares, field by field
  SeededGauss g(seed);
  for (int k = 0; k < draws; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const PairPoint& q = p.pts[i];
      m[i] = q.m + q.mse.cwiseProduct(gauss3(g));
      b[i] = q.b + q.Lb * gauss3(g);
      c[i] = q.c + q.Lc * gauss3(g);
    }
    const PairMetrics v = pairMetrics(p, m, b, c);
    PairMetrics::forEach([](double& a1, double& a2, const double& x) { a1 += x, a2 += x * x; }, s1, s2, v);
  }
  sd = PairMetrics{};
  PairMetrics::forEach(
      [&](double& out, const double& a1, const double& a2) {
        const double mean = a1 / draws;
        out = std::sqrt(std::max(0.0, a2 / draws - mean * mean));
      },
      sd, s1, s2);
}

/// p-value of `chi2_obs` under "the model is right", by parametric bootstrap: residuals drawn from
/// the data's uncertainty and the prediction's (correlated) noise, and both variances redrawn with
/// the degrees of freedom they were estimated with (the data's spreads: runs - 1 per row; the
/// prediction's realisation variance: its realisations' pooled dof), so an estimated variance is
/// not treated as known. With every variance known it is the chi-square tail.
double bootstrapP(const Prediction& p, const MeasuredData& m, const std::vector<double>& slips, double chi2_obs,
                  std::uint64_t seed, int draws) {
  const Use u = useOf(m);
  struct Pt {
    V3 mse;
    M3 cov, L;
  };
  std::vector<Pt> pts;
  for (std::size_t i = 0; i < p.slip.size(); ++i) {
    const MeasuredPoint* q = m.at(p.slip[i]);
    if (!q || (!slips.empty() && !contains(slips, p.slip[i]))) continue;
    Pt t;
    t.mse = measSeOf(m, *q), t.cov = covOf(p, i);
    M3 total = t.cov;
    for (int k = 0; k < 3; ++k) total(k, k) += t.mse(k) * t.mse(k);
    t.L = choleskyOf(total);
    pts.push_back(t);
  }
  if (pts.empty()) return 1;
  const int dof_m = m.runs >= 2 ? m.runs - 1 : 0;
  SeededGauss g(seed);
  int hit = 0;
  for (int k = 0; k < draws; ++k) {
    const double fp = chi2Ratio(g, p.dof);  // one pooled estimate for the whole prediction
    double x = 0;
    for (const Pt& t : pts) {
      const V3 r = t.L * gauss3(g);
      V3 se = t.mse;
      for (int q = 0; q < 3; ++q) se(q) *= std::sqrt(chi2Ratio(g, dof_m));
      x += r.dot(weightOf(se, t.cov * fp, u).W * r);
    }
    hit += x >= chi2_obs;
  }
  return (1.0 + hit) / (draws + 1.0);
}


ModelPts modelPts(const Prediction& base, const Prediction& p, const MeasuredData& m) {
  ModelPts M;
  const Use u = useOf(m);
  for (std::size_t i = 0; i < base.slip.size(); ++i) {
    const auto it = std::find_if(p.slip.begin(), p.slip.end(), [&](double x) { return near(x, base.slip[i]); });
    const MeasuredPoint* q = m.at(base.slip[i]);
    if (it == p.slip.end() || !q) {
      M.j.push_back(-1), M.mean.push_back(V3::Zero()), M.W.push_back(M3::Zero()), M.L.push_back(M3::Zero());
      M.logdet.push_back(0);
      continue;
    }
    const std::size_t j = it - p.slip.begin();
    M.j.push_back(static_cast<int>(j)), M.mean.push_back(predOf(p, j));
    const M3 cov = covOf(p, j);
    const Weight w = weightOf(measSeOf(m, *q), cov, u);
    M.W.push_back(w.W), M.L.push_back(choleskyOf(cov)), M.logdet.push_back(w.logdet);
  }
  return M;
}

}  // namespace diag

using namespace diag;

std::string regimeOf(double s) {
  if (s < 0.3 - 1e-9) return "low";
  if (s <= 0.6 + 1e-9) return "intermediate";
  return "high";
}

double chi2Survival(double x, int k) {
  if (k <= 0) return 1;
  if (!(x > 0)) return 1;
  return std::clamp(1 - gammaP(0.5 * k, 0.5 * x), 0.0, 1.0);
}

Score scoreOf(const Prediction& p, const MeasuredData& m, const std::vector<double>& slips) {
  Score s;
  const Use u = useOf(m);
  double sdp = 0, ssk = 0, stq = 0, rdp = 0, rsk = 0, rtq = 0;
  int np = 0;
  for (std::size_t i = 0; i < p.slip.size(); ++i) {
    const MeasuredPoint* q = m.at(p.slip[i]);
    if (!q || (!slips.empty() && !contains(slips, p.slip[i]))) continue;
    const V3 e = predOf(p, i) - measOf(*q);
    const Weight w = weightOf(measSeOf(m, *q), covOf(p, i), u);
    s.chi2 += e.dot(w.W * e);
    s.logdet += w.logdet;
    if (u.q[0]) sdp += e(0) * e(0), rdp += e(0);
    if (u.q[1]) ssk += e(1) * e(1), rsk += e(1);
    if (u.q[2]) stq += e(2) * e(2), rtq += e(2);
    ++np;
  }
  s.n = u.n() * np;
  if (np > 0) {
    s.rmse_dp_N = std::sqrt(sdp / np), s.rmse_sinkage_m = std::sqrt(ssk / np), s.rmse_torque_Nm = std::sqrt(stq / np);
    s.mean_dp_resid_N = rdp / np, s.mean_sink_resid_m = rsk / np, s.mean_torque_resid_Nm = rtq / np;
  }
  return s;
}

double chi2Quantile(double p_upper, int k) {
  if (k <= 0) return 0;
  double lo = 0, hi = std::max(10.0, 4.0 * k);
  while (chi2Survival(hi, k) > p_upper) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-10 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi2Survival(mid, k) > p_upper ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace interlock::studies
