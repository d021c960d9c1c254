// The console's bench on the host: the flight computer's own code (fw::Console's `step` or
// `sweep`, fw::FlightComputer's log) at the control rate, driving the flight's gimbal
// (GimbalActuator: frame, resolution, deadband, lag, rate limit, backlash, linkage gain and zero)
// with the IMU (ImuModel: latency, noise, biases, mounting) fastened to the gimbal's moving ring,
// as on the bench procedure of docs/commands/identify.md: the gyro reads the ring's rate, the
// accelerometer gravity in the ring's axes. The ring's attitude is Rx(gimbal x) Ry(gimbal y)
// (the gimbal's x axis about body x, then y about the turned y), the IMU at the pivot (no
// centripetal part), the body held level and still; the motor does not burn (no vibration).
#pragma once

#include <string>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/params.hpp"
#include "tvc/fw/config.hpp"

namespace tvc {

enum class BenchMode { kStep, kSweep };

struct BenchOptions {
  BenchMode mode = BenchMode::kStep;
  double pad_s = 1.0;   // still on the pad before the console's command
  double tail_s = 0.5;  // logged after the sequence ends
};

struct BenchRecord {
  std::string log;  // the flight computer's log (tvc-flight-log, with its "# bench" lines)
  double duration_s = 0.0;
};

// The hardware of draw `d` on the bench. Throws std::runtime_error when the gimbal's or IMU's
// figures are out of range (as the models do).
BenchRecord RunBench(const Airframe& airframe, const fw::Config& config, const Disturbances& d,
                     const BenchOptions& options = {});

}  // namespace tvc
