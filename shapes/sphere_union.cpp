// SPDX-License-Identifier: GPL-3.0-or-later
#include "shapes/sphere_union.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace interlock::detail {

Moments2& Moments2::operator+=(const Moments2& o) {
  A += o.A; Sx += o.Sx; Sy += o.Sy; Sxx += o.Sxx; Syy += o.Syy; Sxy += o.Sxy;
  return *this;
}
Moments2& Moments2::operator-=(const Moments2& o) {
  A -= o.A; Sx -= o.Sx; Sy -= o.Sy; Sxx -= o.Sxx; Syy -= o.Syy; Sxy -= o.Sxy;
  return *this;
}

Moments2 discMoments(const Vec2& c, double rho) {
  Moments2 m;
  const double a = M_PI * rho * rho;
  const double j = M_PI * rho * rho * rho * rho / 4.0;  // integral of x'^2 about the centre
  m.A = a;
  m.Sx = a * c.x();
  m.Sy = a * c.y();
  m.Sxx = j + a * c.x() * c.x();
  m.Syy = j + a * c.y() * c.y();
  m.Sxy = a * c.x() * c.y();
  return m;
}

Moments2 segmentMoments(const Vec2& c, double rho, const Vec2& u, double h) {
  Moments2 m;
  if (h >= rho) return m;
  h = std::max(h, -rho);
  const double r2 = rho * rho, r4 = r2 * r2;
  auto sq = [&](double t) { return std::sqrt(std::max(0.0, (rho - t) * (rho + t))); };
  auto as = [&](double t) { return std::asin(std::clamp(t / rho, -1.0, 1.0)); };
  // Antiderivatives in t (coordinate along u from the circle centre), evaluated at t = rho - at t = h.
  auto G1 = [&](double t) { return 0.5 * (t * sq(t) + r2 * as(t)); };
  auto G2 = [&](double t) { return (t * (2 * t * t - r2) * sq(t) + r4 * as(t)) / 8.0; };
  auto G3 = [&](double t) { return (t * (5 * r2 - 2 * t * t) * sq(t) + 3 * r4 * as(t)) / 8.0; };
  const double A = 2.0 * (G1(rho) - G1(h));
  const double St = 2.0 / 3.0 * std::pow(std::max(0.0, (rho - h) * (rho + h)), 1.5);
  const double Stt = 2.0 * (G2(rho) - G2(h));
  const double Sww = 2.0 / 3.0 * (G3(rho) - G3(h));
  const Vec2 v(-u.y(), u.x());
  // x = c + t u + w v; the segment is symmetric in w, so Sw = Stw = 0.
  const Vec2 s = St * u;
  Eigen::Matrix2d second = A * c * c.transpose() + c * s.transpose() + s * c.transpose() +
                           Stt * u * u.transpose() + Sww * v * v.transpose();
  m.A = A;
  m.Sx = A * c.x() + s.x();
  m.Sy = A * c.y() + s.y();
  m.Sxx = second(0, 0);
  m.Syy = second(1, 1);
  m.Sxy = second(0, 1);
  return m;
}

Moments2 polygonMoments(const std::vector<Vec2>& p) {
  Moments2 m;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % n];
    const double cr = a.x() * b.y() - b.x() * a.y();
    m.A += cr / 2.0;
    m.Sx += (a.x() + b.x()) * cr / 6.0;
    m.Sy += (a.y() + b.y()) * cr / 6.0;
    m.Sxx += (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) * cr / 12.0;
    m.Syy += (a.y() * a.y() + a.y() * b.y() + b.y() * b.y()) * cr / 12.0;
    m.Sxy += (a.x() * b.y() + 2 * a.x() * a.y() + 2 * b.x() * b.y() + b.x() * a.y()) * cr / 24.0;
  }
  return m;
}

Moments2 lensMoments(const Vec2& c1, const Vec2& c2, double rho) {
  const Vec2 d = c2 - c1;
  const double dist = d.norm();
  if (dist >= 2 * rho) return {};
  if (dist == 0) return discMoments(c1, rho);
  const Vec2 u = d / dist;
  Moments2 m = segmentMoments(c1, rho, u, dist / 2);
  m += segmentMoments(c2, rho, -u, dist / 2);
  return m;
}

namespace {
// Curvilinear triangle common to three equal discs on an equilateral triangle of circumradius a.
Moments2 tripleMoments(const std::array<Vec2, 3>& c, double rho) {
  const Vec2 g = (c[0] + c[1] + c[2]) / 3.0;
  const double a = (c[0] - g).norm();
  if (rho <= a) return {};
  std::array<Vec2, 3> P;  // P[k]: intersection of circles i, j (k is the third) nearest centre k
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const Vec2 mid = 0.5 * (c[i] + c[j]);
    const double half = 0.5 * (c[j] - c[i]).norm();
    const Vec2 w = (c[k] - mid).normalized();
    const double h = std::sqrt(std::max(0.0, (rho - half) * (rho + half)));
    P[k] = mid + h * w;
  }
  std::vector<Vec2> poly(P.begin(), P.end());
  Moments2 m = polygonMoments(poly);
  if (m.A < 0) {
    std::reverse(poly.begin(), poly.end());
    m = polygonMoments(poly);
  }
  for (int i = 0; i < 3; ++i) {
    // Disc i bounds the region along the chord through the two vertices on its circle,
    // P[(i+1)%3] and P[(i+2)%3], on the side facing the centroid.
    const Vec2 u = (g - c[i]).normalized();
    const double h = (P[(i + 1) % 3] - c[i]).dot(u);
    m += segmentMoments(c[i], rho, u, h);
  }
  return m;
}
}  // namespace

Moments2 equalDiscUnionMoments(const std::vector<Vec2>& c, double rho) {
  Moments2 m;
  if (rho <= 0) return m;
  for (const auto& ci : c) m += discMoments(ci, rho);
  for (size_t i = 0; i < c.size(); ++i)
    for (size_t j = i + 1; j < c.size(); ++j) m -= lensMoments(c[i], c[j], rho);
  if (c.size() == 3) m += tripleMoments({c[0], c[1], c[2]}, rho);
  return m;
}

namespace {
using Vec7 = Eigen::Matrix<double, 7, 1>;

// Double-exponential quadrature on [a, b]; integrand smooth inside, algebraic at the ends.
template <class F>
Vec7 tanhSinh(F&& f, double a, double b) {
  Vec7 sum = Vec7::Zero();
  if (!(b > a)) return sum;
  const double h = 1.0 / 64.0, tmax = 3.5;
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  for (int k = -static_cast<int>(tmax / h); k <= static_cast<int>(tmax / h); ++k) {
    const double t = k * h;
    const double u = 0.5 * M_PI * std::sinh(t);
    const double ch = std::cosh(u);
    const double w = half * 0.5 * M_PI * std::cosh(t) / (ch * ch);
    if (w < 1e-300) continue;
    const double x = mid + half * std::tanh(u);
    if (x <= a || x >= b) continue;
    sum += w * f(x);
  }
  return sum * h;
}
}  // namespace

UnionMoments3 coplanarEqualSphereUnion(const std::vector<Vec2>& c, double r) {
  if (c.empty() || c.size() > 3) throw ShapeError("sphere union: 1 to 3 spheres supported");
  if (c.size() == 3) {
    const double d01 = (c[1] - c[0]).norm(), d12 = (c[2] - c[1]).norm(), d20 = (c[0] - c[2]).norm();
    const double dm = std::max({d01, d12, d20});
    if (dm - std::min({d01, d12, d20}) > 1e-12 * dm)
      throw ShapeError("sphere union: three centres must form an equilateral triangle");
  }
  // Heights where the slice topology changes: lenses appear (rho = d/2), the triple region
  // appears (rho = circumradius). Integrate piecewise between them.
  std::vector<double> zs = {0.0, r};
  auto addBreak = [&](double rho_break) {
    if (rho_break > 0 && rho_break < r) zs.push_back(std::sqrt((r - rho_break) * (r + rho_break)));
  };
  for (size_t i = 0; i < c.size(); ++i)
    for (size_t j = i + 1; j < c.size(); ++j) addBreak(0.5 * (c[j] - c[i]).norm());
  if (c.size() == 3) addBreak((c[0] - (c[0] + c[1] + c[2]) / 3.0).norm());
  std::sort(zs.begin(), zs.end());
  auto slice = [&](double z) {
    const double rho = std::sqrt(std::max(0.0, (r - z) * (r + z)));
    const Moments2 m = equalDiscUnionMoments(c, rho);
    Vec7 v;
    v << m.A, m.Sx, m.Sy, m.Sxx, m.Syy, m.Sxy, z * z * m.A;
    return v;
  };
  Vec7 tot = Vec7::Zero();
  for (size_t i = 0; i + 1 < zs.size(); ++i) tot += tanhSinh(slice, zs[i], zs[i + 1]);
  tot *= 2.0;  // the union is symmetric about z = 0
  UnionMoments3 out;
  out.volume = tot[0];
  out.first = Vec3(tot[1], tot[2], 0.0);
  out.second << tot[3], tot[5], 0, tot[5], tot[4], 0, 0, 0, tot[6];
  return out;
}

}  // namespace interlock::detail
