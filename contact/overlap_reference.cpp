// SPDX-License-Identifier: GPL-3.0-or-later
// Reference depth of curved convex pairs by direct minimisation of the projected overlap
// (contact/convex_body.hpp). Slow (thousands of support calls a pair): for the scorecard, the
// seeded scenes and tests, never for the pair loop.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "contact/convex_body.hpp"

namespace interlock::detail {

namespace {
// One projected-gradient descent of the overlap f(n) = n . (s_A(n) - s_B(-n)) on the unit sphere.
// By the envelope theorem the gradient of f on the sphere is the tangential part of
// w = s_A(n) - s_B(-n): the minimum translation direction is where w is parallel to n.
std::pair<double, Vec3> descend(const ConvexBody& A, const ConvexBody& B, Vec3 n) {
  const Vec3 o = A.p;
  auto w_of = [&](const Vec3& m) { return Vec3(A.support(m, o) - B.support(-m, o)); };
  Vec3 w = w_of(n);
  double f = n.dot(w);
  // Newton steps in the tangent plane (the Hessian from differences of the exact gradient):
  // quadratic convergence on two smooth bodies, a few steps from last step's normal. A step that
  // does not lower f is halved, then abandoned (returns false: no curvature to use, or a kink).
  auto newton = [&]() {
    bool converged = false;
    for (int it = 0; it < 20; ++it) {
      const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
      const double wn = w.norm();
      if (!(wn > 0)) break;
      const Eigen::Vector2d g(w.dot(t1), w.dot(t2));
      if (g.norm() <= 1e-15 * wn) {
        converged = true;
        break;
      }
      const double h = 1e-7;
      Eigen::Matrix2d H;
      for (int j = 0; j < 2; ++j) {
        const Vec3 m = (n + h * (j ? t2 : t1)).normalized();
        const Vec3 wm = w_of(m);
        H(0, j) = (wm.dot(t1) - g(0)) / h, H(1, j) = (wm.dot(t2) - g(1)) / h;
      }
      H = 0.5 * (H + H.transpose()).eval();
      Eigen::Vector2d d = -H.ldlt().solve(g);
      if (!d.allFinite() || g.dot(d) >= 0) break;
      bool improved = false;
      for (int k = 0; k < 8 && !improved; ++k, d *= 0.5) {
        const Vec3 m = (n + d(0) * t1 + d(1) * t2).normalized();
        const Vec3 wm = w_of(m);
        const double fm = m.dot(wm);
        if (fm < f) n = m, w = wm, f = fm, improved = true;
      }
      if (!improved) {
        // No lower f along Newton's step: at the minimum to rounding (f is flat to 1e-16 there
        // within ~1e-8 rad, and an angle error of 1e-6 rad moves the depth by ~1e-12 of it), or
        // not in a smooth valley.
        converged = g.norm() <= 1e-6 * wn;
        break;
      }
    }
    return converged;
  };
  // Projected gradient descent with an adaptive step: slow (linear in a narrow valley) but sure,
  // for starts far from the minimum and for kinks, where Newton gives up.
  auto gradient = [&]() {
    double alpha = 1;
    for (int it = 0; it < 60 && alpha > 1e-12; ++it) {
      const Vec3 g = w - w.dot(n) * n;
      const double wn = w.norm();
      if (!(wn > 0) || g.norm() <= 1e-14 * wn) break;
      const Vec3 m = (n - alpha * g / wn).normalized();
      const Vec3 wm = w_of(m);
      const double fm = m.dot(wm);
      if (fm < f) {
        n = m, w = wm, f = fm;
        alpha = std::min(1.0, 2 * alpha);
      } else {
        alpha *= 0.5;
      }
    }
  };
  auto smooth = [&]() {
    if (newton()) return;
    gradient();
    newton();
  };
  // A polytope's support is kinked where two of its vertices tie (the grain against an edge): the
  // descent zigzags across that edge's arc and stalls short of the minimum. With two vertices
  // tied the minimum lies on the great circle normal to their edge: a golden-section search along
  // it moves on, and the smooth phase follows again, until neither gains.
  auto kink = [&]() {
    bool gained = false;
    for (const ConvexBody* P : {&A, &B}) {
      if (!isPolytopeKind(P->kind)) continue;
      const double sign = P == &A ? 1.0 : -1.0;  // A's support is taken along n, B's along -n
      const Vec3 d_B = P->R.transpose() * (sign * n);
      // The polytope's vertices in place (this runs in the pair loop: no copy).
      const Vec3* vb = nullptr;
      size_t nv = 0;
      if (P->kind == ShapeKind::Polyhedron) {
        const auto& V = static_cast<const ConvexPolyhedron*>(P->shape)->vertices();
        vb = V.data(), nv = V.size();
      } else {
        vb = static_cast<const Triangle*>(P->shape)->v.data(), nv = 3;
      }
      const Vec3* ve = vb + nv;
      double top = -1e300;
      for (const Vec3* v = vb; v != ve; ++v) top = std::max(top, d_B.dot(*v));
      std::vector<Vec3> tied;
      const double tie = 1e-7 * P->boundingRadius();
      for (const Vec3* v = vb; v != ve; ++v)
        if (top - d_B.dot(*v) <= tie) tied.push_back(*v);
      if (tied.size() != 2) continue;
      const Vec3 e = (P->R * (tied[0] - tied[1])).normalized();
      const Vec3 u = (n - n.dot(e) * e).normalized(), b = e.cross(u);
      auto phi = [&](double th) {
        const Vec3 m = std::cos(th) * u + std::sin(th) * b;
        return m.dot(w_of(m));
      };
      const double g = 0.5 * (std::sqrt(5.0) - 1);
      double lo = -0.3, hi = 0.3, x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = phi(x1), f2 = phi(x2);
      for (int it = 0; it < 80; ++it) {
        if (f1 < f2) hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = phi(x1);
        else lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = phi(x2);
      }
      const double th = 0.5 * (lo + hi);
      const Vec3 m = std::cos(th) * u + std::sin(th) * b;
      const Vec3 wm = w_of(m);
      if (m.dot(wm) < f) n = m, w = wm, f = m.dot(wm), gained = true;
    }
    return gained;
  };
  smooth();
  for (int round = 0; round < 8 && f >= 0 && kink(); ++round) smooth();
  return {f, n};
}

void faceNormals(const ConvexBody& X, double sign, std::vector<Vec3>& out) {
  if (X.kind == ShapeKind::Polyhedron)
    for (const auto& n : static_cast<const ConvexPolyhedron*>(X.shape)->faceNormals()) out.push_back(sign * (X.R * n));
  if (X.kind == ShapeKind::Triangle) {
    const Vec3 n = X.R * static_cast<const Triangle*>(X.shape)->normal();
    out.push_back(n), out.push_back(-n);
  }
}

// The cheap directions every curved query tries first, in this order: the centre line, prev_dir
// (if non-zero), A's face normals, B's (negated). Appended to out.
void candidateDirections(const ConvexBody& A, const ConvexBody& B, const Vec3& prev_dir, std::vector<Vec3>& out) {
  const Vec3 centre = B.p - A.p;
  if (centre.norm() > 0) out.push_back(centre.normalized());
  if (prev_dir.squaredNorm() > 0) out.push_back(prev_dir.normalized());
  faceNormals(A, 1.0, out);
  faceNormals(B, -1.0, out);
}
}  // namespace

OverlapMinimum minimumProjectedOverlap(const ConvexBody& A, const ConvexBody& B) {
  auto f = [&](const Vec3& n) { return projectedOverlap(A, B, n); };
  std::vector<std::pair<double, Vec3>> cand;
  auto consider = [&](const Vec3& n) {
    cand.emplace_back(f(n), n);
    return cand.back().first < 0;
  };
  // Candidates: the centre line, the polytopes' face normals (an ellipsoid resting on a face has
  // its minimum exactly there, on a kink of the overlap function that sampling never hits), and
  // a Fibonacci sphere (near-uniform, no clustering at the poles). Any negative overlap is a
  // separating direction: the pair does not touch.
  std::vector<Vec3> first;
  candidateDirections(A, B, Vec3::Zero(), first);
  for (const auto& n : first)
    if (consider(n)) return {cand.back().first, cand.back().second};
  const int kDirs = 600;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < kDirs; ++i) {
    const double z = 1 - (2 * i + 1.0) / kDirs, r = std::sqrt(1 - z * z), phi = golden * i;
    if (consider(Vec3(r * std::cos(phi), r * std::sin(phi), z))) return {cand.back().first, cand.back().second};
  }
  const int starts = std::min<int>(8, cand.size());
  std::partial_sort(cand.begin(), cand.begin() + starts, cand.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  OverlapMinimum best{cand[0].first, cand[0].second};
  for (int s = 0; s < starts; ++s) {
    // Gradient descent, then a pattern search in the tangent plane with eight directions (45
    // degrees apart: a kinked valley of a polytope's support is not missed for lack of an
    // aligned step) down to 1e-12 rad.
    auto [fn, n] = descend(A, B, cand[s].second);
    if (fn < 0) return {fn, n};
    for (double h = 0.05; h > 1e-12;) {
      const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
      bool moved = false;
      for (int k = 0; k < 8 && !moved; ++k) {
        const double a = k * M_PI / 4;
        const Vec3 m = (n + h * (std::cos(a) * t1 + std::sin(a) * t2)).normalized();
        const double fm = f(m);
        if (fm < fn) n = m, fn = fm, moved = true;
      }
      if (fn < 0) return {fn, n};
      if (!moved) h *= 0.5;
    }
    if (fn < best.overlap) best = {fn, n};
  }
  return best;
}

bool findSeparatingDirection(const ConvexBody& A, const ConvexBody& B, const Vec3& prev_dir, Vec3& n) {
  std::vector<Vec3> cand;
  candidateDirections(A, B, prev_dir, cand);
  for (const auto& m : cand)
    if (projectedOverlap(A, B, m) < 0) {
      n = m;
      return true;
    }
  return false;
}

bool refineCurvedContact(const ConvexBody& A, const ConvexBody& B, const Vec3& prev_dir, Contact& c) {
  std::vector<Vec3> cand{c.normal};
  candidateDirections(A, B, prev_dir, cand);
  // The two best starts, then descent from each.
  double f1 = 1e300, f2 = 1e300;
  Vec3 n1 = c.normal, n2 = c.normal;
  for (const auto& n : cand) {
    const double f = projectedOverlap(A, B, n);
    if (f < 0) {  // a separating direction: no contact
      c.normal = n;
      return false;
    }
    if (f < f1) f2 = f1, n2 = n1, f1 = f, n1 = n;
    else if (f < f2) f2 = f, n2 = n;
  }
  auto best = descend(A, B, n1);
  // A second start only for a new contact: with last step's normal the valley is known.
  if (f2 < 1e300 && prev_dir.squaredNorm() == 0) {
    const auto second = descend(A, B, n2);
    if (second.first < best.first) best = second;
  }
  if (best.first < 0) {
    c.normal = best.second;
    return false;
  }
  const Vec3& n = best.second;
  c.normal = n;
  c.depth_m = best.first;
  // Mid-depth from the deepest point of a strictly convex side (unique, where a polytope's support
  // along a face normal is any point of that face).
  c.point_m = !isPolytopeKind(A.kind) ? Vec3(A.support(n, Vec3::Zero()) - 0.5 * c.depth_m * n)
                                      : Vec3(B.support(-n, Vec3::Zero()) + 0.5 * c.depth_m * n);
  return true;
}

}  // namespace interlock::detail
