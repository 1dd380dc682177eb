// SPDX-License-Identifier: GPL-3.0-or-later
// Step 3 of `interlock diagnose`, select: each candidate's level or fitted magnitude, its AIC
// gain against the best-of-k gain of inert candidates, the cause (or none, or two when the data
// cannot tell them apart) and the verdict. Pure: tested directly (tests/unit/studies).
#include <algorithm>
#include <cmath>
#include <limits>

#include "studies/diagnose/detail.hpp"

namespace interlock::studies {

using namespace diag;

namespace {
/// a + t (b - a), elementwise over every per-slip vector of two predictions on the same slips.
Prediction lerpPrediction(const Prediction& a, const Prediction& b, double t) {
  Prediction p = a;
  auto mix = [&](std::vector<double>& x, const std::vector<double>& y) {
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) x[i] += t * (y[i] - x[i]);
  };
  mix(p.dp_N, b.dp_N), mix(p.sink_m, b.sink_m), mix(p.tq_Nm, b.tq_Nm);
  mix(p.var_dp, b.var_dp), mix(p.var_sink, b.var_sink), mix(p.var_tq, b.var_tq);
  mix(p.cov_dp_sink, b.cov_dp_sink), mix(p.cov_dp_tq, b.cov_dp_tq), mix(p.cov_sink_tq, b.cov_sink_tq);
  mix(p.run_var_dp, b.run_var_dp), mix(p.run_var_sink, b.run_var_sink), mix(p.run_var_tq, b.run_var_tq);
  for (std::size_t i = 0; i < p.steady.size() && i < b.steady.size(); ++i) p.steady[i] = p.steady[i] && b.steady[i];
  for (std::size_t i = 0; i < p.runs.size() && i < b.runs.size(); ++i) p.runs[i] = std::min(p.runs[i], b.runs[i]);
  p.dof = std::min(a.dof, b.dof);
  return p;
}
/// Same slips in the same order: the interpolation is meaningful.
bool sameSlips(const Prediction& a, const Prediction& b) {
  if (a.slip.size() != b.slip.size()) return false;
  for (std::size_t i = 0; i < a.slip.size(); ++i)
    if (!near(a.slip[i], b.slip[i])) return false;
  return true;
}
}  // namespace

MagnitudeFit fitMagnitude(const std::vector<std::pair<double, const Prediction*>>& nodes_in, const MeasuredData& m,
                          const std::vector<double>& fit) {
  MagnitudeFit F;
  auto nodes = nodes_in;
  std::sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (nodes.size() < 2) return F;
  for (std::size_t k = 1; k < nodes.size(); ++k)
    if (!sameSlips(*nodes[0].second, *nodes[k].second) || !(nodes[k].first > nodes[k - 1].first)) return F;
  auto at = [&](double x) {
    std::size_t k = 1;
    while (k + 1 < nodes.size() && x > nodes[k].first) ++k;
    const double t = (x - nodes[k - 1].first) / (nodes[k].first - nodes[k - 1].first);
    return lerpPrediction(*nodes[k - 1].second, *nodes[k].second, std::clamp(t, 0.0, 1.0));
  };
  const double lo = nodes.front().first, hi = nodes.back().first;
  const int n = 400;
  std::vector<double> x(n + 1), obj(n + 1);
  int best = 0;
  for (int i = 0; i <= n; ++i) {
    x[i] = lo + (hi - lo) * i / n;
    const Score s = scoreOf(at(x[i]), m, fit);
    obj[i] = s.chi2 + s.logdet;
    if (obj[i] < obj[best]) best = i;
  }
  F.ok = true;
  F.value = x[best];
  // The 68 % interval of one parameter: where -2 ln L is within 1 of its minimum, around it.
  int a = best, b = best;
  while (a > 0 && obj[a - 1] <= obj[best] + 1) --a;
  while (b < n && obj[b + 1] <= obj[best] + 1) ++b;
  F.lo = x[a], F.hi = x[b];
  F.at_edge = a == 0 || b == n;
  F.pred = at(F.value);
  return F;
}

Decision decide(const MeasuredData& meas, const Prediction& base, bool base_complete, const std::vector<double>& slips,
                const std::vector<double>& fit, const std::vector<double>& held, const std::vector<CandidateInput>& cands,
                double p_value, double min_aic_gain, std::uint64_t seed) {
  Decision D;
  Score &b_all = D.b_all, &b_fit = D.b_fit, &b_held = D.b_held;
  b_all = scoreOf(base, meas, {}), b_fit = scoreOf(base, meas, fit), b_held = scoreOf(base, meas, held);
  D.p_chi2 = chi2Survival(b_all.chi2, b_all.n);
  D.p_base = bootstrapP(base, meas, {}, b_all.chi2, seed);
  D.fits = base_complete && D.p_base > p_value;
  const bool fits = D.fits;
  // Where the misfit is: the regime with the largest share of the baseline's chi2.
  double* rchi = D.regime_chi2;
  std::vector<double>* rs = D.regime_slips;
  for (double s : slips) rs[regimeIndex(s)].push_back(s);
  int& worst = D.worst;
  for (int r = 0; r < 3; ++r) {
    if (rs[r].empty()) continue;
    rchi[r] = scoreOf(base, meas, rs[r]).chi2;
    if (worst < 0 || rchi[r] > rchi[worst]) worst = r;
  }
  const Use use = useOf(meas);
  const ModelPts B = modelPts(base, base, meas);
  // The smallest uniform shift of each measured quantity that would, on average, lift chi2 to
  // the p_value threshold: E[chi2] = n + delta^2 sum_i W_i(q, q).
  {
    const double crit = chi2Quantile(p_value, b_all.n);
    for (int q = 0; q < 3; ++q) {
      double w = 0;
      for (std::size_t i = 0; i < B.j.size(); ++i) w += B.W[i](q, q);
      D.detectable[q] = use.q[q] && w > 0 ? std::sqrt(std::max(0.0, crit - b_all.n) / w) : 0.0;
    }
  }

  // Pair inputs of the baseline and a prediction on the slips both have.
  auto pairOf = [&](const Prediction& cp) {
    PairInput P;
    P.use = use;
    const ModelPts C = modelPts(base, cp, meas);
    for (std::size_t i = 0; i < base.slip.size(); ++i) {
      if (C.j[i] < 0 || B.j[i] < 0) continue;
      const MeasuredPoint& q = at(meas, base.slip[i]);
      P.pts.push_back({base.slip[i], regimeIndex(base.slip[i]), measOf(q), measSeOf(meas, q), B.mean[i], C.mean[i],
                       B.W[i], C.W[i], B.L[i], C.L[i]});
    }
    return P;
  };
  bootstrapMetrics(pairOf(base), seed + 1, D.base_metric, D.base_sd);

  // Candidates: the level that fits the fit slips best, then scored everywhere.
  std::vector<CandidateScore>& scores = D.scores;
  scores.resize(cands.size());
  const double aic_base = b_all.chi2 + b_all.logdet;  // -2 ln L up to a constant
  for (std::size_t k = 0; k < cands.size(); ++k) {
    auto& S = scores[k];
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < cands[k].levels.size(); ++j) {
      const bool done = cands[k].complete[j];
      // -2 ln L on the fit slips (chi2 + ln det S), as the magnitude fit and the selection null use.
      const Score sf = done ? scoreOf(cands[k].levels[j], meas, fit) : Score{};
      const double x = done ? sf.chi2 + sf.logdet : std::numeric_limits<double>::quiet_NaN();
      S.chi2_fit_levels.push_back(done ? sf.chi2 : x);
      if (done && x < best) best = x, S.best_level = static_cast<int>(j), S.pred = cands[k].levels[j];
    }
    S.complete = S.best_level >= 0;
    if (!S.complete) continue;
    // A magnitude fitted continuously, when the candidate says which parameter its levels set
    // and every level finished: the baseline (at its own value, when known) and the levels are
    // the nodes; the level nearest the fitted value names the runs reported.
    const auto& mg = cands[k].magnitudes;
    if (cands[k].parameters >= 1 && mg.size() == cands[k].levels.size() && mg.size() >= 1 &&
        std::all_of(cands[k].complete.begin(), cands[k].complete.end(), [](char c) { return c != 0; })) {
      std::vector<std::pair<double, const Prediction*>> nodes;
      if (std::isfinite(cands[k].base_magnitude)) nodes.push_back({cands[k].base_magnitude, &base});
      for (std::size_t j = 0; j < mg.size(); ++j) nodes.push_back({mg[j], &cands[k].levels[j]});
      S.magnitude = fitMagnitude(nodes, meas, fit);
      if (S.magnitude.ok) {
        S.pred = S.magnitude.pred;
        for (std::size_t j = 0; j < mg.size(); ++j)
          if (std::abs(mg[j] - S.magnitude.value) < std::abs(mg[S.best_level] - S.magnitude.value)) S.best_level = static_cast<int>(j);
      }
    }
    S.fit = scoreOf(S.pred, meas, fit), S.held = scoreOf(S.pred, meas, held), S.all = scoreOf(S.pred, meas, {});
    S.aic_gain = aic_base - (S.all.chi2 + S.all.logdet + 2 * cands[k].parameters);
    bootstrapMetrics(pairOf(S.pred), seed + 2 + k, S.metric, S.metric_sd);
    S.where_ok = worst < 0 || S.metric.regime[worst].candidate.chi2 < S.metric.regime[worst].baseline.chi2;
  }

  // Selection: the best AIC gain that the same candidates would reach if none had any effect.
  // Each inert candidate level is the baseline's mean plus that level's own realisation noise,
  // the baseline is redrawn within its own, each inert candidate keeps its best level on the fit
  // slips (as the real ones do), and the best of them is recorded: the best of k is biased upward,
  // and a named cause must beat what that bias alone reaches 95 % of the time.
  {
    std::vector<std::vector<ModelPts>> lv(cands.size());
    bool any = false;
    for (std::size_t k = 0; k < cands.size(); ++k)
      if (scores[k].complete)
        for (std::size_t j = 0; j < cands[k].levels.size(); ++j)
          if (cands[k].complete[j]) lv[k].push_back(modelPts(base, cands[k].levels[j], meas)), any = true;
    if (any) {
      SeededGauss g(seed + 1000);
      const int draws = 1000;
      std::vector<double> best(draws);
      std::vector<V3> m(B.j.size()), base_draw(B.j.size(), V3::Zero());
      std::vector<char> cont(cands.size(), 0), cont_base(cands.size(), 0);
      for (std::size_t k = 0; k < cands.size(); ++k)
        if (scores[k].magnitude.ok) cont[k] = 1, cont_base[k] = std::isfinite(cands[k].base_magnitude);
      std::vector<char> in_fit(B.j.size());
      for (std::size_t i = 0; i < B.j.size(); ++i) {
        in_fit[i] = contains(fit, base.slip[i]);
        if (const MeasuredPoint* q = meas.at(base.slip[i])) m[i] = measOf(*q);
      }
      for (int d = 0; d < draws; ++d) {
        double chib = 0;
        for (std::size_t i = 0; i < B.j.size(); ++i)
          if (B.j[i] >= 0) {
            base_draw[i] = B.mean[i] + B.L[i] * gauss3(g);
            const V3 e = base_draw[i] - m[i];
            chib += e.dot(B.W[i] * e) + B.logdet[i];
          }
        double top = -std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < cands.size(); ++k) {
          if (lv[k].empty()) continue;
          double fit_best = std::numeric_limits<double>::infinity(), all_best = 0;
          // Inert levels: the baseline's mean plus each level's own noise.
          std::vector<std::vector<V3>> draw(lv[k].size(), std::vector<V3>(B.j.size(), V3::Zero()));
          for (std::size_t l = 0; l < lv[k].size(); ++l)
            for (std::size_t i = 0; i < B.j.size(); ++i)
              if (lv[k][l].j[i] >= 0 && B.j[i] >= 0) draw[l][i] = B.mean[i] + lv[k][l].L[i] * gauss3(g);
          auto score = [&](const std::vector<V3>& c, const ModelPts& C) {
            double xf = 0, xa = 0;
            for (std::size_t i = 0; i < B.j.size(); ++i)
              if (C.j[i] >= 0 && B.j[i] >= 0) {
                const V3 e = c[i] - m[i];
                const double x = e.dot(C.W[i] * e) + C.logdet[i];
                xa += x, xf += in_fit[i] ? x : 0;
              }
            if (xf < fit_best) fit_best = xf, all_best = xa;
          };
          for (std::size_t l = 0; l < lv[k].size(); ++l) score(draw[l], lv[k][l]);
          // A continuous magnitude searches between its nodes too (here between the inert levels
          // and, with a known baseline value, the baseline's own draw), with the nearer node's weights.
          if (cont[k]) {
            std::vector<const std::vector<V3>*> nd;
            std::vector<const ModelPts*> nw;
            if (cont_base[k]) nd.push_back(&base_draw), nw.push_back(&B);
            for (std::size_t l = 0; l < lv[k].size(); ++l) nd.push_back(&draw[l]), nw.push_back(&lv[k][l]);
            std::vector<V3> c(B.j.size());
            for (std::size_t a = 0; a + 1 < nd.size(); ++a)
              for (int q = 1; q < 20; ++q) {
                const double t = q / 20.0;
                for (std::size_t i = 0; i < B.j.size(); ++i) c[i] = (*nd[a])[i] + t * ((*nd[a + 1])[i] - (*nd[a])[i]);
                score(c, t < 0.5 ? *nw[a] : *nw[a + 1]);
              }
          }
          top = std::max(top, chib - all_best - 2 * cands[k].parameters);
        }
        best[d] = top;
      }
      double s1 = 0, s2 = 0;
      for (double x : best) s1 += x, s2 += x * x;
      D.null_gain_mean = s1 / draws;
      D.null_gain_sd = std::sqrt(std::max(0.0, s2 / draws - D.null_gain_mean * D.null_gain_mean));
      std::sort(best.begin(), best.end());
      D.null_gain_q95 = best[static_cast<std::size_t>(0.95 * (draws - 1))];
    }
  }

  for (std::size_t k = 0; k < cands.size(); ++k) {
    auto& S = scores[k];
    if (!S.complete) {
      S.why = cands[k].not_run.empty() ? "its runs did not finish" + cands[k].incomplete_note : cands[k].not_run;
      continue;
    }
    const bool held_ok = held.empty() || S.held.chi2 <= b_held.chi2;
    const bool real = S.metric.gain > 2 * S.metric_sd.gain;
    S.beats_null = S.aic_gain > D.null_gain_q95;
    S.warranted = !fits && S.aic_gain >= min_aic_gain && S.beats_null && real && held_ok && S.where_ok;
    if (fits)
      S.why = "not needed: the baseline fits within noise";
    else if (S.aic_gain < min_aic_gain)
      S.why = "AIC gain " + fmt("%.1f", S.aic_gain) + " < " + fmt("%.1f", min_aic_gain);
    else if (!S.beats_null)
      S.why = "AIC gain " + fmt("%.1f", S.aic_gain) + " within what the best of the candidates would reach with no effect (95 %: " +
              fmt("%.1f", D.null_gain_q95) + ")";
    else if (!real)
      S.why = "gain " + fmt("%.2f", S.metric.gain) + " within twice its sd " + fmt("%.2f", S.metric_sd.gain);
    else if (!held_ok)
      S.why = "predicts the held-back slips worse (chi2 " + fmt("%.1f", S.held.chi2) + " vs " + fmt("%.1f", b_held.chi2) + ")";
    else if (!S.where_ok)
      S.why = std::string("does not reduce the misfit at ") + kRegimes[worst] + " slip, where it was";
    else
      S.why = "warranted";
  }
  int& cause = D.cause;
  for (std::size_t k = 0; k < cands.size(); ++k)
    if (scores[k].warranted && (cause < 0 || scores[k].aic_gain > scores[cause].aic_gain)) cause = static_cast<int>(k);
  // Ambiguity: another warranted candidate whose AIC gain is within twice the bootstrap sd of the
  // difference (the data redrawn, both candidates within their noise; the baseline cancels).
  if (cause >= 0) {
    for (std::size_t k = 0; k < cands.size(); ++k)
      if (static_cast<int>(k) != cause && scores[k].warranted &&
          (D.runner_up < 0 || scores[k].aic_gain > scores[D.runner_up].aic_gain))
        D.runner_up = static_cast<int>(k);
    if (D.runner_up >= 0) {
      const int k1 = cause, k2 = D.runner_up;
      const ModelPts C1 = modelPts(base, scores[k1].pred, meas), C2 = modelPts(base, scores[k2].pred, meas);
      SeededGauss g(seed + 2000);
      const int draws = 2000;
      double s1 = 0, s2 = 0;
      for (int d = 0; d < draws; ++d) {
        double x = 0;
        for (std::size_t i = 0; i < B.j.size(); ++i) {
          if (C1.j[i] < 0 || C2.j[i] < 0) continue;
          const MeasuredPoint& q = at(meas, base.slip[i]);
          const V3 mm = measOf(q) + measSeOf(meas, q).cwiseProduct(gauss3(g));
          const V3 e1 = C1.mean[i] + C1.L[i] * gauss3(g) - mm, e2 = C2.mean[i] + C2.L[i] * gauss3(g) - mm;
          x += e2.dot(C2.W[i] * e2) + C2.logdet[i] - e1.dot(C1.W[i] * e1) - C1.logdet[i];
        }
        x += 2.0 * (cands[k2].parameters - cands[k1].parameters);
        s1 += x, s2 += x * x;
      }
      D.gain_difference = scores[k1].aic_gain - scores[k2].aic_gain;
      D.gain_difference_sd = std::sqrt(std::max(0.0, s2 / draws - (s1 / draws) * (s1 / draws)));
      D.ambiguous = D.gain_difference < 2 * D.gain_difference_sd;
      // What would separate them: the quantity and slip where their predictions differ most for
      // their noise (and the data's uncertainty, where the data have that quantity) -- torque too,
      // which every run predicts even where the data lack it.
      double zbest = 0, va = 0, vb = 0;
      int qb = -1;
      std::size_t ib = 0;
      const Prediction &P1 = scores[k1].pred, &P2 = scores[k2].pred;
      for (std::size_t i = 0; i < P1.slip.size(); ++i) {
        const auto it = std::find_if(P2.slip.begin(), P2.slip.end(), [&](double x) { return near(x, P1.slip[i]); });
        if (it == P2.slip.end()) continue;
        const std::size_t j = it - P2.slip.begin();
        const V3 a = predOf(P1, i), b = predOf(P2, j);
        const M3 ca = covOf(P1, i), cb = covOf(P2, j);
        const MeasuredPoint* q = meas.at(P1.slip[i]);
        for (int k = 0; k < 3; ++k) {
          const double se = q && use.q[k] ? measSeOf(meas, *q)(k) : 0.0;
          const double sd = std::sqrt(ca(k, k) + cb(k, k) + se * se);
          if (sd > 0 && std::abs(a(k) - b(k)) / sd > zbest)
            zbest = std::abs(a(k) - b(k)) / sd, qb = k, ib = i, va = a(k), vb = b(k);
        }
      }
      char t[400];
      if (qb >= 0 && zbest >= 2) {
        const Quantity& Q = kQuantity[qb];
        std::snprintf(t, sizeof t, "%s at slip %.2f: %s predicts %.3g %s, %s %.3g %s (%.1f sd apart)%s", Q.name, P1.slip[ib],
                      cands[k1].name.c_str(), Q.scale * va, Q.unit, cands[k2].name.c_str(), Q.scale * vb, Q.unit, zbest,
                      use.q[qb] ? "" : "; these data do not have it: measure it");
      } else {
        std::snprintf(t, sizeof t,
                      "no quantity at the measured slips separates them by 2 sd (largest %.1f sd): run another slip, or a "
                      "triaxial or shear test of the soil",
                      zbest);
      }
      D.separate = t;
    }
  }
  std::string& verdict = D.verdict;
  int promising = -1;  // a candidate that improves the fit but not beyond the selection bias or noise
  for (std::size_t k = 0; k < cands.size(); ++k)
    if (scores[k].complete && scores[k].aic_gain >= min_aic_gain && (promising < 0 || scores[k].aic_gain > scores[promising].aic_gain))
      promising = static_cast<int>(k);
  char t[700];
  if (!base_complete) {
    verdict = "incomplete: some baseline runs failed; rerun to finish them";
  } else if (fits) {
    std::snprintf(t, sizeof t,
                  "no systematic discrepancy: the baseline fits within the data's spread (p = %.3g); the smallest uniform "
                  "effect these data would show at p = %.2g:",
                  D.p_base, p_value);
    verdict = t;
    bool first = true;
    for (int q = 0; q < 3; ++q)
      if (use.q[q]) {
        const Quantity& Q = kQuantity[q];
        std::snprintf(t, sizeof t, "%s %s %.2g %s", first ? "" : ",", Q.name, Q.scale * D.detectable[q], Q.unit);
        verdict += t, first = false;
      }
  } else if (cause >= 0 && D.ambiguous) {
    std::snprintf(t, sizeof t,
                  "ambiguous: %s or %s (AIC gains %.1f and %.1f, difference %.1f within twice its sd %.1f); to separate them: %s",
                  cands[cause].name.c_str(), cands[D.runner_up].name.c_str(), scores[cause].aic_gain,
                  scores[D.runner_up].aic_gain, D.gain_difference, D.gain_difference_sd, D.separate.c_str());
    verdict = t;
  } else if (cause >= 0) {
    verdict = "cause: " + cands[cause].name;
  } else if (promising >= 0) {
    std::snprintf(t, sizeof t,
                  "insufficient evidence: the misfit is systematic and %s improves the fit (AIC gain %.1f), but not beyond "
                  "chance (%s)",
                  cands[promising].name.c_str(), scores[promising].aic_gain, scores[promising].why.c_str());
    verdict = t;
  } else {
    verdict = "unexplained: the baseline misfit is systematic, but no candidate extension explains it";
  }
  return D;
}

}  // namespace interlock::studies
