// The servo alone from a bench log (docs/commands/identify.md, "Bench logs"): the console's
// recorded step or sweep with the IMU fastened to the gimbal's ring.
#pragma once

#include "tvc/core/params.hpp"
#include "tvc/tuner/formats/flight_log.hpp"
#include "tvc/tuner/identify/identify.hpp"

namespace tvc::tuner::identify_detail {

// Per axis (x, y), on the rows between the log's "# bench" and "# bench end" lines:
//   u(t)    = c(t - D)                       the logged command, linear between rows
//   set     = play(u, p)                     deadband + backlash, total width p
//   servo'  = (set - servo) / tau, |servo'| <= R   first-order lag, rate limit (tanh-smoothed)
//   gyro    = k servo' + b                   the ring's rate (k the linkage's gain)
//   tilt    = k servo + z                    the accelerometer's gravity direction
// with tilt_x = atan2(a_y, hypot(a_x, a_z)), tilt_y = atan2(-a_x, a_z) (the ring turned about
// x, then y). Throws std::runtime_error naming the log when it cannot be identified from.
IdentifyResult IdentifyBench(const Airframe& airframe, const LoggedFlight& log,
                             const IdentifyOptions& options);

}  // namespace tvc::tuner::identify_detail
