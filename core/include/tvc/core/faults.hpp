// Fault injection for the SIL: sensor, actuator and computer failures drawn per flight.
//
// A scenario's [faults] table gives, for each kind, the probability that a flight has it and
// the ranges its onset time (from the igniter command; negative: on the pad) and duration are
// drawn from, uniformly. Flight i of a run with seed s draws its faults only from Rng(s, i)
// (sub-stream RngStream::kFaults, one fork per kind), so a flight replays alone and turning one
// kind on or off leaves every other draw unchanged. A kind may be forced onto a flight
// (ForceFault, what `tvc-tune evaluate --faults KIND` does), keeping its drawn onset and
// duration.
//
// What each kind does while active (FaultInjector, applied by the SIL between the models and
// the flight computer):
//   baro_dropout   no new conversion: the last reading is repeated as not fresh
//   baro_stuck     every reading is the one at onset, fresh and valid
//   baro_spike     a share baro_spike_fraction of the readings is off by +-baro_spike_m
//   imu_freeze     every IMU sample is the one at onset, valid
//   imu_saturation accelerometer axes at +-accel range, gyro axes at +-gyro range (signs drawn)
//   imu_nan        every IMU value NaN, flagged valid (garbage the driver did not catch)
//   imu_reset      the chip reboots: zeros everywhere, quaternion included, flagged valid
//   i2c_failure    each read (IMU and barometer apart) fails with probability i2c_fail_fraction:
//                  the sample is marked invalid and zeroed, as the Teensy driver reports it
//   servo_stuck    one gimbal axis (drawn) holds its command at onset
//   servo_slow     both gimbal axes follow their commands at most servo_slow_dps
//   fc_reset       the flight computer resets once, at a control tick drawn uniformly over the
//                  flight, pad included (FaultWindow::reset_fraction of its ticks; the flight
//                  is flown once without the reset to learn its length, as `sim --reset-trials`
//                  does), is down SilOptions::test.reset_down_s and resumes from its saved flight
//                  (SilOptions::test.reset_at_tick); its onset and duration are not used
//   loop_overrun   each control tick is skipped with probability loop_overrun_fraction: the
//                  flight computer does not run, its outputs are held
//   sd_failure     the log sink fails: every write is lost and the sink reports the failure
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "tvc/core/fault_params.hpp"
#include "tvc/core/rng.hpp"
#include "tvc/fw/hal.hpp"

namespace tvc {

// One flight's faults: which kinds are active, when, and the keys of their per-tick streams.
struct FaultWindow {
  bool active = false;
  double onset_s = 0.0;
  double end_s = 0.0;
  int axis = 0;                 // servo_stuck: 0 = x, 1 = y
  uint32_t signs = 0;           // imu_saturation: bit i set = axis i negative (0-2 accel, 3-5 gyro)
  uint64_t key = 0;             // per-tick randomness (spikes, I2C failures, overruns)
  double reset_fraction = 0.0;  // fc_reset: the reset tick's place in the flight, [0, 1)
  bool At(double t) const { return active && t >= onset_s && t < end_s; }
};

struct FaultDraw {
  std::array<FaultWindow, kFaultKindCount> windows{};
  double baro_spike_m = 0.0;
  double baro_spike_fraction = 0.0;
  double i2c_fail_fraction = 0.0;
  double servo_slow_radps = 0.0;
  double loop_overrun_fraction = 0.0;
  double accel_range_mps2 = 0.0;
  double gyro_range_radps = 0.0;
  const FaultWindow& operator[](FaultKind k) const { return windows[static_cast<size_t>(k)]; }
  FaultWindow& operator[](FaultKind k) { return windows[static_cast<size_t>(k)]; }
  uint32_t mask() const;  // bit k set: kind k active
  bool any() const { return mask() != 0; }
};

// Flight `flight_index` of the run with `seed`. Throws std::runtime_error for a range out of
// order or not finite.
FaultDraw SampleFaults(const FaultScenario& scenario, uint64_t seed, uint64_t flight_index);
// Makes `kind` active on the draw (its onset and duration drawn as SampleFaults draws them).
void ForceFault(const FaultScenario& scenario, uint64_t seed, uint64_t flight_index, FaultKind kind,
                FaultDraw& draw);

// Applies one flight's faults. All per-tick randomness comes from the draw's keys, in tick
// order, so a flight gives the same numbers every time.
class FaultInjector {
 public:
  explicit FaultInjector(const FaultDraw& draw);

  // The samples the flight computer receives at flight time t (from the igniter command).
  void Sensors(double t, fw::Inputs& in);
  // The gimbal command the servos follow, over a control tick of dt.
  void Servo(double t, double dt, double& cmd_x_rad, double& cmd_y_rad);
  // True: the flight computer misses this tick.
  bool SkipTick(double t);
  // True: the log sink fails at t.
  bool SinkFails(double t) const { return draw_[FaultKind::kSdFailure].At(t); }
  const FaultDraw& draw() const { return draw_; }

 private:
  FaultDraw draw_;
  Rng spike_rng_, i2c_rng_, overrun_rng_;
  bool have_imu_hold_ = false, have_baro_hold_ = false, have_servo_hold_ = false;
  fw::ImuSample imu_hold_{};
  fw::BaroSample baro_hold_{};
  fw::BaroSample last_baro_{};
  double servo_hold_[2] = {0.0, 0.0};
  bool have_servo_out_ = false;
  double servo_out_[2] = {0.0, 0.0};
};

}  // namespace tvc
