// Small math helpers shared by the core physics, templated on the scalar so that the same code
// runs with double and with automatic-differentiation types such as ceres::Jet.
//
// Conventions (docs/DESIGN.md, "Quaternions"): quaternions are Hamilton, scalar first; q_WB maps
// body vectors to the launch frame, v_W = q_WB * v_B.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tvc/fw/units.hpp"

namespace tvc {

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

// pi, g0, the degree and the foot: the one copy in firmware/include/tvc/fw/units.hpp.
using units::kDegToRad;
using units::kFoot;
using units::kG0;
using units::kPi;
using units::kPoundForce;
using units::kRadToDeg;

// Rotation matrices about body x and body y (the gimbal's two axes).
inline Eigen::Matrix3d Rx(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
inline Eigen::Matrix3d Ry(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// Attitude of a rocket whose axis leans `tilt` from vertical toward `azimuth` (clockwise from
// North): body z = (sin(tilt) sin(az), sin(tilt) cos(az), cos(tilt)) in W (x East, y North).
inline Eigen::Quaterniond TiltedAttitude(double tilt, double azimuth) {
  using std::cos;
  using std::sin;
  const Eigen::Vector3d axis(-cos(azimuth), sin(azimuth), 0.0);
  return Eigen::Quaterniond(Eigen::AngleAxisd(tilt, axis));
}

// Angle between body z and launch-frame z.
inline double TiltAngle(const Eigen::Quaterniond& q_WB) {
  const Eigen::Vector3d z_W = q_WB * Eigen::Vector3d::UnitZ();
  return std::atan2(z_W.head<2>().norm(), z_W.z());
}

}  // namespace tvc
