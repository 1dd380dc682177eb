// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Basic geometric value types shared by every interlock library (SI units throughout).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

namespace interlock {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

/// Rigid placement of a body frame in the world frame: p_W = orientation * p_B + position_m.
struct Pose {
  Vec3 position_m = Vec3::Zero();            ///< origin of the body frame in world [m]
  Quat orientation = Quat::Identity();       ///< unit quaternion rotating body -> world
  Vec3 toWorld(const Vec3& p_B) const { return orientation * p_B + position_m; }
  Vec3 toBody(const Vec3& p_W) const { return orientation.conjugate() * (p_W - position_m); }
};

/// Exact mass properties of a shape, expressed in its body frame.
struct MassProperties {
  double volume_m3 = 0;                 ///< exact solid volume [m^3]
  double mass_kg = 0;                   ///< density * volume [kg]
  Vec3 com_m = Vec3::Zero();            ///< centre of mass in the body frame [m]
  Mat3 inertia_kgm2 = Mat3::Zero();     ///< inertia tensor about the COM, body axes [kg m^2]
  Mat3 principal_axes = Mat3::Identity();  ///< columns: principal axes in body frame
  Vec3 principal_moments_kgm2 = Vec3::Zero();  ///< ascending principal moments [kg m^2]
};

/// Fills principal axes/moments from inertia_kgm2 (ascending eigenvalues, right-handed axes).
void computePrincipalFrame(MassProperties& mp);

/// Error raised for invalid geometry or shape input. The message names the input and the fix.
struct ShapeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace interlock
