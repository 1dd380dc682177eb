// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/hull2d.hpp"

#include <algorithm>
#include <numeric>

namespace interlock::geom2 {

namespace {
double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}
}  // namespace

void convexHull(const std::vector<Vec2>& q, double tol, std::vector<int>& h, std::vector<int>& order) {
  order.resize(q.size());
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) { return q[a].x() < q[b].x() || (q[a].x() == q[b].x() && q[a].y() < q[b].y()); };
  if (order.size() <= 16) {
    // A contact feature's few points (a face: 3-6) in the pair loop: a plain insertion sort.
    // std::sort does exactly this below 17 elements (libstdc++'s threshold) after a call that
    // returns at once; here without those calls and their memmove (the sort and its entry call
    // were 3.4 % of a polyhedral wheel step's samples, perf 2026-12-24). Both are stable
    // insertion sorts, so the order is std::sort's, ties included.
    for (size_t i = 1; i < order.size(); ++i) {
      const int v = order[i];
      size_t j = i;
      for (; j > 0 && less(v, order[j - 1]); --j) order[j] = order[j - 1];
      order[j] = v;
    }
  } else {
    std::sort(order.begin(), order.end(), less);
  }
  if (order.size() < 3) {
    h = order;
    return;
  }
  h.resize(2 * order.size());
  int k = 0;
  for (int i : order) {
    while (k >= 2 && cross(q[h[k - 2]], q[h[k - 1]], q[i]) <= tol) --k;
    h[k++] = i;
  }
  for (int j = static_cast<int>(order.size()) - 2, t = k + 1; j >= 0; --j) {
    const int i = order[j];
    while (k >= t && cross(q[h[k - 2]], q[h[k - 1]], q[i]) <= tol) --k;
    h[k++] = i;
  }
  h.resize(std::max(0, k - 1));
}

std::vector<int> convexHull(const std::vector<Vec2>& q, double tol) {
  std::vector<int> h, order;
  convexHull(q, tol, h, order);
  return h;
}

void clipConvex(const std::vector<Vec2>& subject, const std::vector<Vec2>& clip, std::vector<Vec2>& out,
                std::vector<Vec2>& in) {
  out = subject;
  const size_t m = clip.size();
  for (size_t e = 0; e < m && !out.empty(); ++e) {
    const Vec2 a = clip[e], b = clip[(e + 1) % m];
    in.swap(out);
    out.clear();
    const size_t n = in.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2 p = in[i], q = in[(i + 1) % n];
      const double dp = cross(a, b, p), dq = cross(a, b, q);
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0) && n > 1) out.push_back(p + (q - p) * (dp / (dp - dq)));
    }
  }
}

Vec2 centroid(const std::vector<Vec2>& p) {
  double A = 0;
  Vec2 c = Vec2::Zero(), mean = Vec2::Zero();
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2 &a = p[i], &b = p[(i + 1) % p.size()];
    const double w = a.x() * b.y() - b.x() * a.y();
    A += w;
    c += w * (a + b);
    mean += a;
  }
  if (p.empty()) return Vec2::Zero();
  mean /= static_cast<double>(p.size());
  // Relative test: a sliver polygon's area centroid is ill-conditioned; use the vertex mean.
  double ext = 0;
  for (const auto& x : p) ext = std::max(ext, (x - mean).norm());
  if (std::abs(A) <= 1e-12 * ext * ext) return mean;
  return c / (3.0 * A);
}

}  // namespace interlock::geom2
