// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Triaxial compression test of a bed material (cf. Johnson et al. 2015, Fig. 7): a cuboid sample
/// of grains of any shape between six frictionless plane walls, gravity off.
///
/// Stages:
///  (a) preparation: grains deposited on the loose lattice of bed/prepare.hpp into a square box
///      (frictionless floor and side walls) and settled under gravity at the preparation friction
///      (low friction: a dense sample); then the state is copied into a gravity-free world and a
///      lid is placed on the top grain;
///  (b) isotropic compression: every wall servo-driven to the confining pressure sigma3, first at
///      the preparation friction, then again after the friction is set to the test value;
///  (c) shearing: floor and lid driven towards each other at a constant speed (constant axial
///      strain rate on the initial height, as a strain-controlled lab press), the four lateral
///      walls servo-held at sigma3, up to max_strain.
///
/// Servo: each wall moves along its normal with speed G e + v_i, e = sigma_target - sigma_wall,
/// clipped to a maximum. The gain G = alpha A / (k_w dt) makes the wall correct a fraction alpha
/// of its stress error per step if the grains were rigidly backed, where A is the wall's current
/// area and k_w = N_c S_n the stiffness of its N_c contacts (S_n the Hertz tangent stiffness at
/// the mean wall contact force): the discrete loop is stable for alpha < 2, and alpha << 1 leaves
/// a margin for the inertia of the grains behind the wall. v_i integrates G e over an integral
/// time of integral_steps steps (v_i += G e / integral_steps): a purely proportional servo would
/// lag a dilating sample by a steady error e = v / G (measured: 8-11 % of sigma3 while shearing 300 spheres),
/// the integral term carries that wall speed instead. With alpha = 0.1 and 100 steps the
/// rigid-backed loop is overdamped (damping ratio sqrt(alpha N) / 2 = 1.6).
///
/// Stresses are wall forces over the current face areas (the walls bound the sample exactly,
/// so the mean stress of the sample equals the mean boundary traction); compression positive.
/// Strains are from the initial dimensions at the start of shearing: axial e1 = (H0 - H) / H0,
/// volumetric ev = (V0 - V) / V0 (compression positive, so dilation is ev < 0).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bed/prepare.hpp"

namespace interlock::bed {

/// Servo of one wall (see the file comment).
struct ServoSettings {
  double alpha = 0.1;            ///< fraction of the stress error corrected per step (stable < 2)
  double max_speed_m_s = 0.05;   ///< clip on the wall speed
  int integral_steps = 100;      ///< integral time in steps; 0: proportional only
};

/// Six plane walls bounding a box-shaped sample: x0, x1, y0, y1, z0 (floor), z1 (lid), each
/// facing inward. Reads their stresses and drives them.
class TriaxialCell {
 public:
  enum Wall { X0 = 0, X1, Y0, Y1, Z0, Z1 };
  /// Adds the six walls of the box [lo, hi] with material `wall_material` to w.
  TriaxialCell(World& w, const Vec3& lo, const Vec3& hi, int wall_material);

  World& world() { return w_; }
  const World& world() const { return w_; }
  int planeIndex(int k) const { return first_ + k; }
  /// Current edge lengths Lx, Ly, Lz [m] (distance between opposite walls).
  Vec3 size() const;
  double volume() const { return size().prod(); }
  /// Normal stress on wall k [Pa], compression positive: its normal force over its current area.
  double wallStress(int k) const;
  /// Principal stresses sigma_x, sigma_y, sigma_z [Pa]: the mean of the two opposite walls.
  Vec3 stress() const;
  /// Moves wall k inward at `speed` [m/s] (negative: outward).
  void setInwardSpeed(int k, double speed_m_s);
  /// Sets wall k's speed from its stress error towards target_Pa (the servo).
  void servo(int k, double target_Pa, const ServoSettings& s);
  /// The servo gain G of wall k now [m/(s Pa)] (infinite while it has no contacts).
  double servoGain(int k, double alpha) const;
  /// Clears the servo's integral terms (at a change of stage).
  void resetServo() { v_int_.fill(0); }

 private:
  World& w_;
  int first_;
  mutable double E_star_ = 0, R_ = 0;  ///< grain-wall Hertz modulus [Pa], mean grain Hertz radius [m]
  mutable size_t grains_seen_ = 0;
  std::array<double, 6> v_int_{};  ///< integral terms of the servo [m/s]
  void refreshContactScale() const;
};

struct TriaxialSpec {
  std::string name = "triaxial";
  /// Grain shape and volume-equivalent size distribution (default: Johnson et al.'s tri-spheres,
  /// circumscribed radius 3.9 mm, as the paper bed preset).
  GrainSpec grain = defaultGrain();
  int grains = 1000;
  laws::Material material{"soil", 0, 0.3, 2875, 0.5, 0.8, 0, 0.3, 0};  ///< E set from shear_modulus
  double shear_modulus_Pa = 0.05e9;
  double friction = 0.8;           ///< interparticle friction while shearing (the bed's run value)
  double prep_friction = 0.1;      ///< while depositing and compressing (low: a dense sample)
  double confining_Pa = 10e3;      ///< sigma3
  /// Axial strain rate [1/s]; 0: from the inertial number I = rate d sqrt(rho / sigma3).
  double strain_rate_per_s = 0;
  double inertial_number = 2e-3;   ///< used when strain_rate_per_s is 0 (quasi-static: I < 1e-2)
  double max_strain = 0.2;         ///< axial strain at which shearing stops
  double output_strain = 0.002;    ///< axial strain between curve samples (stresses averaged over it)
  double iso_tolerance = 0.01;     ///< isotropic stage: each principal stress within this of sigma3
  /// Shearing: the test is valid only while every curve sample's sigma3 (the lateral walls'
  /// interval mean) stays within this of the target; beyond it the result says NOT held.
  double sigma3_tolerance = 0.2;
  double max_iso_time_s = 0.5;     ///< per isotropic phase (simulated)
  ServoSettings servo;             ///< max_speed_m_s <= 0: chosen from the strain rate (see .cpp)
  double dt_safety = 0.2;          ///< dt = safety x smallest Rayleigh time
  double max_settle_time_s = 0.5;  ///< gravity settling of the deposit (simulated; the fall takes ~0.25 s)
  std::uint64_t seed = 1;
  int threads = 1;

  static GrainSpec defaultGrain();
  void validate(const std::string& where) const;
  /// Axial strain rate used [1/s].
  double strainRate() const;
};

/// One curve sample: means over the output interval that ends at axial_strain.
struct TriaxialSample {
  double axial_strain = 0;       ///< e1 = (H0 - H) / H0
  double volumetric_strain = 0;  ///< ev = (V0 - V) / V0 (dilation < 0)
  double sigma1_Pa = 0;          ///< axial (z) stress
  double sigma3_Pa = 0;          ///< lateral: mean of sigma_x and sigma_y
  double sigma_x_Pa = 0, sigma_y_Pa = 0;
  double stress_ratio = 0;       ///< sigma1 / sigma3
  double phi_deg = 0;            ///< mobilised friction angle asin((s1 - s3) / (s1 + s3))
  double coordination = 0;       ///< grain-grain contacts per grain
  double time_s = 0;             ///< simulated time since shearing started
};

struct TriaxialResult {
  std::string shape;
  int grains = 0;
  double d_m = 0;                     ///< volume-equivalent diameter (median)
  double dt_s = 0;
  double strain_rate_per_s = 0;
  double inertial_number = 0;         ///< rate d sqrt(rho / sigma3)
  double confining_Pa = 0;
  double friction = 0, prep_friction = 0;
  // preparation and isotropic stage
  double settled_packing = 0;         ///< solid volume / box volume up to the top grain, after settling
  double initial_packing = 0;         ///< solid volume / cell volume at the start of shearing
  bool iso_reached = false;           ///< each principal stress within iso_tolerance of sigma3
  double iso_stress_error = 0;        ///< max |sigma_i - sigma3| / sigma3 at the start of shearing
  Vec3 initial_size_m = Vec3::Zero(); ///< Lx, Ly, Lz at the start of shearing
  double initial_coordination = 0;
  // shearing
  std::vector<TriaxialSample> curve;
  double sigma3_max_deviation = 0;    ///< max |sigma3(sample) - target| / target over the curve
  bool sigma3_held = false;           ///< sigma3_max_deviation <= spec.sigma3_tolerance: a valid test
  double peak_phi_deg = 0, peak_stress_ratio = 0, peak_strain = 0;  ///< of the smoothed curve
  double residual_phi_deg = 0, residual_stress_ratio = 0;           ///< mean over the last 20 % of strain
  /// Largest dilatancy rate D = -d ev / d e1 (slope over a 2 %-strain window) and the dilatancy
  /// angle from it for triaxial compression, sin psi = D / (2 + D) (Vermeer & de Borst 1984:
  /// sin psi = -dev / (2 de1 - dev), compression positive).
  double max_dilatancy_rate = 0, max_dilatancy_deg = 0, strain_at_max_dilatancy = 0;
  // cost
  long steps = 0;
  double simulated_s = 0;
  double prep_wall_s = 0, iso_wall_s = 0, shear_wall_s = 0, wall_s = 0;
};

/// Runs the test. prog.line gets progress lines (stage, strain, stresses). Deterministic for a
/// seed at any thread count (the world is; everything here is serial).
TriaxialResult runTriaxial(const TriaxialSpec& spec, const Progress& prog = {});

/// Fills the peak / residual / dilatancy fields of r from r.curve (max_strain: the test's).
void summariseTriaxial(TriaxialResult& r, double max_strain);

/// Mobilised friction angle [deg] of principal stresses s1 >= s3 > 0.
double mobilisedFrictionDeg(double sigma1, double sigma3);

}  // namespace interlock::bed
