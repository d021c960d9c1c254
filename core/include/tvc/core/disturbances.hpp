// One flight's concrete disturbances, drawn from a scenario (docs/DESIGN.md, "Contracts between
// firmware, core and tuner": flight i draws only from (seed, i)).
//
// Determinism and independence: flight i of a run with seed s draws only from Rng(s, i). Every
// quantity below has its own sub-stream (Fork of the disturbance stream by a fixed tag), so
// changing one spread in the scenario, or switching it off, leaves every other draw of the flight
// unchanged; the turbulence, IMU and barometer streams are further sub-streams of the flight,
// handed over as keys (Rng::FromKey).
//
// Draw rules (params.hpp Spread: uniform [lo, hi], normal(0, sigma) or none = 0):
//   thrust scale, mass, inertia, C_d: 1 + draw (relative), floored at kMinScale;
//   ignition delay: the draw, floored at 0;
//   misalignment and thrust-line offset: magnitude |draw| with a uniform azimuth in [0, 2 pi) (a
//     negative draw is the same tilt turned by pi, so |.| keeps the distribution);
//   rail tilt: |draw| (deg), toward the scenario's tilt_direction_deg (clockwise from North);
//   gimbal zero offset: one draw per axis; IMU mounting error: one draw per body axis, a rotation
//     vector;
//   wind: speed floored at 0, from-direction in deg, turbulence scale floored at 0;
//   thrust shape: burn time 1 + draw (floored at kMinScale), warp amplitude clamped to
//     +-kMaxShapeWarp;
//   gimbal hardware (GimbalVariation): rate limit and time constant 1 + draw (floored at
//     kMinScale); extra deadband the draw (the actuator floors the total at 0); backlash |draw|;
//     servo frame rate the draw (floored at 1 Hz) when given, else the airframe's; frame phase
//     uniform [0, 1) (the PWM timer runs free of the loop); linkage gain 1 + draw per axis
//     (floored at kMinScale); pivot station shift the draw (VehicleVariation::pivot_shift_m);
//   IMU timing (ImuTiming): latency the draw floored at 0 (none: ImuTiming's 10 ms), jitter the
//     scenario's figure;
//   vibration (ImuVibration): scale the draw floored at 0 (none: off), tone frequency the draw
//     floored at 1 Hz (none: ImuVibration's 60 Hz), amplitudes the scenario's figures;
//   loop jitter: the scenario's figure (the SIL draws each tick's delay from loop_key);
//   roll (RollScenario): each fin's misalignment its own draw (deg; fin k of the airframe, counted
//     through the sets, from sub-stream k of its tag, up to kMaxDrawnFins), the motor's roll
//     torque the draw (N m at the average thrust), its noise the scenario's RMS (the SIL draws each
//     tick's from roll_torque_key), the gimbal's and the IMU's turn about the rocket's axis the
//     draws (deg; the IMU's added to its mounting error about body z), a held roll rate the draw
//     (rev/s) when given.
//   atmosphere (Scenario::atmosphere): the profile itself, not drawn; the drawn [wind] is added to
//   its wind (wind.hpp).
// Scenario::nominal turns every disturbance off (unity scales, zero offsets, no wind, no
// turbulence, the nominal gimbal, 10 ms IMU latency without jitter, no vibration, no loop jitter).
// The sensors keep the scenario's [sensors] settings: nominal means "no disturbances", not
// "perfect sensors".
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "tvc/core/faults.hpp"
#include "tvc/core/gimbal_actuator.hpp"
#include "tvc/core/params.hpp"
#include "tvc/core/rng.hpp"
#include "tvc/core/sensors.hpp"
#include "tvc/core/vehicle_variation.hpp"
#include "tvc/core/wind.hpp"

namespace tvc {

struct Disturbances {
  VehicleVariation vehicle;
  std::array<double, 2> gimbal_zero_offset_rad{0.0, 0.0};
  Eigen::Vector3d imu_mounting_rotvec_rad = Eigen::Vector3d::Zero();
  WindDraw wind;
  SensorScenario sensors;
  GimbalVariation gimbal;  // servos and linkage against the airframe's [gimbal]
  ImuTiming imu_timing;
  ImuVibration vibration;  // reference_thrust_n: FlySil sets the motor's average thrust
  double loop_jitter_s = 0.0;
  std::optional<double> ejection_delay_s;  // Scenario::recovery, not drawn
  FaultDraw faults;  // drawn whether or not the scenario is nominal (faults.hpp)
  // The launch day's atmosphere (Scenario::atmosphere.profile, not drawn, kept by a nominal
  // scenario: it is the day's air, not a disturbance); nullptr: ISA and the power-law wind.
  std::shared_ptr<const AtmosphereProfile> atmosphere;
  // Keys of the flight's sub-streams (Rng::FromKey).
  uint64_t turbulence_key = 0;
  uint64_t imu_key = 0;
  uint64_t baro_key = 0;
  uint64_t loop_key = 0;  // per-tick loop delays
  // The motor's roll-torque noise: RMS per control tick at its average thrust, and its stream.
  double motor_roll_noise_nm = 0.0;
  uint64_t roll_torque_key = 0;
};

inline constexpr double kMinScale = 0.1;
// Fins that draw their own misalignment (8 sets of 8).
inline constexpr int kMaxDrawnFins = 64;

// Throws std::runtime_error (naming the scenario source and key) for a spread that cannot be drawn:
// NaN bounds, hi < lo, negative sigma.
Disturbances SampleDisturbances(const Scenario& scenario, uint64_t seed, uint64_t flight_index);

// One line per group, human-readable, degrees where the scenario uses degrees.
std::string DescribeDisturbances(const Disturbances& d);

// The world models of the flight, built from its draw.
// site_elevation_m: the pad's, for a sea-level atmosphere profile.
inline WindField MakeWindField(const Disturbances& d, double site_elevation_m = 0.0) {
  if (d.atmosphere == nullptr) return WindField(d.wind, Rng::FromKey(d.turbulence_key));
  return WindField(d.wind, Rng::FromKey(d.turbulence_key), d.atmosphere.get(),
                   d.atmosphere->Offset(site_elevation_m));
}
inline ImuModel MakeImu(const Disturbances& d, const ImuSpec& spec = {}) {
  return ImuModel(d.sensors, d.imu_mounting_rotvec_rad, Rng::FromKey(d.imu_key), spec, d.imu_timing,
                  d.vibration);
}
inline Barometer MakeBarometer(const Disturbances& d, double site_elevation_m) {
  return Barometer(d.sensors, site_elevation_m, Rng::FromKey(d.baro_key));
}
inline GimbalActuator MakeGimbalActuator(const GimbalParams& params, const Disturbances& d) {
  return GimbalActuator(params, d.gimbal_zero_offset_rad, d.gimbal);
}

}  // namespace tvc
