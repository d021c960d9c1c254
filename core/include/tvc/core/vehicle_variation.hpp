// Per-flight changes to a nominal airframe: what one Monte Carlo flight draws.
//
// The disturbance sampler fills this; BuildVehicle(airframe, variation) applies it. Every default
// is "no change", so VehicleVariation{} gives the nominal vehicle.
//
// Conventions (docs/DESIGN.md, "Frames"): angles in radians; azimuths are measured about the body z
// axis from body x towards body y (for the thrust line), or clockwise from North in the launch
// frame (for the rail tilt: the direction the rail top leans toward).
#pragma once

#include <optional>
#include <vector>

namespace tvc {

// Largest |shape_warp|: the warp's slope 1 + a cos(pi tau / T) stays >= 0.5.
inline constexpr double kMaxShapeWarp = 0.5;

struct VehicleVariation {
  double thrust_scale = 1.0;  // multiplies the thrust curve (and the total impulse)
  // Shape of the curve at constant impulse. The table's time tau in [0, T] (T its burn time) goes
  // to t = w(tau) = s (tau + a T / pi sin(pi tau / T)) and its thrust to F(tau) / w'(tau), with
  // s = burn_time_scale and a = shape_warp, so the impulse is unchanged (the new table is then
  // scaled by the tiny factor that keeps its piecewise-linear impulse exactly). The burn lasts
  // s T; a > 0 stretches the start (lower early thrust, higher late thrust), a < 0 the end.
  double burn_time_scale = 1.0;
  double shape_warp = 0.0;        // |a| <= kMaxShapeWarp
  double pivot_shift_m = 0.0;     // true gimbal pivot station minus the airframe's, positive aft
  double ignition_delay_s = 0.0;  // motor starts this long after the simulation starts
  // Thrust line tilted from the motor axis by misalignment_rad, toward the body direction
  // (cos(az), sin(az), 0), az = misalignment_azimuth_rad.
  double misalignment_rad = 0.0;
  double misalignment_azimuth_rad = 0.0;
  // Thrust line displaced sideways from the pivot by thrust_offset_m toward (cos(az), sin(az), 0).
  double thrust_offset_m = 0.0;
  double thrust_offset_azimuth_rad = 0.0;
  double mass_scale = 1.0;     // rocket without motor
  double inertia_scale = 1.0;  // rocket without motor
  double cd_scale = 1.0;
  double cg_shift_m = 0.0;  // rocket-without-motor CG station shift, positive aft
  double rail_tilt_rad = 0.0;
  double rail_tilt_azimuth_rad = 0.0;  // clockwise from North: 0 leans North, pi/2 leans East
  // Roll (RollScenario): each fin's drawn misalignment, counted through the fin sets in order
  // (fins past the end: 0); the motor's roll torque at its average thrust, and whether noise is
  // added to it per tick; the gimbal's axes turned about body z; a roll rate held from rail exit.
  std::vector<double> fin_misalignment_rad;
  double motor_roll_torque_nm = 0.0;
  bool motor_roll_noise = false;
  double gimbal_roll_rad = 0.0;
  std::optional<double> held_roll_rate_radps;
};

}  // namespace tvc
