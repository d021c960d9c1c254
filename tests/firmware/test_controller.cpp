// The attitude controller: the sign convention against tau_B = -l T (gimbal_x, gimbal_y, 0),
// saturation, anti-windup, roll independence, and a closed loop on the rigid-body double
// integrator.
#include <gtest/gtest.h>

#include <cmath>

#include "tvc/fw/config.hpp"
#include "tvc/fw/controller.hpp"
#include "tvc/fw/math.hpp"
#include "tvc/fw/units.hpp"

namespace tvc::fw {
namespace {

Config TestConfig() {
  Config c = DefaultConfig();
  c.kp_per_s2 = 25.0f;
  c.ki_per_s3 = 10.0f;
  c.kd_per_s = 8.0f;
  c.integral_limit_radps2 = 5.0f;
  return c;
}

Quat AxisAngle(Vec3 axis, float angle) {
  const float n = Norm(axis);
  return FromRotationVector((angle / n) * axis);
}

TEST(TiltError, IsTheRotationFromVerticalToBodyZ) {
  // A tilt of theta about body x (= world x here): e = (theta, 0).
  const Quat q = AxisAngle({1, 0, 0}, 0.2f);
  const Vec3 e = TiltError(q);
  EXPECT_NEAR(e.x, 0.2f, 1e-6f);
  EXPECT_NEAR(e.y, 0.0f, 1e-6f);
  // Rotating by -e (in body axes) brings body z to the vertical.
  const Quat back = q * FromRotationVector(-1.0f * e);
  const Vec3 z_W = Rotate(back, {0, 0, 1});
  EXPECT_NEAR(z_W.z, 1.0f, 1e-6f);
  // Sign-flipped quaternion: same rotation, same error.
  const Vec3 e2 = TiltError({-q.w, -q.x, -q.y, -q.z});
  EXPECT_NEAR(e2.x, e.x, 1e-6f);
  EXPECT_EQ(TiltError(Quat{}).x, 0.0f);
  EXPECT_NEAR(std::fabs(TiltError(AxisAngle({0, 1, 0}, units::kPiF)).x), units::kPiF,
              1e-3f);  // upside down
}

TEST(TiltError, RollAboutTheRocketAxisDoesNotChangeTheTilt) {
  const Quat tilt = AxisAngle({0.6f, -0.8f, 0}, 0.1f);
  for (float roll : {0.0f, 0.7f, 2.0f, -2.5f}) {
    const Quat q = tilt * AxisAngle({0, 0, 1}, roll);  // roll in the body, then tilt
    const Vec3 e_B = TiltError(q);
    EXPECT_NEAR(Norm(e_B), 0.1f, 1e-5f) << roll;
    // In the world the error axis is the same whatever the roll.
    const Vec3 e_W = Rotate(q, e_B);
    EXPECT_NEAR(e_W.x, 0.06f, 1e-5f) << roll;
    EXPECT_NEAR(e_W.y, -0.08f, 1e-5f) << roll;
  }
}

TEST(AttitudeController, CommandTorqueOpposesTheTilt) {
  // tau_B = -l T (sin gx, sin gy, 0) must equal I' alpha = -I' Kp e (no rate, no integral yet).
  const Config c = TestConfig();
  AttitudeController ctrl(c);
  const float inertia = 0.4f, thrust = 100.0f, arm = 0.4f;
  const Vec3 e{0.01f, -0.02f, 0.0f};
  const GimbalCommand cmd = ctrl.Update(e, {}, inertia, thrust, arm, 0.01f);
  const float tau_x = -arm * thrust * std::sin(cmd.x_rad);
  const float tau_y = -arm * thrust * std::sin(cmd.y_rad);
  EXPECT_NEAR(tau_x, -inertia * c.kp_per_s2 * e.x, 1e-5f);
  EXPECT_NEAR(tau_y, -inertia * c.kp_per_s2 * e.y, 1e-5f);
  EXPECT_GT(cmd.x_rad, 0.0f);  // the concrete sign: a tilt about +x gets a positive gimbal_x
  EXPECT_FALSE(cmd.saturated_x);
  // The rate term acts like the error's derivative: a rate about +x also gives +gimbal_x.
  AttitudeController ctrl2(c);
  EXPECT_GT(ctrl2.Update({}, {0.1f, 0, 0}, inertia, thrust, arm, 0.01f).x_rad, 0.0f);
}

TEST(AttitudeController, SaturatesAtTheGimbalLimitAndBoundsK) {
  const Config c = TestConfig();
  AttitudeController ctrl(c);
  const GimbalCommand big = ctrl.Update({0.5f, -0.5f, 0}, {}, 0.4f, 100.0f, 0.4f, 0.01f);
  EXPECT_FLOAT_EQ(big.x_rad, c.max_gimbal_rad);
  EXPECT_FLOAT_EQ(big.y_rad, -c.max_gimbal_rad);
  EXPECT_TRUE(big.saturated_x && big.saturated_y);
  // No thrust (or NaN): the floor bounds K; the command stays finite and within the limit.
  for (float thrust : {0.0f, -5.0f, NAN}) {
    AttitudeController c2(c);
    const GimbalCommand cmd = c2.Update({0.001f, 0, 0}, {}, 0.4f, thrust, 0.4f, 0.01f);
    EXPECT_TRUE(std::isfinite(cmd.x_rad));
    EXPECT_LE(std::fabs(cmd.x_rad), c.max_gimbal_rad);
    // With the floor: gimbal = asin(I' Kp e / (T_min l)).
    EXPECT_NEAR(cmd.x_rad, std::asin(0.4f * 25.0f * 0.001f / (c.thrust_floor_n * 0.4f)), 1e-6f);
  }
  AttitudeController c3(c);
  const GimbalCommand nan_cmd = c3.Update({NAN, 0, 0}, {}, 0.4f, 100.0f, 0.4f, 0.01f);
  EXPECT_EQ(nan_cmd.x_rad, 0.0f);
  EXPECT_EQ(c3.integral().x, 0.0f);
}

TEST(AttitudeController, IntegralStopsWhileSaturatedAndIsClamped) {
  const Config c = TestConfig();
  AttitudeController ctrl(c);
  // Saturated by a large error: the integral must not grow.
  for (int i = 0; i < 100; ++i) ctrl.Update({0.5f, 0, 0}, {}, 0.4f, 100.0f, 0.4f, 0.01f);
  EXPECT_EQ(ctrl.integral().x, 0.0f);
  // Unsaturated small error: integrates e dt.
  AttitudeController ctrl2(c);
  for (int i = 0; i < 10; ++i) ctrl2.Update({0.001f, 0, 0}, {}, 0.4f, 100.0f, 0.4f, 0.01f);
  EXPECT_NEAR(ctrl2.integral().x, 0.001f * 0.1f, 1e-7f);
  // A long small error at high thrust: the clamp |Ki int e| <= limit holds.
  AttitudeController ctrl3(c);
  for (int i = 0; i < 20000; ++i) ctrl3.Update({0.0f, 0.004f, 0}, {}, 0.01f, 1000.0f, 1.0f, 0.01f);
  EXPECT_NEAR(ctrl3.integral().y * c.ki_per_s3, c.integral_limit_radps2, 1e-4f);
}

TEST(AttitudeController, ClosedLoopDoubleIntegratorSettlesForEveryRoll) {
  // Rigid body (Euler's equations) with only the gimbal torque, from a 5 deg tilt at several roll
  // angles and tilt directions: the PD law places the poles at s^2 + Kd s + Kp (wn = 5, zeta 0.8),
  // so after 3 s (12 time constants 1/(zeta wn)) the tilt is far under 0.1 deg. Exact quaternion
  // kinematics, 1 ms steps, the controller at 100 Hz with a zero-order hold.
  Config c = TestConfig();
  c.ki_per_s3 = 0.0f;
  const float inertia = 0.4f, thrust = 120.0f, arm = 0.4f;
  constexpr float kAxial = 0.003f;
  for (float roll : {0.0f, 1.0f, 2.5f, -2.0f}) {
    for (float dir : {0.0f, 1.2f, 3.0f}) {
      AttitudeController ctrl(c);
      Quat q = AxisAngle({std::cos(dir), std::sin(dir), 0}, 5.0f * units::kDegToRadF) *
               AxisAngle({0, 0, 1}, roll);
      Vec3 w{0, 0, 0.5f};  // and a roll rate, which must not disturb pitch/yaw
      GimbalCommand cmd;
      for (int k = 0; k < 3000; ++k) {
        if (k % 10 == 0) cmd = ctrl.Update(TiltError(q), w, inertia, thrust, arm, 0.01f);
        const Vec3 tau{-arm * thrust * std::sin(cmd.x_rad), -arm * thrust * std::sin(cmd.y_rad), 0};
        // Euler's equations, I = diag(I', I', I_axial): I dw/dt = tau - w x (I w).
        const Vec3 h{inertia * w.x, inertia * w.y, kAxial * w.z};
        const Vec3 dh = tau - Cross(w, h);
        w = w + 0.001f * Vec3{dh.x / inertia, dh.y / inertia, dh.z / kAxial};
        q = Normalized(q * FromRotationVector(0.001f * w));
      }
      EXPECT_LT(Norm(TiltError(q)), 0.1f * units::kDegToRadF) << roll << " " << dir;
    }
  }
}

// The roll lead: the config's roll_lead_s, half a tick and the Butterworth's low-frequency delay
// sqrt(2) / (2 pi fc); nothing at all without roll_lead_s.
TEST(RollLead, AddsHalfATickAndTheFiltersDelay) {
  Config c = TestConfig();
  c.control_rate_hz = 100.0f;
  c.cutoff_hz = 15.0f;
  EXPECT_EQ(RollLead(c), 0.0f);
  c.roll_lead_s = 0.05f;
  const float expected = 0.05f + 0.005f + std::sqrt(2.0f) / (2.0f * units::kPiF * 15.0f);
  EXPECT_NEAR(RollLead(c), expected, 1e-6f);
}

// The command turned by -p * lead about body z: its direction by exactly that angle, its length
// kept below the limit, the per-axis limit held, and untouched without a lead or a roll.
TEST(RollLead, TurnsTheCommandAgainstTheRoll) {
  GimbalCommand cmd;
  cmd.x_rad = 0.02f;
  cmd.y_rad = -0.01f;
  const float p = 12.0f, lead = 0.06f, limit = 0.1f;
  const GimbalCommand t = TurnAgainstRoll(cmd, p, lead, limit);
  const float turned = std::atan2(t.y_rad, t.x_rad) - std::atan2(cmd.y_rad, cmd.x_rad);
  EXPECT_NEAR(turned, -p * lead, 1e-5f);
  EXPECT_NEAR(std::hypot(t.x_rad, t.y_rad), std::hypot(cmd.x_rad, cmd.y_rad), 1e-7f);
  const GimbalCommand same = TurnAgainstRoll(cmd, 0.0f, lead, limit);
  EXPECT_EQ(same.x_rad, cmd.x_rad);
  EXPECT_EQ(same.y_rad, cmd.y_rad);
  const GimbalCommand off = TurnAgainstRoll(cmd, p, 0.0f, limit);
  EXPECT_EQ(off.x_rad, cmd.x_rad);
  EXPECT_EQ(off.y_rad, cmd.y_rad);
  GimbalCommand corner;
  corner.x_rad = corner.y_rad = limit;  // both axes at the stop: the turn may not exceed it
  const GimbalCommand c2 = TurnAgainstRoll(corner, 10.0f, 0.05f, limit);
  EXPECT_LE(std::abs(c2.x_rad), limit);
  EXPECT_LE(std::abs(c2.y_rad), limit);
}

}  // namespace
}  // namespace tvc::fw
