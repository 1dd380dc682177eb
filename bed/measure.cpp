// SPDX-License-Identifier: GPL-3.0-or-later
#include "bed/measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shapes/grain.hpp"

namespace interlock::bed {

namespace {
const AnyShape& shapeOf(const World& w, int i) { return w.shape(w.state().shape[i]); }
}  // namespace

double grainVolume(const World& w, int i) {
  return visitGrain(shapeOf(w, i), 0.0, [](const auto& g) { return g.volume(); });  // walls hold no grain volume
}

double grainEquivalentDiameter(const World& w, int i) {
  return std::cbrt(6.0 * grainVolume(w, i) / M_PI);
}

bool grainContains(const World& w, int i, const Vec3& p_W) {
  const auto& s = w.state();
  const Vec3 d_W = p_W - s.x[i];
  return visitGrain(shapeOf(w, i), false, [&](const auto& g) { return holds(g, d_W, s.q[i]); });
}

double grainTop(const World& w, int i) {
  const auto& s = w.state();
  return visitGrain(shapeOf(w, i), s.x[i].z(), [&](const auto& g) { return topZ(g, s.x[i], s.q[i]); });
}

double grainTopAt(const World& w, int i, double x, double y) {
  const auto& s = w.state();
  return visitGrain(shapeOf(w, i), -std::numeric_limits<double>::infinity(),
                    [&](const auto& g) { return topZAt(g, s.x[i], s.q[i], x, y); });
}

double packingByCentres(const World& w, const Box3& win) {
  const auto& s = w.state();
  double solid = 0;
  for (int i = 0; i < static_cast<int>(s.size()); ++i) {
    const Vec3& x = s.x[i];
    if ((x.array() >= win.lo.array()).all() && (x.array() < win.hi.array()).all()) solid += grainVolume(w, i);
  }
  return solid / win.volume();
}

GrainLocator::GrainLocator(const World& w, const Box3& win) : w_(w) {
  const auto& s = w.state();
  double rmax = 0;
  for (double r : s.bound_r) rmax = std::max(rmax, r);
  h_ = std::max(2 * rmax, 1e-12);
  lo_ = win.lo - Vec3::Constant(rmax);
  const Vec3 hi = win.hi + Vec3::Constant(rmax);
  dims_ = (((hi - lo_) / h_).array().floor().cast<int>() + 1).max(1);
  const long ncell = static_cast<long>(dims_.x()) * dims_.y() * dims_.z();
  start_.assign(ncell + 1, 0);
  std::vector<long> cid(s.size(), -1);
  for (size_t i = 0; i < s.size(); ++i) {
    const Eigen::Array3i c = ((s.x[i] - lo_) / h_).array().floor().cast<int>();
    if ((c < 0).any() || (c >= dims_).any()) continue;
    cid[i] = lin(c);
    ++start_[cid[i] + 1];
  }
  for (long c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[ncell]);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < s.size(); ++i)
    if (cid[i] >= 0) items_[fill[cid[i]]++] = static_cast<int>(i);
}

long GrainLocator::lin(const Eigen::Array3i& c) const {
  return (static_cast<long>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
}

int GrainLocator::find(const Vec3& p) const {
  const Eigen::Array3i c = ((p - lo_) / h_).array().floor().cast<int>();
  int best = -1;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Array3i d = c + Eigen::Array3i(dx, dy, dz);
        if ((d < 0).any() || (d >= dims_).any()) continue;
        const long cc = lin(d);
        for (int k = start_[cc]; k < start_[cc + 1]; ++k)
          if ((best < 0 || items_[k] < best) && grainContains(w_, items_[k], p)) best = items_[k];
      }
  return best;
}

double packingBySampling(const World& w, const Box3& win, double spacing) {
  if (!win.valid()) return std::numeric_limits<double>::quiet_NaN();
  const GrainLocator g(w, win);
  const Eigen::Array3i n = ((win.hi - win.lo) / spacing).array().ceil().cast<int>().max(1);
  const Vec3 step = (win.hi - win.lo).array() / n.cast<double>();
  long in = 0;
  // Midpoint grid: each point stands for an equal cell of the window.
#pragma omp parallel for reduction(+ : in) schedule(static)
  for (int iz = 0; iz < n.z(); ++iz)
    for (int iy = 0; iy < n.y(); ++iy)
      for (int ix = 0; ix < n.x(); ++ix) {
        const Vec3 p = win.lo + Vec3((ix + 0.5) * step.x(), (iy + 0.5) * step.y(), (iz + 0.5) * step.z());
        in += g.find(p) >= 0;
      }
  return static_cast<double>(in) / (static_cast<double>(n.x()) * n.y() * n.z());
}

std::vector<ProfileBin> packingProfile(const World& w, const Box3& region, int bins, double spacing) {
  std::vector<ProfileBin> out;
  const double dz = (region.hi.z() - region.lo.z()) / bins;
  for (int b = 0; b < bins; ++b) {
    Box3 slab = region;
    slab.lo.z() = region.lo.z() + b * dz;
    slab.hi.z() = slab.lo.z() + dz;
    out.push_back({slab.lo.z(), slab.hi.z(), packingBySampling(w, slab, spacing)});
  }
  return out;
}

double HeightMap::at(double x, double y) const {
  const double fx = std::clamp((x - x0) / (x1 - x0) * nx - 0.5, 0.0, nx - 1.0);
  const double fy = std::clamp((y - y0) / (y1 - y0) * ny - 0.5, 0.0, ny - 1.0);
  const int ix = std::min(static_cast<int>(fx), nx - 2 < 0 ? 0 : nx - 2);
  const int iy = std::min(static_cast<int>(fy), ny - 2 < 0 ? 0 : ny - 2);
  const int jx = std::min(ix + 1, nx - 1), jy = std::min(iy + 1, ny - 1);
  const double ax = fx - ix, ay = fy - iy;
  auto Z = [&](int i, int j) { return z[j * nx + i]; };
  return (1 - ay) * ((1 - ax) * Z(ix, iy) + ax * Z(jx, iy)) + ay * ((1 - ax) * Z(ix, jy) + ax * Z(jx, jy));
}

double HeightMap::mean() const {
  double s = 0;
  for (double v : z) s += v;
  return s / z.size();
}

double HeightMap::stddev() const {
  const double m = mean();
  double s = 0;
  for (double v : z) s += (v - m) * (v - m);
  return std::sqrt(s / z.size());
}

double HeightMap::meanIn(double xa, double xb, double ya, double yb) const {
  double s = 0;
  int n = 0;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double x = x0 + (ix + 0.5) * (x1 - x0) / nx, y = y0 + (iy + 0.5) * (y1 - y0) / ny;
      if (x >= xa && x <= xb && y >= ya && y <= yb) s += z[iy * nx + ix], ++n;
    }
  return n ? s / n : std::numeric_limits<double>::quiet_NaN();
}

HeightMap heightMap(const World& w, double x0, double x1, double y0, double y1, int nx, int ny) {
  HeightMap H{x0, x1, y0, y1, nx, ny, std::vector<double>(static_cast<size_t>(nx) * ny, -std::numeric_limits<double>::infinity())};
  const auto& s = w.state();
  const double cx = (x1 - x0) / nx, cy = (y1 - y0) / ny;
  for (int i = 0; i < static_cast<int>(s.size()); ++i) {
    const double r = s.bound_r[i];
    const int ix0 = std::max(0, static_cast<int>(std::floor((s.x[i].x() - r - x0) / cx - 0.5)));
    const int ix1 = std::min(nx - 1, static_cast<int>(std::ceil((s.x[i].x() + r - x0) / cx - 0.5)));
    const int iy0 = std::max(0, static_cast<int>(std::floor((s.x[i].y() - r - y0) / cy - 0.5)));
    const int iy1 = std::min(ny - 1, static_cast<int>(std::ceil((s.x[i].y() + r - y0) / cy - 0.5)));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        double& z = H.z[iy * nx + ix];
        z = std::max(z, grainTopAt(w, i, x0 + (ix + 0.5) * cx, y0 + (iy + 0.5) * cy));
      }
  }
  // Fill empty cells from filled neighbours (cells finer than a grain are often empty).
  for (int pass = 0; pass < nx + ny; ++pass) {
    bool any_empty = false;
    std::vector<double> next = H.z;
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        if (std::isfinite(H.z[iy * nx + ix])) continue;
        double sum = 0;
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int jx = ix + dx, jy = iy + dy;
            if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
            const double v = H.z[jy * nx + jx];
            if (std::isfinite(v)) sum += v, ++n;
          }
        if (n) next[iy * nx + ix] = sum / n;
        else any_empty = true;
      }
    H.z = std::move(next);
    if (!any_empty) break;
  }
  for (double& v : H.z)
    if (!std::isfinite(v)) v = std::numeric_limits<double>::quiet_NaN();
  return H;
}

double coordinationNumber(const World& w, const Box3& win) {
  const auto c = w.contactCounts();
  const auto& s = w.state();
  long sum = 0, n = 0;
  for (int i = 0; i < static_cast<int>(s.size()); ++i)
    if ((s.x[i].array() >= win.lo.array()).all() && (s.x[i].array() < win.hi.array()).all()) sum += c[i], ++n;
  return n ? static_cast<double>(sum) / n : 0.0;
}

}  // namespace interlock::bed
