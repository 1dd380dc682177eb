// SPDX-License-Identifier: GPL-3.0-or-later
#include "contact/scorecard.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include "contact/analytic.hpp"
#include "contact/convex_body.hpp"

namespace interlock {

namespace {
using scenes::PairCase;
using scenes::PairType;

constexpr double kBand = 1e-9;  // touching band, fraction of grain size

struct Ref {
  Manifold m;
  bool ambiguous = false;
};

bool polyType(PairType t) { return t == PairType::PolyPoly || t == PairType::PolyTriangle; }
bool ellipsoidType(PairType t) {
  return t == PairType::EllipsoidEllipsoid || t == PairType::EllipsoidPoly || t == PairType::EllipsoidTriangle;
}

// Signed overlap along the best separating axis (exact SAT quantity; < 0 means separated).
double satSigned(const PairCase& pc) {
  const detail::ConvexBody A(pc.a.ref(), pc.Xa), B(pc.b.ref(), pc.Xb);
  Contact c;
  bool hit = false;
  detail::satConvex(A, B, c, hit);
  if (hit) return c.depth_m;
  // Separated: the largest gap over all candidate axes, recomputed.
  double best = -1e300;
  auto axes = [&](const detail::ConvexBody& X, std::vector<Vec3>& out) {
    if (X.kind == ShapeKind::Polyhedron)
      for (const auto& n : static_cast<const ConvexPolyhedron*>(X.shape)->faceNormals())
        out.push_back(X.R * n);
    else
      out.push_back(X.R * static_cast<const Triangle*>(X.shape)->normal());
  };
  std::vector<Vec3> ax;
  axes(A, ax);
  axes(B, ax);
  for (const auto& n : ax)
    for (int s = -1; s <= 1; s += 2) best = std::max(best, -detail::projectedOverlap(A, B, s * n));
  return -best;
}

Ref reference(const PairCase& pc) {
  Ref r;
  if (ellipsoidType(pc.type)) {
    // No closed form and no exact SAT: the direct minimisation of the projected overlap.
    const detail::ConvexBody A(pc.a.ref(), pc.Xa), B(pc.b.ref(), pc.Xb);
    const auto mo = detail::minimumProjectedOverlap(A, B);
    // Ellipsoid and triangle: the decision is exact (a shallow overlap can hide from the search).
    const bool hit = pc.type == PairType::EllipsoidTriangle
                         ? analytic::ellipsoidTriangleOverlap(pc.a.ref().as<Ellipsoid>(), pc.Xa, pc.b.ref().as<Triangle>(), pc.Xb)
                         : mo.overlap >= 0;
    if (hit) {
      Contact c;
      c.normal = mo.n, c.depth_m = std::max(0.0, mo.overlap), c.point_m = Vec3::Zero();
      r.m.push(c);
    }
    r.ambiguous = std::abs(mo.overlap) < kBand * pc.size_m;
    return r;
  }
  NarrowphaseOptions o;
  o.backend = Backend::Sat;
  o.analytic = true;
  collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, o, r.m);
  const double band = kBand * pc.size_m;
  if (polyType(pc.type)) {
    const double s = satSigned(pc);
    r.ambiguous = std::abs(s) < band;
  } else {
    // Spheres: the decision flips within the band iff a slightly smaller / larger sphere
    // decides differently.
    auto inflate = [&](double f) -> int {
      Manifold m;
      if (pc.a.kind() == ShapeKind::Sphere) {
        const Sphere s(pc.a.ref().as<Sphere>().radius_m + f * band);
        collide(ShapeRef(s), pc.Xa, pc.b.ref(), pc.Xb, o, m);
      } else {
        const auto& T = pc.a.ref().as<TriSphere>();
        const TriSphere t(T.subRadius() + f * band, T.spacing());
        collide(ShapeRef(t), pc.Xa, pc.b.ref(), pc.Xb, o, m);
      }
      return m.n;
    };
    r.ambiguous = inflate(+1) != inflate(-1);
  }
  return r;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * v.size())) - (p > 0));
  return v[k];
}
}  // namespace

std::vector<ScoreRow> runScorecard(const ScorecardConfig& cfg) {
  std::map<PairType, std::vector<PairCase>> cases;
  scenes::RandomPairConfig rc;
  rc.seed = cfg.seed;
  for (PairType t : cfg.types) cases[t] = scenes::randomPairs(t, cfg.pairs_per_type, rc);
  if (cfg.hard_cases)
    for (auto& h : scenes::hardCases())
      if (cases.count(h.type)) cases[h.type].push_back(h);
  std::map<PairType, std::vector<Ref>> refs;
  for (auto& [t, v] : cases)
    for (const auto& pc : v) refs[t].push_back(reference(pc));

  std::vector<ScoreRow> rows;
  for (Backend b : cfg.backends) {
    for (PairType t : cfg.types) {
      ScoreRow row;
      row.backend = backendName(b);
      row.pair_type = scenes::pairTypeName(t);
      if (b == Backend::Sat && !polyType(t)) {
        row.supported = false;  // SAT is exact for polytopes only; spheres are curved
        rows.push_back(row);
        continue;
      }
      std::vector<double> derr, nerr;
      const auto& cs = cases[t];
      const long fb0 = narrowphaseCounters().epa_fallbacks;
      for (size_t i = 0; i < cs.size(); ++i) {
        const PairCase& pc = cs[i];
        const Ref& ref = refs[t][i];
        NarrowphaseOptions o;
        o.backend = b;
        o.analytic = false;
        Vec3 certificate = Vec3::Zero();  // where the backend leaves its separating direction
        if (ellipsoidType(t)) o.warm_dir = &certificate;
        Manifold m;
        Status st;
        try {
          st = collide(pc.a.ref(), pc.Xa, pc.b.ref(), pc.Xb, o, m);
        } catch (const std::exception&) {
          st = Status::Exception;
        }
        ++row.pairs;
        if (ref.ambiguous) ++row.ambiguous;
        auto note = [&](const std::string& what) {
          if (row.failure_examples.size() < 5)
            row.failure_examples.push_back(pc.tag + " #" + std::to_string(i) + ": " + what);
        };
        if (st != Status::Ok) {
          ++row.failures;
          note(statusName(st));
          continue;
        }
        if (ellipsoidType(t)) {
          // Curved pairs, scored one-sidedly against certificates: any direction's projected
          // overlap bounds the depth from above, and a negative one proves separation. The
          // reference (the best of 600+ directions, each refined) is such a bound, so a backend
          // depth above it by more than 1 % is an error, one below it is not (the backend found
          // a better direction than the search). A contact the reference proves separated, or a
          // "no contact" the backend cannot back with a separating direction while the reference
          // sees overlap, is a wrong decision.
          const detail::ConvexBody A(pc.a.ref(), pc.Xa), B(pc.b.ref(), pc.Xb);
          const bool ref_hit = ref.m.n > 0;
          if (m.n == 0) {
            const bool certified = certificate.squaredNorm() > 0 && detail::projectedOverlap(A, B, certificate.normalized()) < 0;
            if (ref_hit && !certified && !ref.ambiguous) {
              ++row.wrong_decisions;
              note("missed contact (no separating direction; reference depth " + std::to_string(ref.m.c[0].depth_m / pc.size_m) + " of the size)");
            }
            continue;
          }
          if (!ref_hit) {
            if (!ref.ambiguous) {
              ++row.wrong_decisions;
              note("false contact (the reference found a separating direction)");
            }
            continue;
          }
          const Contact& cb = m.c[0];
          const double dref = ref.m.c[0].depth_m, d = cb.depth_m;
          // The backend's depth must be the overlap along its own normal (else it is no bound).
          const double own = detail::projectedOverlap(A, B, cb.normal);
          const double err = std::max(std::abs(own - d), d - dref);
          const double rel = std::max(0.0, dref > 1e-6 * pc.size_m ? err / dref : err / pc.size_m);
          derr.push_back(rel);
          if (err > 0.01 * dref + kBand * pc.size_m) {
            ++row.depth_over_tol;
            note("depth " + std::to_string(d) + " vs " + std::to_string(dref) + " (own normal: " + std::to_string(own) + ")");
          }
          nerr.push_back(own <= dref * (1 + 1e-9) + 1e-12 * pc.size_m
                             ? 0.0
                             : std::acos(std::clamp(cb.normal.dot(ref.m.c[0].normal), -1.0, 1.0)) * 180 / M_PI);
          continue;
        }
        // Match sub-contacts by sub-body (tri-sphere: the sphere index).
        for (int s = 0; s < 3; ++s) {
          const Contact *cr = nullptr, *cb = nullptr;
          for (int k = 0; k < ref.m.n; ++k)
            if (ref.m.c[k].sub_a == s) cr = &ref.m.c[k];
          for (int k = 0; k < m.n; ++k)
            if (m.c[k].sub_a == s) cb = &m.c[k];
          if (!cr && !cb) continue;
          if (!cr != !cb) {
            if (!ref.ambiguous) {
              ++row.wrong_decisions;
              note(cr ? "missed contact" : "false contact");
            }
            continue;
          }
          const double dref = cr->depth_m, d = cb->depth_m;
          const double err = std::abs(d - dref);
          const double rel = dref > 1e-6 * pc.size_m ? err / dref : err / pc.size_m;
          derr.push_back(rel);
          if (err > 0.01 * dref + kBand * pc.size_m) {
            ++row.depth_over_tol;
            note("depth " + std::to_string(d) + " vs " + std::to_string(dref));
          }
          // Normal: zero error when the backend's normal is itself a minimum-translation
          // direction (ties: face-face, cube diagonal), else the angle to the reference.
          double ang = std::acos(std::clamp(cb->normal.dot(cr->normal), -1.0, 1.0)) * 180 / M_PI;
          if (t != PairType::TriSpherePoly && ang > 0) {
            const detail::ConvexBody A(pc.a.ref(), pc.Xa), B(pc.b.ref(), pc.Xb);
            const double ov = detail::projectedOverlap(A, B, cb->normal);
            if (ov <= dref * (1 + 1e-9) + 1e-12 * pc.size_m) ang = 0;
          }
          nerr.push_back(ang);
        }
      }
      row.fallbacks = narrowphaseCounters().epa_fallbacks - fb0;
      row.depth_err_p50 = percentile(derr, 0.5);
      row.depth_err_p99 = percentile(derr, 0.99);
      row.depth_err_max = derr.empty() ? 0 : *std::max_element(derr.begin(), derr.end());
      row.normal_err_p50 = percentile(nerr, 0.5);
      row.normal_err_p99 = percentile(nerr, 0.99);
      row.normal_err_max = nerr.empty() ? 0 : *std::max_element(nerr.begin(), nerr.end());
      rows.push_back(row);
    }
  }
  return rows;
}

void printScorecard(const std::vector<ScoreRow>& rows, std::ostream& os) {
  os << std::left << std::setw(17) << "backend" << std::setw(17) << "pair type" << std::right
     << std::setw(6) << "pairs" << std::setw(6) << "fail" << std::setw(7) << "wrong"
     << std::setw(6) << "amb" << std::setw(7) << ">1%" << std::setw(7) << "fallbk" << std::setw(11) << "depth p50"
     << std::setw(11) << "depth p99" << std::setw(11) << "depth max" << std::setw(10)
     << "n p99 deg" << std::setw(10) << "n max deg" << "\n";
  for (const auto& r : rows) {
    os << std::left << std::setw(17) << r.backend << std::setw(17) << r.pair_type << std::right;
    if (!r.supported) {
      os << "  n/a (exact for polytopes only)\n";
      continue;
    }
    os << std::setw(6) << r.pairs << std::setw(6) << r.failures << std::setw(7)
       << r.wrong_decisions << std::setw(6) << r.ambiguous << std::setw(7) << r.depth_over_tol << std::setw(7) << r.fallbacks
       << std::scientific << std::setprecision(2) << std::setw(11) << r.depth_err_p50
       << std::setw(11) << r.depth_err_p99 << std::setw(11) << r.depth_err_max << std::fixed
       << std::setprecision(3) << std::setw(10) << r.normal_err_p99 << std::setw(10)
       << r.normal_err_max << "\n";
    os.unsetf(std::ios::floatfield);
  }
}

}  // namespace interlock
