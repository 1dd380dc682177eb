// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Classical rigid-wheel terramechanics: Bekker/Reece pressure-sinkage, Janosi-Hanamoto shear,
/// Wong-Reece stress distributions over the contact arc (Wong & Reece 1967, J. Terramechanics
/// 4(1):81-98; Wong, Theory of Ground Vehicles, ch. 2). The baseline the rover traverse planner
/// uses, which the reference paper shows breaking down at high slip.
///
/// Angles: theta from the downward vertical through the axle, positive towards the direction of
/// travel; the arc runs from the exit angle theta2 (<= 0, rear) to the entry angle theta1 =
/// acos(1 - z/r) (front). Sign conventions: drawbar pull DP > 0 when the wheel pulls forward;
/// torque T > 0 drives the wheel forward; sinkage z > 0 below the undisturbed surface.
/// Slip: driving i = 1 - v/(r w) in [0, 1]; braking i = r w / v - 1 in [-1, 0).
#include <string>
#include <vector>

namespace interlock::terra {

/// Pressure-sinkage p = K z^n, K given either as Bekker (k_c, k_phi) or as Reece's k_eq with
/// the plate width it refers to: K = k_c / b + k_phi, or K = k_eq / b_plate^n.
struct SoilParams {
  std::string name, provenance, caveats;
  double c_Pa = 0;          ///< cohesion
  double phi_deg = 30;      ///< internal friction angle
  double K_m = 1e-3;        ///< Janosi-Hanamoto shear deformation modulus
  double n = 1;             ///< sinkage exponent
  enum class Form { Bekker, ReeceKeq } form = Form::Bekker;
  double k_c = 0;           ///< Bekker cohesive modulus [N/m^(n+1)]
  double k_phi = 0;         ///< Bekker frictional modulus [N/m^(n+2)]
  double k_eq_Pa = 0;       ///< Reece form: sigma = k_eq (z / b_plate)^n
  double b_plate_m = 0;     ///< Reece form plate width; 0 means the wheel width
  double theta2_deg = 0;    ///< exit angle (<= 0)
  double c1 = 0.43, c2 = 0.32;  ///< theta_m = (c1 + c2 i) theta1
  double density_kgm3 = 0;  ///< informational

  /// K in p = K z^n for a contact of width b [N/m^(n+2)].
  double pressureModulus(double b_m) const;
};

struct WheelParams {
  double radius_m = 0.13;
  double width_m = 0.16;
  double cleat_height_m = 0.0;
  /// Effective radius r + f * cleat_height (f in [0, 1]): cleats engage soil below the rim.
  double cleat_radius_factor = 0.0;
  double effectiveRadius() const { return radius_m + cleat_radius_factor * cleat_height_m; }
  /// Shear displacement along the arc. Kinematic (Wong & Reece): j = r[(th1 - th) - (v/(r w))
  /// (sin th1 - sin th)], which is not zero at zero slip (a rim point still slides relative to
  /// the soil). Linear: j = r i (th1 - th), the small-angle form many planners use, for which
  /// zero slip means zero shear.
  bool linear_shear_displacement = false;
};

struct WheelResult {
  double slip = 0;
  double load_N = 0;
  double sinkage_m = 0;
  double drawbar_pull_N = 0;
  double torque_Nm = 0;
  double vertical_force_N = 0;  ///< equals the load at equilibrium
  double compaction_resistance_N = 0;  ///< r b integral sigma sin(theta): the bulldozing-free loss
  double thrust_N = 0;                 ///< r b integral tau cos(theta)
  double theta1_rad = 0, theta_m_rad = 0, theta2_rad = 0;
  bool converged = false;
};

/// Forces at a given sinkage (no equilibrium solve).
WheelResult wongReeceAtSinkage(const WheelParams& w, const SoilParams& s, double slip,
                               double sinkage_m);
/// Equilibrium sinkage under the vertical load, then the forces there.
WheelResult wongReece(const WheelParams& w, const SoilParams& s, double slip, double load_N);

/// How DP responds to driving slip over [0, 0.99] (step 0.01) at one load: the literature's
/// curves (Wong & Reece 1967; the MER and HIT single-wheel tests) rise with slip and level off.
/// A soil whose K is small against the rim's kinematic slide at zero slip, j0 = r[(th1 - th2) -
/// (sin th1 - sin th2)], mobilises its shear strength at i = 0; the slip-sinkage of theta_m's
/// c2 term then makes DP fall with slip.
struct SlipResponse {
  double dp_max_N = 0;       ///< largest DP over the scan
  double dp_drop_N = 0;      ///< largest fall of DP after a higher value at lower slip (>= 0)
  double slip_at_max = 0;    ///< where DP peaks
  double j0_m = 0;           ///< kinematic shear displacement at the exit angle at i = 0
  double j0_over_K = 0;      ///< its ratio to K: shear mobilised 1 - exp(-j0/K) at zero slip
};
SlipResponse drivingSlipResponse(const WheelParams& w, const SoilParams& s, double load_N);

/// Velocity ratio v / (r w) from slip (driving and braking definitions); +inf for i = -1.
double velocityRatio(double slip);

/// Normal and shear stress at angle theta [Pa] (for plots and tests).
struct Stress {
  double sigma_Pa, tau_Pa;
};
Stress stressAt(const WheelParams& w, const SoilParams& s, double slip, double sinkage_m,
                double theta_rad);

}  // namespace interlock::terra
