// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Single-wheel rig, as in the lab (Johnson et al. 2015, section 3): constant angular velocity,
/// carriage speed set from the slip, vertical motion free under a set load; pitch and lateral
/// motion fixed.
///
/// Frames and signs: the bed's x is the direction of travel, z is up, the wheel axis is y.
/// The wheel turns with omega_y = +omega (rolling forward in +x).
///  - slip i = 1 - v/(r omega) when driving (i >= 0), i = r omega / v - 1 when braking (i < 0),
///    with r the rim radius; so v = r omega (1 - i) or v = r omega / (1 + i).
///  - drawbar pull DP = x-force of the soil on the wheel: positive when the wheel pulls forward.
///  - driving torque = the torque the motor applies about +y = minus the soil's torque about +y
///    on the wheel, about its centre.
///  - vertical force Fz = z-force of the soil on the wheel (balances the load in steady state).
///  - sinkage = undisturbed surface at the wheel's x (the bed's exact height map before the
///    wheel, averaged over the wheel's width and one grain size either side in x) minus the
///    wheel's lowest point at that instant (a cleat tip, or the rim between cleats).
///
/// Sequence: the wheel is placed with its lowest point (cleat tips) just above the surface; the
/// load ramps from 0 to its set value over ramp_time_s (no rotation); then omega and v ramp up
/// together over spinup_time_s and stay constant until drive_time_s has passed or the wheel
/// reaches the end of the bed. The vertical motion obeys m dv_z/dt = Fz - load(t) - c (v_z - u),
/// with m = load / g (the mass that carries the load) and a dashpot c acting on v_z less its own
/// running mean u (time constant damping_window_s): it damps the bounce of the load on the bed
/// but not a steady sinking, so Fz averages the load even while the wheel digs in.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bed/measure.hpp"
#include "integrate/world.hpp"
#include "wheel/geometry.hpp"

namespace interlock::wheel {

/// Grain-grain contact parameters for the wheel run, replacing the bed's (NaN: keep the bed's).
/// The bed was prepared with its own; these act from the wheel's placement on. Calibration
/// (friction) and model extensions (rolling resistance, cohesion) change them without preparing
/// a new bed. Walls keep their materials.
struct GrainContact {
  double friction = std::numeric_limits<double>::quiet_NaN();
  double rolling_friction = std::numeric_limits<double>::quiet_NaN();  ///< mu_r, Ai et al. model C
  double rolling_damping = std::numeric_limits<double>::quiet_NaN();   ///< eta_r of model C
  double cohesion_Jm3 = std::numeric_limits<double>::quiet_NaN();      ///< cohesion energy density
  bool any() const;
  laws::Material applied(laws::Material m) const;  ///< m with the set fields replaced
};

struct RigParams {
  WheelGeometry geometry;
  GrainContact grain_contact;
  std::shared_ptr<const TriangleMesh> mesh;  ///< optional: a wheel from STL (else the geometry's)
  double slip = 0.3;
  double omega_rad_s = 2.0;                ///< Johnson et al.'s DEM runs: 2 rad/s
  double load_N = 110;
  laws::Material wheel_material{"wheel", 7e10, 0.33, 2700, 0.5, 0.8, 0, 0.3, 0};
  double ramp_time_s = 0.1;
  double spinup_time_s = 0.05;
  double drive_time_s = 1.0;
  double margin_m = 0.07;                  ///< wheel centre travels in [start, length - margin]
  /// Start of the wheel centre (0: margin_m). At high slip the cleats push soil backwards while
  /// the wheel hardly advances; with the back wall close that soil jams and a grain is crushed.
  double start_x_m = 0;
  double startX() const { return start_x_m > 0 ? start_x_m : margin_m; }
  /// The wheel's mid-plane across the bed (0: the middle of the box). Lanes: parallel tracks of
  /// one wide bed, each a realisation of its own patch of soil.
  double lane_y_m = 0;
  double laneY(double bed_width_m) const { return lane_y_m > 0 ? lane_y_m : 0.5 * bed_width_m; }
  double output_interval_s = 0.005;
  /// Dashpot c on the bounce (c = 1000 N s/m is about a third of critical for 11 kg on a bed of
  /// ~2e5 N/m). A plain dashpot to the carriage would carry c x sinkage rate of the load (35 N at
  /// 35 mm/s, seen at i = 0.9); acting on v_z less its running mean it carries none of it.
  double vertical_damping_Ns_m = 1000;
  double damping_window_s = 0.05;          ///< running-mean time constant (> the bounce period)
  /// Average over this last fraction of the drive, trimmed at its start to a whole number of
  /// bounce periods (when the vertical force shows one) so that a cut bounce does not bias it.
  double steady_fraction = 0.5;
  double dt_scale = 1.0;                   ///< time step = dt_scale x the bed's (convergence checks)
  /// A steady point's mean vertical force is within this fraction of the load (a wheel still
  /// accelerating vertically on average has not reached its steady state).
  double fz_tolerance = 0.03;
  /// A steady point's window holds at least this many independent samples (n / tau) of DP and
  /// of sinkage: fewer cannot give a standard error worth the name.
  double min_independent_samples = 4;
  double grain_size_m = 0.01;              ///< for the sinkage band and trend tolerance
  void validate(const std::string& where) const;
  /// Carriage speed for the set slip [m/s].
  double carriageSpeed() const;
};

/// Slip from measured kinematics (the rig's definition, for the kinematics check).
double slipFrom(double v_m_s, double omega_rad_s, double radius_m);

struct Sample {
  double t_s, x_m, z_m, vx_m_s, vz_m_s, omega_rad_s;
  double angle_rad;              ///< wheel's rotation about +y from its actual pose, in (-pi, pi]
  double dp_N, fz_N, torque_Nm;  ///< averages over the output interval
  double sinkage_m, load_N;
  int contacts;
  bool driving;                  ///< at full omega and v
};

/// Means over the steady window with standard errors from the integrated autocorrelation time
/// (wheel/series_stats.hpp), not from batches of a fixed count.
struct Summary {
  double slip = 0, slip_measured = 0, omega_rad_s = 0, v_m_s = 0, load_N = 0;
  double dp_N = 0, dp_se_N = 0, sinkage_m = 0, sinkage_se_m = 0, torque_Nm = 0, torque_se_Nm = 0;
  double fz_N = 0, fz_se_N = 0;
  double bounce_period_s = 0;                  ///< of Fz over the window (0: none detected)
  double tau_dp_s = 0, tau_sinkage_s = 0;      ///< integrated autocorrelation times
  double n_eff_dp = 0, n_eff_sinkage = 0;      ///< independent samples in the window
  double sinkage_rate_m_s = 0, dp_rate_N_s = 0;
  bool steady = false;
  std::string steady_note;
  double window_t0_s = 0, window_t1_s = 0, travel_m = 0;
  int samples = 0;
};

class Rig {
 public:
  /// Takes the bed (grains and box walls); adds the wheel mesh and its material.
  Rig(std::unique_ptr<World> bed, const RigParams& p, double bed_length_m, double bed_width_m);
  /// Advances by up to `steps` time steps; returns false when the run is complete.
  bool advance(long steps);
  bool done() const { return done_; }
  double progress() const;  ///< 0..1 of the planned simulated time
  long stepsTaken() const { return steps_; }  ///< time steps since the wheel was placed
  const std::vector<Sample>& samples() const { return samples_; }
  Summary summary() const;
  World& world() { return *w_; }
  const World& world() const { return *w_; }
  const RigParams& params() const { return p_; }
  double plannedTime() const { return t_end_; }
  int meshIndex() const { return mesh_; }
  double undisturbedSurface(double x_m) const;
  /// Checkpoint: rig state (kinematics, accumulators, samples) + the world, bit for bit.
  std::string checkpoint() const;
  static std::unique_ptr<Rig> resume(const std::string& bytes, const std::string& source, const RigParams& p,
                                     int threads);

 private:
  Rig() = default;
  void stepOnce();
  double loadAt(double tr) const;
  double driveFactor(double tr) const;
  RigParams p_;
  std::unique_ptr<World> w_;
  int mesh_ = -1;
  bed::HeightMap surface_{};
  double L_ = 0, W_ = 0;
  double t0_ = 0, t_end_ = 0, vz_ = 0, vz_mean_ = 0;
  double acc_dp_ = 0, acc_fz_ = 0, acc_tq_ = 0;
  long acc_n_ = 0, steps_ = 0;
  double next_out_ = 0;
  bool done_ = false;
  std::vector<Sample> samples_;
};

}  // namespace interlock::wheel
