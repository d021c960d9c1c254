// The flight's attitude, velocity and thrust along the identification's window, rebuilt from the
// log's sensors (identify.hpp).
//
// The flight computer logs its estimator's velocity, thrust and mass. Its thrust is the motor
// file's curve on its own clock, and its velocity integrates an accelerometer that clips at 4 g
// through the boost, where it leans on that curve: on a motor whose curve differs from the file's
// by its shape (a few per cent of impulse moved in time) the logged speed ends the boost 10-20 %
// low, which is 20-40 % on the dynamic pressure that sets the aerodynamic moments. The
// identification needs the moments right, so it rebuilds what it uses:
//   - the attitude: the pad's fused quaternion, then the gyro's rates less their pad bias;
//   - the velocity (launch frame): the specific force turned by that attitude, plus gravity,
//     integrated from the estimator's velocity at launch; over a stretch of rows where the axial
//     reading clips, the missing part of the axial force is the logged curve's excess over the
//     clip limit times the one factor that brings the vertical speed after the stretch onto the
//     barometer's (the slope of its altitude);
//   - the thrust: T = m f + D, with f that axial specific force (smoothed over 0.2 s) and D the
//     airframe's drag at the rebuilt speed.
// Without the accelerometer's three columns the estimator's velocity and thrust are used as
// logged (a note says so).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <vector>

#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/formats/flight_log.hpp"
#include "tvc/tuner/identify/identify.hpp"

namespace tvc::tuner::identify_detail {

struct Kinematics {
  // Per row a0..a1.
  std::vector<Eigen::Quaterniond> q_WB;  // body to launch frame
  std::vector<Eigen::Vector3d> vel_W;    // m/s
  std::vector<double> thrust_n;
  int clipped_rows = 0;  // axial readings at the clip limit
};

// Rows a0..a1 of `log` (a0 the first ASCENT row); pad_bias the gyro's per axis. Notes go to res.
Kinematics RebuildKinematics(const LoggedFlight& log, const Vehicle& v, std::size_t a0,
                             std::size_t a1, const std::array<double, 3>& pad_bias, double site,
                             IdentifyResult& res);

}  // namespace tvc::tuner::identify_detail
