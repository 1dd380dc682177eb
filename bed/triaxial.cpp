// SPDX-License-Identifier: GPL-3.0-or-later
#include "bed/triaxial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "bed/measure.hpp"
#include "shapes/util/clock.hpp"
#include "shapes/util/rng.hpp"

namespace interlock::bed {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

Vec3 inwardNormal(int k) {
  const int axis = k / 2;
  Vec3 n = Vec3::Zero();
  n[axis] = (k % 2 == 0) ? 1.0 : -1.0;
  return n;
}

laws::Material soilMaterial(const TriaxialSpec& s, double friction) {
  laws::Material m = s.material;
  m.E_Pa = 2 * s.shear_modulus_Pa * (1 + m.nu);
  m.friction = friction;
  return m;
}

double meanCoordination(const World& w) {
  const auto c = w.contactCounts();
  double sum = 0;
  for (int k : c) sum += k;
  return c.empty() ? 0.0 : sum / c.size();
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// TriaxialCell

TriaxialCell::TriaxialCell(World& w, const Vec3& lo, const Vec3& hi, int wall_material) : w_(w) {
  first_ = w.numPlanes();
  const char* names[6] = {"tri_x0", "tri_x1", "tri_y0", "tri_y1", "tri_z0", "tri_z1"};
  for (int k = 0; k < 6; ++k) {
    PlaneWall p;
    p.name = names[k];
    p.X.position_m = (k % 2 == 0) ? lo : hi;
    p.X.orientation = Quat::FromTwoVectors(Vec3::UnitZ(), inwardNormal(k));
    p.material = wall_material;
    w.addPlane(p);
  }
}

Vec3 TriaxialCell::size() const {
  Vec3 L;
  for (int a = 0; a < 3; ++a) L[a] = w_.plane(first_ + 2 * a + 1).X.position_m[a] - w_.plane(first_ + 2 * a).X.position_m[a];
  return L;
}

double TriaxialCell::wallStress(int k) const {
  const Vec3 L = size();
  const int a = k / 2;
  const double area = L.prod() / L[a];
  // The load is the force ON the wall; grains pushing it outward give a force along -n.
  return -w_.planeLoad(first_ + k).force.dot(inwardNormal(k)) / area;
}

Vec3 TriaxialCell::stress() const {
  Vec3 s;
  for (int a = 0; a < 3; ++a) s[a] = 0.5 * (wallStress(2 * a) + wallStress(2 * a + 1));
  return s;
}

void TriaxialCell::setInwardSpeed(int k, double v) { w_.plane(first_ + k).velocity = v * inwardNormal(k); }

void TriaxialCell::refreshContactScale() const {
  const auto& s = w_.state();
  if (s.size() == grains_seen_ && R_ > 0) return;
  grains_seen_ = s.size();
  double r = 0;
  for (double h : s.hertz_r) r += h;
  R_ = s.size() ? r / s.size() : 0;
  if (s.size())
    E_star_ = laws::PairParams::mix(w_.material(s.material[0]), w_.material(w_.plane(first_).material)).E_star;
}

double TriaxialCell::servoGain(int k, double alpha) const {
  refreshContactScale();
  const WallLoad& ld = w_.planeLoad(first_ + k);
  const double Fn = -ld.force.dot(inwardNormal(k));
  if (ld.contacts == 0 || !(Fn > 0) || !(R_ > 0) || !(E_star_ > 0)) return kInf;
  const double f = Fn / ld.contacts;  // mean contact force on the wall [N]
  // Hertz: f = 4/3 E* sqrt(R) delta^1.5, tangent stiffness S_n = 2 E* sqrt(R delta) [N/m].
  const double delta = std::pow(3 * f / (4 * E_star_ * std::sqrt(R_)), 2.0 / 3.0);
  const double kw = ld.contacts * 2 * E_star_ * std::sqrt(R_ * delta);
  const Vec3 L = size();
  const double area = L.prod() / L[k / 2];
  return alpha * area / (kw * w_.dt());
}

void TriaxialCell::servo(int k, double target, const ServoSettings& s) {
  const double G = servoGain(k, s.alpha);
  const double err = target - wallStress(k);  // > 0: under-stressed, move in
  const double vmax = s.max_speed_m_s;
  double v;
  if (std::isinf(G)) {
    v = err > 0 ? vmax : -vmax;  // no contacts: close in at the limit; no integral wind-up
  } else {
    if (s.integral_steps > 0) v_int_[k] = std::clamp(v_int_[k] + G * err / s.integral_steps, -vmax, vmax);
    v = G * err + v_int_[k];
  }
  setInwardSpeed(k, std::clamp(v, -vmax, vmax));
}

// ---------------------------------------------------------------------------------------------
// Spec

GrainSpec TriaxialSpec::defaultGrain() {
  GrainSpec g;
  g.kind = GrainKind::TriSphere;
  g.trisphere_spacing_ratio = 1.0;
  g.size.d_m = g.trisphereEquivalentDiameter(3.9e-3);  // the paper preset's grains
  return g;
}

double TriaxialSpec::strainRate() const {
  if (strain_rate_per_s > 0) return strain_rate_per_s;
  // I = rate d sqrt(rho / p)  =>  rate = I sqrt(p / rho) / d
  return inertial_number * std::sqrt(confining_Pa / material.density_kgm3) / grain.size.d_m;
}

void TriaxialSpec::validate(const std::string& where) const {
  grain.size.validate(where);
  auto need = [&](bool ok, const std::string& msg) {
    if (!ok) throw std::invalid_argument(where + ": " + msg);
  };
  need(grains >= 8 && grains <= 200000, "grains must be in [8, 200000]");
  need(friction >= 0 && prep_friction >= 0, "friction and prep_friction must be >= 0");
  need(confining_Pa > 0, "confining pressure must be > 0 Pa");
  need(strain_rate_per_s > 0 || inertial_number > 0, "give a strain rate > 0 or an inertial number > 0");
  need(max_strain > 0 && max_strain <= 0.5, "max_strain must be in (0, 0.5]");
  need(output_strain > 0 && output_strain <= max_strain / 5, "output_strain must be in (0, max_strain / 5]");
  need(iso_tolerance > 0 && iso_tolerance < 0.2, "iso_tolerance must be in (0, 0.2)");
  need(sigma3_tolerance > 0 && sigma3_tolerance <= 1, "sigma3_tolerance must be in (0, 1]");
  need(max_iso_time_s > 0 && max_settle_time_s > 0, "max_iso_time_s and max_settle_time_s must be > 0");
  need(servo.alpha > 0 && servo.alpha < 1, "servo alpha must be in (0, 1)");
  need(servo.integral_steps >= 0, "servo integral_steps must be >= 0");
  need(shear_modulus_Pa > 0 && material.density_kgm3 > 0, "shear modulus and density must be > 0");
  need(dt_safety > 0 && dt_safety <= 0.5, "dt_safety must be in (0, 0.5]");
  need(threads >= 1, "threads must be >= 1");
}

double mobilisedFrictionDeg(double s1, double s3) {
  if (!(s1 + s3 > 0)) return 0;
  return std::asin(std::clamp((s1 - s3) / (s1 + s3), -1.0, 1.0)) * 180 / M_PI;
}

// ---------------------------------------------------------------------------------------------
// Results

void summariseTriaxial(TriaxialResult& r, double max_strain) {
  const auto& c = r.curve;
  const int n = static_cast<int>(c.size());
  if (n == 0) return;
  // Peak of the curve smoothed over +-0.5 % axial strain (a running mean: single-interval stress
  // spikes of a small sample, a few grains rearranging, would otherwise set the peak).
  const double de = n > 1 ? (c[n - 1].axial_strain - c[0].axial_strain) / (n - 1) : max_strain;
  const int h = std::max(1, static_cast<int>(std::lround(0.005 / std::max(de, 1e-12))));
  int ipk = 0;
  double best = -kInf, best_ratio = 0;
  for (int i = 0; i < n; ++i) {
    double sp = 0, sr = 0;
    int m = 0;
    for (int j = std::max(0, i - h); j <= std::min(n - 1, i + h); ++j) sp += c[j].phi_deg, sr += c[j].stress_ratio, ++m;
    if (sp / m > best) best = sp / m, best_ratio = sr / m, ipk = i;
  }
  r.peak_phi_deg = best;
  r.peak_stress_ratio = best_ratio;
  r.peak_strain = c[ipk].axial_strain;
  // Residual: mean over the last 20 % of the strain range.
  double sp = 0, sr = 0;
  int m = 0;
  for (const auto& s : c)
    if (s.axial_strain >= 0.8 * max_strain) sp += s.phi_deg, sr += s.stress_ratio, ++m;
  if (m == 0) sp = c.back().phi_deg, sr = c.back().stress_ratio, m = 1;
  r.residual_phi_deg = sp / m;
  r.residual_stress_ratio = sr / m;
  // Dilatancy rate: least-squares slope of ev over e1 within +-1 % axial strain.
  double dmax = -kInf, at = 0;
  for (int i = 0; i < n; ++i) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int k = 0;
    for (int j = 0; j < n; ++j) {
      if (std::abs(c[j].axial_strain - c[i].axial_strain) > 0.01) continue;
      const double x = c[j].axial_strain, y = c[j].volumetric_strain;
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++k;
    }
    const double den = k * sxx - sx * sx;
    if (k < 3 || !(den > 0)) continue;
    const double D = -(k * sxy - sx * sy) / den;
    if (D > dmax) dmax = D, at = c[i].axial_strain;
  }
  if (std::isfinite(dmax)) {
    r.max_dilatancy_rate = dmax;
    r.max_dilatancy_deg = std::asin(std::clamp(dmax / (2 + dmax), -1.0, 1.0)) * 180 / M_PI;
    r.strain_at_max_dilatancy = at;
  }
}

// ---------------------------------------------------------------------------------------------
// The test

TriaxialResult runTriaxial(const TriaxialSpec& spec, const Progress& prog) {
  spec.validate("triaxial '" + spec.name + "'");
  const util::Stopwatch t_start;
  auto say = [&](const std::string& s) {
    if (prog.line) prog.line(s);
  };
  TriaxialResult R;
  R.shape = grainKindName(spec.grain.kind);
  R.grains = spec.grains;
  R.d_m = spec.grain.size.d_m;
  R.confining_Pa = spec.confining_Pa;
  R.friction = spec.friction;
  R.prep_friction = spec.prep_friction;
  R.strain_rate_per_s = spec.strainRate();
  R.inertial_number = R.strain_rate_per_s * R.d_m * std::sqrt(spec.material.density_kgm3 / spec.confining_Pa);
  const double p3 = spec.confining_Pa;

  // (a) Deposit and settle under gravity in a square box whose side makes a cube at packing 0.6.
  BedSpec bs;
  bs.name = spec.name;
  bs.grain = spec.grain;
  bs.material = spec.material;
  bs.shear_modulus_Pa = spec.shear_modulus_Pa;
  bs.wall_friction = 0;  // frictionless walls: material 0 of makeBedBox
  bs.settle_friction = spec.prep_friction;
  bs.dt_safety = spec.dt_safety;
  bs.max_settle_time_s = spec.max_settle_time_s;
  // At rest for the deposit: KE < 1e-4 M g d (ten times the bed's threshold). The isotropic stage
  // then loads the sample to sigma3, far above the gravity stress rho g H (~1 kPa here), and its
  // own convergence test is what makes the sample equilibrated; settling longer only costs time.
  bs.rest_energy = 1e-4;
  bs.seed = spec.seed;
  bs.threads = spec.threads;
  double vg = 0;
  for (double d : spec.grain.size.classDiameters()) vg += M_PI / 6 * d * d * d;
  vg /= spec.grain.size.classDiameters().size();
  const double side = std::cbrt(spec.grains * vg / 0.6);
  bs.length_m = bs.width_m = bs.depth_m = side;
  std::unique_ptr<World> w = makeBedBox(bs);
  const int grain_mat = w->addMaterial(soilMaterial(spec, spec.prep_friction));
  depositGrains(*w, bs, spec.grains, 0.0, grain_mat, spec.seed * 7919 + 17);
  {
    std::ostringstream os;
    os << "triaxial " << R.shape << ": " << spec.grains << " grains (d_eq " << R.d_m * 1e3 << " mm) in a " << side * 1e3
       << " mm square box, settling at friction " << spec.prep_friction << "; dt " << w->dt() << " s";
    say(os.str());
  }
  long steps = settle(*w, bs, prog);
  double solid = 0;
  for (int i = 0; i < static_cast<int>(w->state().size()); ++i) solid += grainVolume(*w, i);
  double top = 0;
  for (int i = 0; i < static_cast<int>(w->state().size()); ++i) top = std::max(top, grainTop(*w, i));
  R.settled_packing = solid / (side * side * top);

  // Copy into a world without gravity (WorldConfig's gravity is fixed at construction); the
  // deposit is at rest, so dropping its contact histories only resets tangential springs that
  // the isotropic stage reloads anyway.
  WorldConfig wc = w->config();
  wc.gravity = Vec3::Zero();
  wc.dt = w->dt();
  wc.threads = spec.threads;
  auto g = std::make_unique<World>(wc);
  for (int k = 0; k < w->numShapes(); ++k) g->addShape(w->shape(k));
  for (int k = 0; k < w->numMaterials(); ++k) g->addMaterial(w->material(k));
  {
    const auto& s = w->state();
    for (size_t i = 0; i < s.size(); ++i) {
      Pose X;
      X.position_m = s.x[i];
      X.orientation = s.q[i];
      g->addParticle(s.shape[i], s.material[i], X, s.v[i], s.omega(i));
    }
  }
  g->setTimeStep(w->dt());
  const double dt = g->dt();
  R.dt_s = dt;
  w.reset();
  R.prep_wall_s = t_start.seconds();
  TriaxialCell cell(*g, Vec3::Zero(), Vec3(side, side, top), 0);

  // Wall speed limits. Isotropic: a compression at 5x the shearing strain rate (quasi-static
  // still, I ~ 1e-2), enough to close the gaps of the settled deposit in a few percent strain.
  const double rate = R.strain_rate_per_s;
  ServoSettings iso_servo = spec.servo, lat_servo = spec.servo;
  if (!(spec.servo.max_speed_m_s > 0)) iso_servo.max_speed_m_s = 5 * rate * side;
  // Shearing, whatever cap the spec gives: a lateral wall must be able to follow the sample's
  // dilation. At a dilatancy rate D = -dev/de1 each moves out at (1 + D) / 2 x rate x L / 2
  // (rate x L / 2 at D = 1); the cap is at least 4x that, room for the servo to correct without
  // letting it run away. The spec's default cap (0.05 m/s) alone was below it for large samples:
  // 2,000 tri-spheres in a 77 mm cell at 1.44 /s (D 0.77) needed 0.049 m/s, the walls lagged,
  // and sigma3 rose to 131 kPa of 10.
  lat_servo.max_speed_m_s = std::max(lat_servo.max_speed_m_s, 2 * rate * side);

  // (b) Isotropic compression: all six walls servo-driven to sigma3 until every principal stress,
  // averaged over a check interval, is within the tolerance for three intervals in a row.
  const util::Stopwatch t_iso;
  const long check = std::max(100L, static_cast<long>(std::lround(1e-3 / dt)));  // >= 1 ms: a wave crossing
  auto isotropic = [&](const char* label) {
    const long max_steps = static_cast<long>(spec.max_iso_time_s / dt);
    long k = 0;
    int good = 0;
    double err = kInf;
    while (k < max_steps) {
      Vec3 acc = Vec3::Zero();
      for (long j = 0; j < check; ++j) {
        for (int wl = 0; wl < 6; ++wl) cell.servo(wl, p3, iso_servo);
        g->step(1);
        acc += cell.stress();
      }
      k += check;
      acc /= static_cast<double>(check);
      err = ((acc.array() - p3).abs() / p3).maxCoeff();
      good = err <= spec.iso_tolerance ? good + 1 : 0;
      if (good >= 3) break;
    }
    for (int wl = 0; wl < 6; ++wl) cell.setInwardSpeed(wl, 0);
    cell.resetServo();
    steps += k;
    std::ostringstream os;
    os << "  isotropic (" << label << "): " << k << " steps (" << k * dt << " s), stress error " << err * 100
       << " %, cell " << cell.size().transpose() * 1e3 << " mm" << (good >= 3 ? "" : "  NOT CONVERGED");
    say(os.str());
    return good >= 3;
  };
  isotropic("preparation friction");
  {
    laws::Material m = g->material(grain_mat);
    m.friction = spec.friction;
    g->setMaterial(grain_mat, m);
  }
  R.iso_reached = isotropic("test friction");
  R.iso_stress_error = ((cell.stress().array() - p3).abs() / p3).maxCoeff();
  R.iso_wall_s = t_iso.seconds();

  solid = 0;
  for (int i = 0; i < static_cast<int>(g->state().size()); ++i) solid += grainVolume(*g, i);
  const Vec3 L0 = cell.size();
  const double V0 = L0.prod(), H0 = L0.z();
  R.initial_size_m = L0;
  R.initial_packing = solid / V0;
  R.initial_coordination = meanCoordination(*g);

  // (c) Shearing: floor and lid each at rate H0 / 2 towards the middle; lateral walls at sigma3.
  const util::Stopwatch t_shear;
  const double v_axial = 0.5 * rate * H0;
  cell.setInwardSpeed(TriaxialCell::Z0, v_axial);
  cell.setInwardSpeed(TriaxialCell::Z1, v_axial);
  const double t0 = g->time();
  double e1 = 0, next = spec.output_strain;
  Vec3 acc = Vec3::Zero();
  long nacc = 0;
  double next_report = 0.1;
  while (e1 < spec.max_strain - 1e-12) {
    for (int wl = 0; wl < 4; ++wl) cell.servo(wl, p3, lat_servo);
    g->step(1);
    ++steps;
    acc += cell.stress();
    ++nacc;
    const Vec3 L = cell.size();
    e1 = (H0 - L.z()) / H0;
    if (e1 >= next - 1e-12) {
      const Vec3 s = acc / static_cast<double>(nacc);
      TriaxialSample S;
      S.axial_strain = e1;
      S.volumetric_strain = (V0 - L.prod()) / V0;
      S.sigma_x_Pa = s.x();
      S.sigma_y_Pa = s.y();
      S.sigma1_Pa = s.z();
      S.sigma3_Pa = 0.5 * (s.x() + s.y());
      S.stress_ratio = S.sigma3_Pa > 0 ? S.sigma1_Pa / S.sigma3_Pa : 0;
      S.phi_deg = mobilisedFrictionDeg(S.sigma1_Pa, S.sigma3_Pa);
      S.coordination = meanCoordination(*g);
      S.time_s = g->time() - t0;
      R.curve.push_back(S);
      R.sigma3_max_deviation = std::max(R.sigma3_max_deviation, std::abs(S.sigma3_Pa - p3) / p3);
      acc.setZero();
      nacc = 0;
      next += spec.output_strain;
      if (e1 >= next_report * spec.max_strain - 1e-12) {
        const double el = t_shear.seconds();
        std::ostringstream os;
        os << "  shear " << R.shape << ": e1 " << e1 * 100 << " %, ev " << S.volumetric_strain * 100 << " %, s1/s3 "
           << S.stress_ratio << ", phi " << S.phi_deg << " deg, s3 " << S.sigma3_Pa / 1e3 << " kPa ["
           << static_cast<int>(el) << " s, ~" << static_cast<int>(el * (spec.max_strain - e1) / std::max(e1, 1e-9))
           << " s left]";
        say(os.str());
        next_report += 0.1;
      }
    }
  }
  for (int wl = 0; wl < 6; ++wl) cell.setInwardSpeed(wl, 0);
  R.shear_wall_s = t_shear.seconds();
  R.sigma3_held = R.sigma3_max_deviation <= spec.sigma3_tolerance;
  if (!R.sigma3_held) {
    std::ostringstream os;
    os << "  shear " << grainKindName(spec.grain.kind) << ": sigma3 NOT HELD: it strayed "
       << 100 * R.sigma3_max_deviation << " % from " << p3 / 1e3 << " kPa (tolerance " << 100 * spec.sigma3_tolerance
       << " %): the lateral walls did not follow the sample; lower the strain rate (inertial_number) or check the servo";
    say(os.str());
  }
  R.steps = steps;
  R.simulated_s = steps * dt;
  R.wall_s = t_start.seconds();
  summariseTriaxial(R, spec.max_strain);
  return R;
}

}  // namespace interlock::bed
