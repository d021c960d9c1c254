// Tests of the gimbal actuator: each element of the chain in isolation, with the others made
// transparent (no play, no resolution, a lag much faster or a rate limit much higher than needed).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tvc/core/gimbal_actuator.hpp"
#include "tvc/core/math.hpp"

namespace tvc {
namespace {

// The lag is discretised exactly and the rate limit is exact per step, so closed forms hold to
// rounding accumulated over a few hundred steps.
constexpr double kExact = 1e-12;

GimbalParams Ideal() {
  GimbalParams p;
  p.deadband_deg = 0.0;
  p.resolution_deg = 0.0;
  p.rate_limit_dps = 1e6;
  p.update_hz = 1000.0;
  return p;
}

// Runs from t0 for `steps` steps of dt, commanding (gx, gy) before each step.
double Drive(GimbalActuator& g, double gx, double gy, double t0, double dt, int steps) {
  double t = t0;
  for (int i = 0; i < steps; ++i) {
    g.Command(gx, gy);
    g.Step(dt, t);
    t += dt;
  }
  return t;
}

TEST(GimbalActuator, FirstOrderLagTimeConstant) {
  GimbalParams p = Ideal();
  p.time_constant_s = 0.025;
  GimbalActuator g(p, {0.0, 0.0});
  const double c = 2.0 * kDegToRad;
  Drive(g, c, -c, 0.0, 0.001, 25);  // one time constant
  EXPECT_NEAR(g.angle_x_rad(), c * (1.0 - std::exp(-1.0)), kExact);
  EXPECT_NEAR(g.angle_y_rad(), -c * (1.0 - std::exp(-1.0)), kExact);
  Drive(g, c, -c, 0.025, 0.001, 75);  // four time constants in all
  EXPECT_NEAR(g.angle_x_rad(), c * (1.0 - std::exp(-4.0)), kExact);
}

TEST(GimbalActuator, RateLimitSlope) {
  GimbalParams p = Ideal();
  p.time_constant_s = 0.025;
  p.rate_limit_dps = 90.0;
  GimbalActuator g(p, {0.0, 0.0});
  // A 4 deg step asks for 160 deg/s at first (4 deg / 25 ms): the limit holds it to 90 deg/s until
  // the lag's own rate (4 deg - x) / tau falls below 90 deg/s, i.e. until x = 1.75 deg.
  Drive(g, 4.0 * kDegToRad, 0.0, 0.0, 0.001, 10);
  EXPECT_NEAR(g.angle_x_rad(), 0.9 * kDegToRad, kExact);
  Drive(g, 4.0 * kDegToRad, 0.0, 0.01, 0.001, 5);
  EXPECT_NEAR(g.angle_x_rad(), 1.35 * kDegToRad, kExact);
  EXPECT_NEAR(g.angle_y_rad(), 0.0, kExact);
}

TEST(GimbalActuator, AngleLimitAndSaturation) {
  GimbalParams p = Ideal();
  GimbalActuator g(p, {0.0, 0.0});
  EXPECT_FALSE(g.saturated());
  Drive(g, 10.0 * kDegToRad, -3.0 * kDegToRad, 0.0, 0.001, 500);
  EXPECT_NEAR(g.latched_x_rad(), 5.0 * kDegToRad, kExact);
  EXPECT_NEAR(g.angle_x_rad(), 5.0 * kDegToRad, 1e-9);
  EXPECT_NEAR(g.angle_y_rad(), -3.0 * kDegToRad, 1e-9);
  EXPECT_TRUE(g.saturated());
  Drive(g, 1.0 * kDegToRad, -3.0 * kDegToRad, 0.5, 0.001, 500);
  EXPECT_FALSE(g.saturated());
  // A zero offset can drive the nozzle into its stop although the command is inside the limit.
  GimbalActuator off(p, {0.5 * kDegToRad, 0.0});
  Drive(off, 4.8 * kDegToRad, 0.0, 0.0, 0.001, 500);
  EXPECT_NEAR(off.angle_x_rad(), 5.0 * kDegToRad, kExact);
  EXPECT_TRUE(off.saturated());
}

TEST(GimbalActuator, ZeroOffsetShiftsTheNeutral) {
  GimbalActuator g(Ideal(), {0.2 * kDegToRad, -0.1 * kDegToRad});
  EXPECT_NEAR(g.angle_x_rad(), 0.2 * kDegToRad, kExact);
  Drive(g, 1.0 * kDegToRad, 1.0 * kDegToRad, 0.0, 0.001, 1000);
  EXPECT_NEAR(g.angle_x_rad(), 1.2 * kDegToRad, 1e-9);
  EXPECT_NEAR(g.angle_y_rad(), 0.9 * kDegToRad, 1e-9);
}

TEST(GimbalActuator, CommandResolution) {
  GimbalParams p = Ideal();
  p.resolution_deg = 0.05;
  GimbalActuator g(p, {0.0, 0.0});
  Drive(g, 0.123 * kDegToRad, 0.126 * kDegToRad, 0.0, 0.001, 1);
  EXPECT_NEAR(g.latched_x_rad(), 0.10 * kDegToRad, kExact);
  EXPECT_NEAR(g.latched_y_rad(), 0.15 * kDegToRad, kExact);
  Drive(g, -0.024 * kDegToRad, -0.026 * kDegToRad, 0.001, 0.001, 1);
  EXPECT_NEAR(g.latched_x_rad(), 0.0, kExact);
  EXPECT_NEAR(g.latched_y_rad(), -0.05 * kDegToRad, kExact);
}

TEST(GimbalActuator, DeadbandCostsItsWidthOnReversal) {
  GimbalParams p = Ideal();
  p.deadband_deg = 0.1;
  p.time_constant_s = 0.001;
  GimbalActuator g(p, {0.0, 0.0});
  // Coming up to 1 deg, the set point trails the command by half the band.
  double t = Drive(g, 1.0 * kDegToRad, 0.0, 0.0, 0.001, 200);
  EXPECT_NEAR(g.angle_x_rad(), 0.95 * kDegToRad, 1e-9);
  // A reversal inside the band does nothing ...
  t = Drive(g, 0.92 * kDegToRad, 0.0, t, 0.001, 200);
  EXPECT_NEAR(g.angle_x_rad(), 0.95 * kDegToRad, 1e-9);
  // ... and past it the set point trails from the other side.
  t = Drive(g, 0.5 * kDegToRad, 0.0, t, 0.001, 200);
  EXPECT_NEAR(g.angle_x_rad(), 0.55 * kDegToRad, 1e-9);
  Drive(g, 0.5 * kDegToRad + 0.1 * kDegToRad, 0.0, t, 0.001, 200);
  EXPECT_NEAR(g.angle_x_rad(), 0.55 * kDegToRad, 1e-9);
}

TEST(GimbalActuator, CommandHeldBetweenUpdates) {
  GimbalParams p = Ideal();
  p.update_hz = 100.0;
  GimbalActuator g(p, {0.0, 0.0});
  double t = 0.0;
  g.Step(0.001, t);  // tick 0 latches the (zero) command
  for (int i = 1; i < 10; ++i) {
    t = i * 0.001;
    g.Command(1.0 * kDegToRad, 0.0);
    g.Step(0.001, t);
    EXPECT_EQ(g.latched_x_rad(), 0.0) << "t = " << t;
    EXPECT_EQ(g.angle_x_rad(), 0.0);
  }
  g.Step(0.001, 0.010);  // tick 1
  EXPECT_NEAR(g.latched_x_rad(), 1.0 * kDegToRad, kExact);
  g.Command(2.0 * kDegToRad, 0.0);
  g.Step(0.001, 0.011);
  EXPECT_NEAR(g.latched_x_rad(), 1.0 * kDegToRad, kExact);
}

TEST(GimbalActuator, NaNCommandKeepsTheLastOne) {
  GimbalActuator g(Ideal(), {0.0, 0.0});
  Drive(g, 1.0 * kDegToRad, 1.0 * kDegToRad, 0.0, 0.001, 10);
  Drive(g, std::nan(""), 2.0 * kDegToRad, 0.01, 0.001, 10);
  EXPECT_NEAR(g.latched_x_rad(), 1.0 * kDegToRad, kExact);
  EXPECT_NEAR(g.latched_y_rad(), 2.0 * kDegToRad, kExact);
  EXPECT_TRUE(std::isfinite(g.angle_x_rad()));
}

TEST(GimbalActuator, BacklashIsADeadZoneOfItsWidthBetweenHornAndNozzle) {
  GimbalParams p = Ideal();
  p.time_constant_s = 0.001;
  GimbalVariation v;
  v.backlash_deg = 0.3;
  GimbalActuator g(p, {0.0, 0.0}, v);
  // Coming up to 1 deg the horn reaches 1 deg and the nozzle trails it by half the play.
  double t = Drive(g, 1.0 * kDegToRad, 0.0, 0.0, 0.001, 200);
  EXPECT_NEAR(g.horn_x_rad(), 1.0 * kDegToRad, 1e-9);
  EXPECT_NEAR(g.angle_x_rad(), 0.85 * kDegToRad, 1e-9);
  // A reversal by less than the full width (0.3 deg) leaves the nozzle where it is ...
  t = Drive(g, 0.71 * kDegToRad, 0.0, t, 0.001, 200);
  EXPECT_NEAR(g.horn_x_rad(), 0.71 * kDegToRad, 1e-9);
  EXPECT_NEAR(g.angle_x_rad(), 0.85 * kDegToRad, 1e-9);
  // ... one by more moves it, half the play on the other side of the horn.
  Drive(g, 0.5 * kDegToRad, 0.0, t, 0.001, 200);
  EXPECT_NEAR(g.angle_x_rad(), 0.65 * kDegToRad, 1e-9);
}

TEST(GimbalActuator, DeadbandAndBacklashAddOnReversal) {
  GimbalParams p = Ideal();
  p.time_constant_s = 0.001;
  p.deadband_deg = 0.1;
  GimbalVariation v;
  v.extra_deadband_deg = 0.1;  // 0.2 in all
  v.backlash_deg = 0.3;
  GimbalActuator g(p, {0.0, 0.0}, v);
  double t = Drive(g, 1.0 * kDegToRad, 0.0, 0.0, 0.001, 200);
  EXPECT_NEAR(g.angle_x_rad(), (1.0 - 0.1 - 0.15) * kDegToRad, 1e-9);
  // The nozzle stands still until the command has come back by 0.2 + 0.3 deg.
  t = Drive(g, 0.51 * kDegToRad, 0.0, t, 0.001, 200);
  EXPECT_NEAR(g.angle_x_rad(), 0.75 * kDegToRad, 1e-9);
  Drive(g, 0.3 * kDegToRad, 0.0, t, 0.001, 200);
  EXPECT_NEAR(g.angle_x_rad(), (0.3 + 0.1 + 0.15) * kDegToRad, 1e-9);
}

TEST(GimbalActuator, VariationScalesTheRateLimitSlopeAndTheTimeConstant) {
  // Rate limit 90 deg/s at x0.5: a large step ramps at 45 deg/s (the lag is made much faster).
  GimbalParams p = Ideal();
  p.time_constant_s = 0.0;
  p.rate_limit_dps = 90.0;
  GimbalVariation v;
  v.rate_limit_scale = 0.5;
  GimbalActuator g(p, {0.0, 0.0}, v);
  EXPECT_NEAR(g.rate_limit_rad_s(), 45.0 * kDegToRad, kExact);
  Drive(g, 4.0 * kDegToRad, 0.0, 0.0, 0.001, 20);
  EXPECT_NEAR(g.angle_x_rad(), 45.0 * kDegToRad * 0.020, kExact);
  // Time constant 25 ms at x4: 100 ms; after 100 ms the step is 1 - 1/e done.
  GimbalParams q = Ideal();
  q.time_constant_s = 0.025;
  GimbalVariation w;
  w.time_constant_scale = 4.0;
  GimbalActuator h(q, {0.0, 0.0}, w);
  Drive(h, 1.0 * kDegToRad, 0.0, 0.0, 0.001, 100);
  EXPECT_NEAR(h.angle_x_rad(), 1.0 * kDegToRad * (1.0 - std::exp(-1.0)), kExact);
}

TEST(GimbalActuator, LinkageGainScalesTheNozzleAngle) {
  GimbalVariation v;
  v.linkage_gain = {1.05, 0.95};
  GimbalActuator g(Ideal(), {0.0, 0.0}, v);
  Drive(g, 2.0 * kDegToRad, 2.0 * kDegToRad, 0.0, 0.001, 1000);
  EXPECT_NEAR(g.angle_x_rad(), 2.1 * kDegToRad, 1e-9);
  EXPECT_NEAR(g.angle_y_rad(), 1.9 * kDegToRad, 1e-9);
}

TEST(GimbalActuator, RefreshRateIsAZeroOrderHoldAtTheFrameStarts) {
  // 50 Hz frames starting at (k + 0.3) / 50 s: a command ramp written every millisecond is held
  // at its value at the last frame start, a staircase of 20 ms steps.
  GimbalParams p = Ideal();
  GimbalVariation v;
  v.update_hz = 50.0;
  v.update_phase = 0.3;
  GimbalActuator g(p, {0.0, 0.0}, v);
  EXPECT_EQ(g.update_hz(), 50.0);
  const double rate = 10.0 * kDegToRad;  // command ramp, rad/s
  for (int i = 0; i < 200; ++i) {
    const double t = i * 0.001;
    g.Command(rate * t, 0.0);
    g.Step(0.001, t);
    // Frames start at 6, 26, 46, ... ms; before the first the servo holds 0.
    const double frames = std::floor((t + 1e-9) * 50.0 - 0.3);
    const double expected = frames < 0.0 ? 0.0 : rate * (frames + 0.3) / 50.0;
    EXPECT_NEAR(g.latched_x_rad(), expected, 1e-12) << "t = " << t;
  }
}

TEST(GimbalActuator, EventsInsideAStepAreTakenAtTheirTimes) {
  // One 10 ms step: the command arrives at 1 ms, the frame starts at 3 ms (100 Hz, phase 0.3),
  // then the nozzle moves for 7 ms. Pure lag: x = c (1 - exp(-7 ms / tau)).
  GimbalParams p = Ideal();
  p.update_hz = 100.0;
  p.time_constant_s = 0.02;
  GimbalVariation v;
  v.update_phase = 0.3;
  GimbalActuator g(p, {0.0, 0.0}, v);
  g.Step(0.0, 0.0);
  const double c = 1.0 * kDegToRad;
  g.Command(c, 0.0, 0.001);
  g.Step(0.010, 0.0);
  EXPECT_NEAR(g.angle_x_rad(), c * (1.0 - std::exp(-0.007 / 0.02)), kExact);
  // Stepping the same in 1 ms steps gives the same angles at every 10 ms (the exact lag composes).
  GimbalActuator fine(p, {0.0, 0.0}, v);
  GimbalActuator coarse(p, {0.0, 0.0}, v);
  for (int k = 0; k < 20; ++k) {
    const double cmd = std::sin(0.7 * k) * 2.0 * kDegToRad;
    const double arrive = 0.01 * k + 0.0004 * (k % 7);
    fine.Command(cmd, -cmd, arrive);
    coarse.Command(cmd, -cmd, arrive);
    coarse.Step(0.01, 0.01 * k);
    for (int i = 0; i < 10; ++i) fine.Step(0.001, 0.01 * k + 0.001 * i);
    EXPECT_NEAR(fine.angle_x_rad(), coarse.angle_x_rad(), 1e-12) << k;
    EXPECT_NEAR(fine.angle_y_rad(), coarse.angle_y_rad(), 1e-12) << k;
  }
}

TEST(GimbalActuator, MeanAngleIsTheAverageOverTheStep) {
  // Rate-limited motion is linear, so the trapezoidal mean is exact: starting at the 3 ms frame,
  // 90 deg/s for 7 ms ends at 0.63 deg, a mean of 0.5 * 0.63 * 7 / 10 deg over the step.
  GimbalParams p = Ideal();
  p.time_constant_s = 0.0;
  p.rate_limit_dps = 90.0;
  p.update_hz = 100.0;
  GimbalVariation v;
  v.update_phase = 0.3;
  GimbalActuator g(p, {0.0, 0.0}, v);
  g.Step(0.0, 0.0);
  g.Command(3.0 * kDegToRad, 0.0, 0.0);
  g.Step(0.010, 0.0);
  EXPECT_NEAR(g.angle_x_rad(), 0.63 * kDegToRad, kExact);
  EXPECT_NEAR(g.mean_angles_rad()[0], 0.5 * 0.63 * 0.7 * kDegToRad, kExact);
  EXPECT_NEAR(g.mean_angles_rad()[1], 0.0, kExact);
}

TEST(GimbalActuator, RejectsBadParameters) {
  GimbalParams p;
  p.max_angle_deg = 0.0;
  EXPECT_THROW(GimbalActuator(p, {0.0, 0.0}), std::runtime_error);
  p = GimbalParams{};
  p.update_hz = -1.0;
  EXPECT_THROW(GimbalActuator(p, {0.0, 0.0}), std::runtime_error);
  p = GimbalParams{};
  p.time_constant_s = std::nan("");
  EXPECT_THROW(GimbalActuator(p, {0.0, 0.0}), std::runtime_error);
  GimbalVariation v;
  v.backlash_deg = -0.1;
  EXPECT_THROW(GimbalActuator(GimbalParams{}, {0.0, 0.0}, v), std::runtime_error);
  v = GimbalVariation{};
  v.update_phase = 1.0;
  EXPECT_THROW(GimbalActuator(GimbalParams{}, {0.0, 0.0}, v), std::runtime_error);
  v = GimbalVariation{};
  v.rate_limit_scale = 0.0;
  EXPECT_THROW(GimbalActuator(GimbalParams{}, {0.0, 0.0}, v), std::runtime_error);
  v = GimbalVariation{};
  v.linkage_gain[1] = std::nan("");
  EXPECT_THROW(GimbalActuator(GimbalParams{}, {0.0, 0.0}, v), std::runtime_error);
}

}  // namespace
}  // namespace tvc
