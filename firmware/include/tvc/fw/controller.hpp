// Pitch/yaw attitude controller: PID on the tilt from vertical, converted through the vehicle's
// dynamic coefficient into two gimbal angles (eq. 3.8-3.12 of docs/DESIGN.md, with their fixes).
//
// Error: e_B = the rotation vector (axis * angle) of the swing that takes the vertical to body z,
// expressed in body x/y. It is 2 sign(w) vec(q_err) of q_err = q_ref* (x) q_WB for the vertical
// reference that shares the rocket's roll, so roll about the rocket axis (which one gimbal cannot
// control) never enters the commands. For small tilts d(e_B)/dt = w_B,xy.
// Law: alpha_i = -(Kp e_i + Ki int(e_i) dt + Kd w_i), Kp [1/s^2], Ki [1/s^3], Kd [1/s]. The
// integral clamps at |Ki int e| <= integral_limit and stops while its axis is saturated in the
// direction it would push (conditional integration).
// Conversion (eq. 3.8 read as a bounded conversion): the gimbal torque about the CG is
// tau_B = -l T (sin gimbal_x, sin gimbal_y, 0) (thrust through the pivot, l aft of the CG), so
// gimbal_i = -asin(clamp(I' alpha_i / (max(T, T_min) max(l, l_min)), -1, 1)), saturated at the
// gimbal limit per axis. The floors keep K = I'/(T l) bounded as the thrust falls.
#pragma once

#include "tvc/fw/config.hpp"
#include "tvc/fw/math.hpp"

namespace tvc::fw {

// e_B (x, y components; z is 0) for attitude q_WB.
Vec3 TiltError(const Quat& q_WB);

struct GimbalCommand {
  float x_rad = 0.0f;
  float y_rad = 0.0f;
  bool saturated_x = false;
  bool saturated_y = false;
};

// The whole lag from a sensor sample to the nozzle's answer that a roll turns the command by
// (docs/DESIGN.md, "Roll"): the config's roll_lead_s (the sensor age and the servo's lag, the
// airframe's), half a control tick (the command holds over the tick) and the Butterworth's delay
// at low frequency, sqrt(2) / (2 pi cutoff). 0 when roll_lead_s is 0: no turn.
float RollLead(const Config& config);

// The command turned about body z by -roll_rate * lead (the body rolls by +roll_rate * lead before
// the nozzle answers; the world-fixed push the command meant lands where it was meant), clamped
// again at the gimbal limit per axis. lead 0 (or a NaN rate): the command as it is.
GimbalCommand TurnAgainstRoll(const GimbalCommand& cmd, float roll_rate_radps, float lead_s,
                              float max_gimbal_rad);

class AttitudeController {
 public:
  explicit AttitudeController(const Config& config);

  void Reset() { integral_ = {}; }
  // One tick of dt seconds: tilt error e_B and body rates w_B (filtered; z ignored), the
  // transverse inertia I' about the CG, the thrust T and the moment arm l.
  GimbalCommand Update(const Vec3& e_B, const Vec3& w_B, float inertia_kgm2, float thrust_n,
                       float moment_arm_m, float dt_s);
  const Vec3& integral() const { return integral_; }

 private:
  float kp_, ki_, kd_, integral_limit_, max_gimbal_, thrust_floor_, arm_floor_;
  Vec3 integral_;  // rad s, body x/y
};

}  // namespace tvc::fw
