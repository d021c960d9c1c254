// The two-axis motor gimbal as the servos and linkage actually move it.
//
// Each axis (x: rotation of the motor about body x, y: about body y; docs/DESIGN.md, "Frames")
// passes the flight computer's command through, in order:
//   1. arrival: a command written with Command(gx, gy, t_arrive) reaches the servo driver at
//      t_arrive (the flight computer's loop timing); until then the previous one stands;
//   2. refresh: the driver hands the servo a new pulse once per frame, at the frame starts
//      (k + update_phase) / update_hz; the servo holds the last pulse in between (zero-order
//      hold; the PWM timer runs free of the control loop, hence the phase);
//   3. resolution: rounded to a multiple of resolution_deg (PWM step through the linkage);
//   4. angle limit: clamped to +-max_angle_deg;
//   5. servo deadband: a play element of total width deadband_deg on the set point: the servo's
//      set point only moves when the pulse leaves the band [set - db/2, set + db/2], and then drags
//      the band with it (the servo stops as soon as its error is inside half the band);
//   6. servo lag and rate limit: the horn (in nozzle degrees) follows the set point with a
//      first-order lag time_constant_s, discretised exactly, each step's change clipped to
//      rate_limit_dps * dt;
//   7. linkage backlash: a play element of total width backlash_deg between horn and nozzle: the
//      nozzle stays put until the horn has taken up the play, then follows it b/2 behind;
//   8. linkage gain and zero offset: nozzle = linkage_gain * (7) + zero offset;
//   9. mechanical stop at +-max_angle_deg.
// Step() moves the axes event by event (arrival and frame starts inside the step split it), so the
// timing is exact at any step length; mean_angles_rad() is the trapezoidal mean of the nozzle angle
// over the last step, what a rigid-body step holding the gimbal constant should use.
// Defaults (params.hpp; docs/DESIGN.md, "The default airframe and motor"): +-5 deg, 90 deg/s, 25
// ms, 0.1 deg, 0.05 deg, 100 Hz; GimbalVariation{} (no backlash, unity gain, phase 0) is that
// nominal gimbal.
#pragma once

#include <array>
#include <cstdint>

#include "tvc/core/params.hpp"

namespace tvc {

// One flight's servos and linkage against the airframe's [gimbal] figures: what the scenario's
// [gimbal] draws give (disturbances.hpp), and what a robustness study sets one at a time.
struct GimbalVariation {
  double rate_limit_scale = 1.0;     // multiplies GimbalParams::rate_limit_dps
  double time_constant_scale = 1.0;  // multiplies GimbalParams::time_constant_s
  double extra_deadband_deg = 0.0;   // added to GimbalParams::deadband_deg (total floored at 0)
  double backlash_deg = 0.0;         // linkage play, total width, at the nozzle
  double update_hz = 0.0;            // > 0: replaces GimbalParams::update_hz (servo frame rate)
  double update_phase = 0.0;         // frame start offset, in frames, [0, 1)
  std::array<double, 2> linkage_gain{1.0, 1.0};  // nozzle angle per servo angle, x and y
};

class GimbalActuator {
 public:
  // Throws std::runtime_error naming the gimbal key when a parameter is out of range.
  GimbalActuator(const GimbalParams& params, std::array<double, 2> zero_offset_rad,
                 const GimbalVariation& variation = {});

  // The flight computer's latest command (rad), reaching the servo driver at t_arrive (default:
  // at once); it takes effect at the next frame start at or after that. A NaN component is
  // ignored (the servo keeps its last pulse). A command that has not arrived yet is replaced.
  void Command(double gx_rad, double gy_rad, double t_arrive = -1e300);

  // Advances both axes over [t, t + dt]: the pending command arrives and frames start at their
  // times inside the interval (a frame start at or before t not yet taken is taken at t).
  void Step(double dt, double t);

  double angle_x_rad() const { return axis_[0].angle; }
  double angle_y_rad() const { return axis_[1].angle; }
  std::array<double, 2> angles_rad() const { return {axis_[0].angle, axis_[1].angle}; }
  // The nozzle angles averaged over the last Step (trapezoidal over its events).
  std::array<double, 2> mean_angles_rad() const { return mean_; }
  // The command as the servo currently holds it (after refresh, resolution and limit).
  double latched_x_rad() const { return axis_[0].held; }
  double latched_y_rad() const { return axis_[1].held; }
  // The servo horn (before backlash and linkage gain).
  double horn_x_rad() const { return axis_[0].horn; }
  double horn_y_rad() const { return axis_[1].horn; }
  // True when on either axis the latched command asked for the limit or more, or the nozzle sits
  // at its mechanical stop.
  bool saturated() const;

  // The effective figures after the variation (for reports and tests).
  double rate_limit_rad_s() const { return rate_limit_; }
  double time_constant_s() const { return time_constant_; }
  double update_hz() const { return update_hz_; }

 private:
  struct Axis {
    double pending = 0.0;  // last command written
    double arrived = 0.0;  // the command the driver has
    double held = 0.0;     // latched, quantised, clamped
    bool held_at_limit = false;
    double set = 0.0;    // after the deadband
    double horn = 0.0;   // servo output
    double link = 0.0;   // after the backlash
    double angle = 0.0;  // nozzle angle
    double offset = 0.0;
    double gain = 1.0;
  };
  void Latch(Axis& a) const;
  void Move(Axis& a, double h, double alpha) const;
  void Advance(double h);
  double Alpha(double h);

  double max_angle_ = 0.0;
  double rate_limit_ = 0.0;
  double time_constant_ = 0.0;
  double half_play_ = 0.0;
  double half_backlash_ = 0.0;
  double resolution_ = 0.0;
  double update_hz_ = 0.0;
  double phase_ = 0.0;
  int64_t last_frame_ = -1;
  bool has_pending_ = false;
  double pending_t_ = 0.0;
  double cached_h_ = -1.0;
  double cached_alpha_ = 1.0;
  std::array<Axis, 2> axis_{};
  std::array<double, 2> mean_{0.0, 0.0};
};

}  // namespace tvc
