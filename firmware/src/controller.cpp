#include "tvc/fw/controller.hpp"

#include <cmath>

#include "tvc/fw/units.hpp"

namespace tvc::fw {
namespace {

float Clamp(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace

Vec3 TiltError(const Quat& q_WB) {
  // u_B: the vertical seen from the body. The swing takes u_B to e_z about e_z x u_B; the
  // rotation from the vertical to body z is its opposite, axis (u_y, -u_x, 0).
  const Vec3 u = RotateInverse(Normalized(q_WB), Vec3{0.0f, 0.0f, 1.0f});
  const float s = std::sqrt(u.x * u.x + u.y * u.y);
  const float angle = std::atan2(s, u.z);
  if (s < 1e-7f) {
    return u.z >= 0.0f ? Vec3{} : Vec3{units::kPiF, 0.0f, 0.0f};  // upside down: any axis will do
  }
  const float scale = angle / s;
  return {scale * u.y, -scale * u.x, 0.0f};
}

float RollLead(const Config& config) {
  if (!(config.roll_lead_s > 0.0f)) return 0.0f;
  float lead = config.roll_lead_s;
  if (config.control_rate_hz > 0.0f) lead += 0.5f / config.control_rate_hz;
  if (config.cutoff_hz > 0.0f)
    lead += 1.41421356f / (2.0f * units::kPiF * config.cutoff_hz);  // sqrt(2) / omega_c
  return lead;
}

GimbalCommand TurnAgainstRoll(const GimbalCommand& cmd, float roll_rate_radps, float lead_s,
                              float max_gimbal_rad) {
  const float angle = -roll_rate_radps * lead_s;
  if (!(lead_s > 0.0f) || !std::isfinite(angle)) return cmd;
  const float c = std::cos(angle), s = std::sin(angle);
  GimbalCommand out = cmd;
  const float x = c * cmd.x_rad - s * cmd.y_rad;
  const float y = s * cmd.x_rad + c * cmd.y_rad;
  out.x_rad = Clamp(x, -max_gimbal_rad, max_gimbal_rad);
  out.y_rad = Clamp(y, -max_gimbal_rad, max_gimbal_rad);
  return out;
}

AttitudeController::AttitudeController(const Config& config)
    : kp_(config.kp_per_s2),
      ki_(config.ki_per_s3),
      kd_(config.kd_per_s),
      integral_limit_(config.integral_limit_radps2),
      max_gimbal_(config.max_gimbal_rad),
      thrust_floor_(config.thrust_floor_n > 1e-3f ? config.thrust_floor_n : 1e-3f),
      arm_floor_(config.moment_arm_floor_m > 1e-3f ? config.moment_arm_floor_m : 1e-3f) {}

GimbalCommand AttitudeController::Update(const Vec3& e_B, const Vec3& w_B, float inertia_kgm2,
                                         float thrust_n, float moment_arm_m, float dt_s) {
  GimbalCommand cmd;
  if (!IsFinite(e_B) || !IsFinite(w_B) || !std::isfinite(inertia_kgm2) || !(dt_s > 0.0f))
    return cmd;
  const float thrust = thrust_n > thrust_floor_ ? thrust_n : thrust_floor_;  // NaN -> floor
  const float arm = moment_arm_m > arm_floor_ ? moment_arm_m : arm_floor_;
  const float k = inertia_kgm2 / (thrust * arm);  // eq. 3.8 (docs/DESIGN.md), bounded
  const float e[2] = {e_B.x, e_B.y};
  const float w[2] = {w_B.x, w_B.y};
  float* integral[2] = {&integral_.x, &integral_.y};
  float angle[2];
  bool saturated[2];
  for (int i = 0; i < 2; ++i) {
    const float alpha = -(kp_ * e[i] + ki_ * *integral[i] + kd_ * w[i]);
    const float unsaturated = -std::asin(Clamp(k * alpha, -1.0f, 1.0f));
    saturated[i] = std::fabs(unsaturated) >= max_gimbal_;
    angle[i] = Clamp(unsaturated, -max_gimbal_, max_gimbal_);
    // The integral's next increment changes alpha by -Ki e dt: skip it when that pushes further
    // into the saturation.
    const bool winds_up = saturated[i] && (-ki_ * e[i]) * alpha > 0.0f;
    if (!winds_up) *integral[i] += e[i] * dt_s;
    if (ki_ > 0.0f) {
      const float limit = integral_limit_ / ki_;
      *integral[i] = Clamp(*integral[i], -limit, limit);
    } else {
      *integral[i] = 0.0f;  // no integral action: keep the state from growing without bound
    }
  }
  cmd.x_rad = angle[0];
  cmd.y_rad = angle[1];
  cmd.saturated_x = saturated[0];
  cmd.saturated_y = saturated[1];
  return cmd;
}

}  // namespace tvc::fw
