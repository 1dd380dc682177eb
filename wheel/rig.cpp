// SPDX-License-Identifier: GPL-3.0-or-later
#include "wheel/rig.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "bed/bedfile.hpp"
#include "wheel/series_stats.hpp"

namespace interlock::wheel {

void RigParams::validate(const std::string& where) const {
  auto need = [&](bool ok, const std::string& m) {
    if (!ok) throw std::invalid_argument(where + ": " + m);
  };
  geometry.validate(where);
  need(slip > -1 && slip <= 1, "slip must be in (-1, 1] (braking i < 0 needs v = r omega / (1 + i) finite)");
  need(omega_rad_s > 0 && omega_rad_s < 100, "omega_rad_s must be in (0, 100)");
  need(load_N > 0 && load_N < 1e5, "load_N must be in (0, 1e5)");
  need(ramp_time_s > 0 && spinup_time_s >= 0 && drive_time_s > 0, "ramp_time_s and drive_time_s must be > 0, spinup_time_s >= 0");
  need(output_interval_s > 0, "output_interval_s must be > 0");
  need(vertical_damping_Ns_m >= 0 && damping_window_s > 0, "vertical_damping_Ns_m must be >= 0 and damping_window_s > 0");
  need(steady_fraction > 0 && steady_fraction <= 1, "steady_fraction must be in (0, 1]");
  need(fz_tolerance > 0 && fz_tolerance < 1, "fz_tolerance must be in (0, 1)");
  need(min_independent_samples >= 2, "min_independent_samples must be >= 2");
  need(margin_m > 0 && start_x_m >= 0, "margin_m must be > 0 and start_x_m >= 0");
  need(lane_y_m >= 0, "lane_y_m must be >= 0 (0: the middle of the bed)");
  need(dt_scale > 0.05 && dt_scale <= 1, "dt_scale must be in (0.05, 1]");
  wheel_material.validate(where + ": wheel material");
  grain_contact.applied(laws::Material{}).validate(where + ": grain_contact");
}

bool GrainContact::any() const {
  return !std::isnan(friction) || !std::isnan(rolling_friction) || !std::isnan(rolling_damping) ||
         !std::isnan(cohesion_Jm3);
}

laws::Material GrainContact::applied(laws::Material m) const {
  if (!std::isnan(friction)) m.friction = friction;
  if (!std::isnan(rolling_friction)) m.rolling_friction = rolling_friction;
  if (!std::isnan(rolling_damping)) m.rolling_damping = rolling_damping;
  if (!std::isnan(cohesion_Jm3)) m.cohesion_Jm3 = cohesion_Jm3;
  return m;
}

double RigParams::carriageSpeed() const {
  const double u = geometry.radius_m * omega_rad_s;
  return slip >= 0 ? u * (1 - slip) : u / (1 + slip);
}

double slipFrom(double v, double omega, double r) {
  const double u = r * omega;
  return v <= u ? 1 - v / u : u / v - 1;
}

namespace {
double meshOuterRadius(const TriangleMesh& m) {
  double r = 0;
  for (const auto& v : m.vertices()) r = std::max(r, std::hypot(v.x(), v.z()));
  return r;
}
double angleAboutY(const Quat& q) {
  const Vec3 e = q * Vec3::UnitX();  // rotation about +y takes +x towards -z
  return std::atan2(-e.z(), e.x());
}
}  // namespace

Rig::Rig(std::unique_ptr<World> bed, const RigParams& p, double L, double W) : p_(p), w_(std::move(bed)), L_(L), W_(W) {
  p_.validate("rig");
  const double d = p_.grain_size_m;
  const int nx = std::max(4, static_cast<int>(2 * L / d)), ny = std::max(4, static_cast<int>(2 * W / d));
  surface_ = bed::heightMap(*w_, 0, L, 0, W, nx, ny);
  auto mesh = p_.mesh ? p_.mesh : std::shared_ptr<const TriangleMesh>(makeWheelMesh(p_.geometry));
  const double rout = meshOuterRadius(*mesh);
  const double x0 = p_.startX();
  if (x0 + p_.margin_m >= L)
    throw std::invalid_argument("rig: start_x_m + margin_m leave no travel in a bed of length " + std::to_string(L));
  // Highest grain top under the wheel's footprint: the wheel starts 0.5 mm above it.
  double top = -std::numeric_limits<double>::infinity();
  const double hw = 0.5 * p_.geometry.width_m, y0 = p_.laneY(W);
  if (y0 - hw <= 0 || y0 + hw >= W)
    throw std::invalid_argument("rig: the wheel's lane (lane_y_m " + std::to_string(y0) + " m, half-width " +
                                std::to_string(hw) + " m) does not fit in a bed " + std::to_string(W) + " m wide");
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double x = (ix + 0.5) * L / nx, y = (iy + 0.5) * W / ny;
      const double z = surface_.z[iy * nx + ix];
      if (std::abs(x - x0) <= 0.5 * p_.geometry.radius_m && std::abs(y - y0) <= hw) {
        const double dx = x - x0, dz = rout - std::sqrt(std::max(0.0, rout * rout - dx * dx));
        top = std::max(top, z - dz);  // the rim curves up away from its lowest point
      }
    }
  if (!std::isfinite(top)) throw std::invalid_argument("rig: no grains under the wheel's start position");
  if (p_.grain_contact.any()) {
    // Every material a grain uses (the bed's layers); the walls' materials are left alone.
    std::vector<char> used(w_->numMaterials(), 0);
    for (int m : w_->state().material) used[m] = 1;
    for (int m = 0; m < w_->numMaterials(); ++m)
      if (used[m]) w_->setMaterial(m, p_.grain_contact.applied(w_->material(m)));
  }
  MeshWall mw;
  mw.name = "wheel";
  mw.mesh = mesh;
  mw.X.position_m = Vec3(x0, y0, top + rout + 5e-4);
  mw.material = w_->addMaterial(p_.wheel_material);
  if (p_.dt_scale != 1.0) w_->setTimeStep(w_->dt() * p_.dt_scale);
  mesh_ = w_->addMesh(mw);
  t0_ = w_->time();
  const double v = p_.carriageSpeed(), travel = L - x0 - p_.margin_m;
  double drive = p_.drive_time_s;
  if (v > 0) drive = std::min(drive, travel / v - 0.5 * p_.spinup_time_s);
  if (drive <= 0) throw std::invalid_argument("rig: the bed is too short for the spin-up at this speed");
  t_end_ = p_.ramp_time_s + p_.spinup_time_s + drive;
  next_out_ = p_.output_interval_s;
}

double Rig::loadAt(double tr) const { return p_.load_N * std::clamp(tr / p_.ramp_time_s, 0.0, 1.0); }

double Rig::driveFactor(double tr) const {
  if (tr < p_.ramp_time_s) return 0;
  if (p_.spinup_time_s <= 0) return 1;
  return std::clamp((tr - p_.ramp_time_s) / p_.spinup_time_s, 0.0, 1.0);
}

double Rig::undisturbedSurface(double x) const {
  const double d = p_.grain_size_m, hw = 0.5 * p_.geometry.width_m;
  const double y0 = p_.laneY(W_);
  return surface_.meanIn(x - d, x + d, y0 - hw, y0 + hw);
}

void Rig::stepOnce() {
  const double tr = w_->time() - t0_;
  const double f = driveFactor(tr);
  MeshWall& M = w_->mesh(mesh_);
  M.velocity = Vec3(f * p_.carriageSpeed(), 0, vz_);
  M.omega = Vec3(0, f * p_.omega_rad_s, 0);
  try {
    w_->step(1);
  } catch (const InstabilityError& e) {
    // A grain crushed between the wheel and a wall (the floor under a shallow bed, an end wall
    // the wheel starts or digs next to) looks like a time-step problem to the world (an overlap
    // beyond the bound), but a smaller step only delays it. Name the wall when the wheel's
    // surface is within 3 grain sizes of it. Gap: the axis' distance from the plane less the
    // wheel's extent along the plane's normal (a cylinder of outer radius R, half-width h, axis y).
    const double d = p_.grain_size_m, R = p_.geometry.outerRadius(), hw = 0.5 * p_.geometry.width_m;
    const Vec3 c = M.X.position_m, axis = M.X.orientation * Vec3::UnitY();
    // The floor first (a wheel sunk to it is the common case, whatever else is near), else the
    // nearest other wall.
    int near = -1;
    double gap_near = 3 * d;
    bool near_is_floor = false;
    for (int k = 0; k < w_->numPlanes(); ++k) {
      const PlaneWall& P = w_->plane(k);
      const Vec3 n = P.X.orientation * Vec3::UnitZ();
      const double a = std::abs(n.dot(axis));
      const double gap = n.dot(c - P.X.position_m) - (R * std::sqrt(std::max(0.0, 1 - a * a)) + hw * a);
      const bool is_floor = n.z() > 0.9;
      if (gap >= 3 * d || near_is_floor) continue;
      if (is_floor || gap < gap_near) gap_near = gap, near = k, near_is_floor = is_floor;
    }
    if (near >= 0) {
      const PlaneWall& P = w_->plane(near);
      const bool floor = near_is_floor;
      std::ostringstream os;
      os.precision(3);
      os << "unstable at step " << e.step << " (t = " << e.time_s << " s), particle " << e.particle << ": "
         << e.symptom << ". ";
      if (floor) {
        const double bottom = c.z() - R, surface = undisturbedSurface(c.x()), sink = surface - bottom;
        os << "The wheel has reached the floor: its lowest point is " << 1e3 * bottom << " mm above it, under 3 grain "
           << "sizes (d = " << 1e3 * d << " mm), after " << 1e3 * sink << " mm of sinkage into a bed "
           << 1e3 * surface << " mm deep, so grains are crushed between wheel and floor and a smaller time step will "
           << "not help. Use a bed at least " << 1e3 * (sink + 5 * d)
           << " mm deep (the sinkage plus 5 grain sizes), a lighter load, or a shorter drive.";
      } else {
        // Crushed against that wall only if the grain is next to it (centre within 2 grain sizes):
        // in a narrow box the wheel is near a side wall all along, and a grain jammed under a
        // grouser in mid-bed is not that wall's doing. (The Ding grousered polyhedral cases that
        // named a wall had their grains 7.5-15 grain sizes from it: docs/shape_question.md.)
        const Vec3 n = P.X.orientation * Vec3::UnitZ();
        const bool known = e.particle >= 0 && e.particle < static_cast<int>(w_->state().size());
        const double grain_gap = known ? n.dot(w_->state().x[e.particle] - P.X.position_m) : 0.0;
        os << "The wheel is " << 1e3 * gap_near << " mm from plane wall " << near << " ('" << P.name
           << "'), under 3 grain sizes (d = " << 1e3 * d << " mm)";
        if (!known || grain_gap < 2 * d) {
          if (known) os << ", and the grain's centre " << 1e3 * grain_gap << " mm from it";
          os << ", so grains are crushed between wheel and wall and a smaller time step will not help. Keep the wheel "
             << "farther from it: a larger rig.start_x_m or rig.margin_m, or a longer or wider bed.";
        } else {
          os << ", but the grain's centre is " << 1e3 * grain_gap << " mm (" << grain_gap / d
             << " grain sizes) from it, so it was not crushed against that wall: it was jammed between the wheel and "
             << "its neighbours. A smaller time step (rig.dt_scale) helps only if the overlap builds up within a few "
             << "steps; a wider or longer bed is a test of the wall's part in it.";
        }
      }
      throw InstabilityError(os.str(), e.step, e.time_s, e.particle, e.symptom);
    }
    throw;
  }
  ++steps_;
  const double h = w_->dt();
  const WallLoad& F = w_->meshLoad(mesh_);
  // The mass that carries the load under the world's own gravity (the bed was settled in it).
  const double m = p_.load_N / std::abs(w_->config().gravity.z());
  vz_ += h * (F.force.z() - loadAt(w_->time() - t0_) - p_.vertical_damping_Ns_m * (vz_ - vz_mean_)) / m;
  vz_mean_ += std::min(1.0, h / p_.damping_window_s) * (vz_ - vz_mean_);
  acc_dp_ += F.force.x();
  acc_fz_ += F.force.z();
  acc_tq_ -= F.torque.y();
  ++acc_n_;
  const double trn = w_->time() - t0_;
  if (trn + 1e-12 >= next_out_) {
    Sample s;
    s.t_s = trn;
    s.x_m = M.X.position_m.x();
    s.z_m = M.X.position_m.z();
    s.vx_m_s = M.velocity.x();
    s.vz_m_s = vz_;
    // Unwrapped rotation angle from the mesh's actual orientation, as a rate over the interval.
    s.omega_rad_s = M.omega.y();
    s.angle_rad = angleAboutY(M.X.orientation);  // rates come from differences (summary)
    s.dp_N = acc_dp_ / acc_n_;
    s.fz_N = acc_fz_ / acc_n_;
    s.torque_Nm = acc_tq_ / acc_n_;
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& v : M.mesh->vertices()) lowest = std::min(lowest, (M.X.orientation * v).z());
    s.sinkage_m = undisturbedSurface(s.x_m) - (s.z_m + lowest);
    s.load_N = loadAt(trn);
    s.contacts = F.contacts;
    s.driving = driveFactor(tr) >= 1.0;
    samples_.push_back(s);
    acc_dp_ = acc_fz_ = acc_tq_ = 0;
    acc_n_ = 0;
    next_out_ += p_.output_interval_s;
  }
  if (trn >= t_end_) done_ = true;
}

bool Rig::advance(long steps) {
  for (long k = 0; k < steps && !done_; ++k) stepOnce();
  return !done_;
}

double Rig::progress() const { return std::clamp((w_->time() - t0_) / t_end_, 0.0, 1.0); }

Summary Rig::summary() const {
  Summary S;
  S.slip = p_.slip;
  S.omega_rad_s = p_.omega_rad_s;
  S.load_N = p_.load_N;
  std::vector<const Sample*> drive;
  for (const auto& s : samples_)
    if (s.driving) drive.push_back(&s);
  if (drive.size() < 4) {
    S.steady_note = "fewer than 4 samples at full speed: run longer";
    return S;
  }
  const double t1 = drive.back()->t_s, tstart = drive.front()->t_s;
  const double ta = t1 - p_.steady_fraction * (t1 - tstart);
  std::vector<const Sample*> win;
  for (const Sample* s : drive)
    if (s->t_s >= ta) win.push_back(s);
  // Whole bounce periods: the wheel bounces on the bed under its load (Fz oscillates about it);
  // a window that cuts a bounce biases Fz and, through it, sinkage. Trim the window's start so
  // that it spans a whole number (>= 2) of the periods Fz shows.
  {
    std::vector<double> fz0;
    for (const Sample* s : win) fz0.push_back(s->fz_N);
    const double P = dominantPeriod(fz0);
    if (P > 0) {
      S.bounce_period_s = P * p_.output_interval_s;
      const double periods = std::floor(win.size() / P);
      if (periods >= 2) {
        const auto keep = static_cast<std::size_t>(std::lround(periods * P));
        win.erase(win.begin(), win.end() - std::min(keep, win.size()));
      }
    }
  }
  std::vector<double> t, dp, sk, tq, fz, x, ang;
  for (const Sample* s : win) {
    t.push_back(s->t_s), dp.push_back(s->dp_N), sk.push_back(s->sinkage_m), tq.push_back(s->torque_Nm);
    fz.push_back(s->fz_N), x.push_back(s->x_m), ang.push_back(s->angle_rad);
  }
  S.samples = static_cast<int>(t.size());
  S.window_t0_s = t.front(), S.window_t1_s = t.back();
  const SeriesStats Mdp = seriesStats(dp), Msk = seriesStats(sk), Mtq = seriesStats(tq), Mfz = seriesStats(fz);
  S.dp_N = Mdp.mean, S.dp_se_N = Mdp.se, S.sinkage_m = Msk.mean, S.sinkage_se_m = Msk.se;
  S.torque_Nm = Mtq.mean, S.torque_se_Nm = Mtq.se, S.fz_N = Mfz.mean, S.fz_se_N = Mfz.se;
  S.tau_dp_s = Mdp.tau * p_.output_interval_s, S.tau_sinkage_s = Msk.tau * p_.output_interval_s;
  S.n_eff_dp = Mdp.n_eff, S.n_eff_sinkage = Msk.n_eff;
  const SeriesTrend Tdp = seriesTrend(t, dp), Tsk = seriesTrend(t, sk);
  S.sinkage_rate_m_s = Tsk.slope, S.dp_rate_N_s = Tdp.slope;
  // Kinematics from the wheel's actual motion: travel and unwrapped rotation over the window.
  double rot = 0;
  for (size_t k = 1; k < ang.size(); ++k) rot += std::remainder(ang[k] - ang[k - 1], 2 * M_PI);
  const double dtw = t.back() - t.front();
  S.v_m_s = dtw > 0 ? (x.back() - x.front()) / dtw : 0;
  S.slip_measured = dtw > 0 ? slipFrom(S.v_m_s, rot / dtw, p_.geometry.radius_m) : 0;
  S.travel_m = drive.back()->x_m - samples_.front().x_m;
  // Steady: no trend that is both significant (|t| > 3 with the autocorrelation-aware slope
  // error) and material; Fz averaging the load; enough independent samples for a standard error.
  const double span = dtw;
  const bool sk_trend = std::abs(Tsk.t) > 3 &&
                        std::abs(Tsk.slope * span) > std::max(0.1 * p_.grain_size_m, 0.1 * std::abs(S.sinkage_m));
  const bool dp_trend = std::abs(Tdp.t) > 3 &&
                        std::abs(Tdp.slope * span) > std::max(0.05 * p_.load_N, 0.2 * std::abs(S.dp_N));
  const bool fz_off = std::abs(S.fz_N - p_.load_N) > p_.fz_tolerance * p_.load_N;
  const bool few = std::min(S.n_eff_dp, S.n_eff_sinkage) < p_.min_independent_samples;
  S.steady = !sk_trend && !dp_trend && !fz_off && !few;
  auto note = [&](const char* m) { S.steady_note += std::string(S.steady_note.empty() ? "" : "; ") + m; };
  char b[240];
  if (sk_trend) {
    std::snprintf(b, sizeof b, "sinkage keeps changing: %.1f mm/s over the window", Tsk.slope * 1e3);
    note(b);
  }
  if (dp_trend) {
    std::snprintf(b, sizeof b, "drawbar pull keeps changing: %.1f N/s", Tdp.slope);
    note(b);
  }
  if (fz_off) {
    std::snprintf(b, sizeof b,
                  "Fz averages %.1f N, %+.1f %% off the %.1f N load (tolerance %.0f %%): the vertical motion has not settled",
                  S.fz_N, 100 * (S.fz_N - p_.load_N) / p_.load_N, p_.load_N, 100 * p_.fz_tolerance);
    note(b);
  }
  if (few) {
    std::snprintf(b, sizeof b,
                  "the window holds %.1f independent samples of DP and %.1f of sinkage (< %.0f; tau %.0f and %.0f ms): "
                  "drive longer",
                  S.n_eff_dp, S.n_eff_sinkage, p_.min_independent_samples, 1e3 * S.tau_dp_s, 1e3 * S.tau_sinkage_s);
    note(b);
  }
  return S;
}

namespace {
constexpr std::uint32_t kRigVersion = 3;  // 2: grain contact overrides in the fingerprint; 3: dt_scale
}

std::string Rig::checkpoint() const {
  binio::Writer r;
  r.pod(kRigVersion);
  r.pod(p_.slip), r.pod(p_.omega_rad_s), r.pod(p_.load_N);  // fingerprint of the run
  r.pod(p_.grain_contact);
  r.pod(p_.dt_scale);
  r.pod(p_.grain_size_m);  // taken from the bed when the run started
  r.pod(mesh_), r.pod(L_), r.pod(W_), r.pod(t0_), r.pod(t_end_), r.pod(vz_), r.pod(vz_mean_);
  r.pod(acc_dp_), r.pod(acc_fz_), r.pod(acc_tq_), r.pod(acc_n_), r.pod(steps_), r.pod(next_out_), r.pod(done_);
  r.pod(surface_.x0), r.pod(surface_.x1), r.pod(surface_.y0), r.pod(surface_.y1), r.pod(surface_.nx), r.pod(surface_.ny);
  r.podVec(surface_.z);
  // The samples as podVec writes them, with the padding after `driving` zeroed: a Sample built on
  // the stack carries whatever was there in those 3 bytes, so checkpoints of equal states
  // differed in them between builds (found comparing two builds' paper-case checkpoints).
  static_assert(offsetof(Sample, contacts) == 12 * sizeof(double) && offsetof(Sample, driving) == offsetof(Sample, contacts) + sizeof(int),
                "Sample: padding only after its last member");
  r.pod<std::uint64_t>(samples_.size());
  for (const Sample& s : samples_) {
    unsigned char b[sizeof(Sample)];
    std::memcpy(b, &s, sizeof b);
    std::memset(b + offsetof(Sample, driving) + sizeof(bool), 0, sizeof b - offsetof(Sample, driving) - sizeof(bool));
    r.bytes().append(reinterpret_cast<const char*>(b), sizeof b);
  }
  return bed::packBed(*w_, r.bytes());
}

std::unique_ptr<Rig> Rig::resume(const std::string& bytes, const std::string& src, const RigParams& p, int threads) {
  auto b = bed::unpackBed(bytes, src, threads, "delete the checkpoint to run this case afresh (the bed is not affected)");
  binio::Reader r(b.meta.data(), b.meta.size(), src);
  r.section("rig state");
  if (r.pod<std::uint32_t>() != kRigVersion) r.fail("rig state version differs from this build's; start the run again");
  const double slip = r.pod<double>(), omega = r.pod<double>(), load = r.pod<double>();
  if (slip != p.slip || omega != p.omega_rad_s || load != p.load_N)
    r.fail("checkpoint is of slip " + std::to_string(slip) + ", omega " + std::to_string(omega) + " rad/s, load " +
           std::to_string(load) + " N, but the config asks for slip " + std::to_string(p.slip) + ", omega " +
           std::to_string(p.omega_rad_s) + ", load " + std::to_string(p.load_N) +
           "; restore the config or delete the checkpoint to start afresh");
  const auto gc = r.pod<GrainContact>();
  if (std::memcmp(&gc, &p.grain_contact, sizeof gc) != 0)
    r.fail("checkpoint was run with other grain contact parameters (grain_contact) than the config asks for; "
           "restore the config or delete the checkpoint to start afresh");
  if (const double ds = r.pod<double>(); ds != p.dt_scale)
    r.fail("checkpoint was run at dt_scale " + std::to_string(ds) + ", the config asks for " + std::to_string(p.dt_scale) +
           "; restore the config or delete the checkpoint to start afresh");
  std::unique_ptr<Rig> g(new Rig());
  g->p_ = p;
  g->p_.grain_size_m = r.pod<double>();
  g->w_ = std::move(b.world);
  g->mesh_ = r.pod<int>(), g->L_ = r.pod<double>(), g->W_ = r.pod<double>();
  g->t0_ = r.pod<double>(), g->t_end_ = r.pod<double>(), g->vz_ = r.pod<double>(), g->vz_mean_ = r.pod<double>();
  g->acc_dp_ = r.pod<double>(), g->acc_fz_ = r.pod<double>(), g->acc_tq_ = r.pod<double>();
  g->acc_n_ = r.pod<long>(), g->steps_ = r.pod<long>(), g->next_out_ = r.pod<double>(), g->done_ = r.pod<bool>();
  auto& H = g->surface_;
  H.x0 = r.pod<double>(), H.x1 = r.pod<double>(), H.y0 = r.pod<double>(), H.y1 = r.pod<double>();
  H.nx = r.pod<int>(), H.ny = r.pod<int>();
  H.z = r.podVec<double>();
  g->samples_ = r.podVec<Sample>();
  if (!r.atEnd() || H.z.size() != static_cast<size_t>(H.nx) * H.ny || g->mesh_ < 0 || g->mesh_ >= g->w_->numMeshes())
    r.fail("rig state is inconsistent (damaged checkpoint)");
  return g;
}

}  // namespace interlock::wheel
