// The ascent estimator on synthetic inputs with closed-form answers, and the mass model.
#include <gtest/gtest.h>

#include <cmath>

#include "tvc/fw/config.hpp"
#include "tvc/fw/estimator.hpp"
#include "tvc/fw/math.hpp"
#include "tvc/fw/state_machine.hpp"
#include "tvc/fw/units.hpp"

namespace tvc::fw {
namespace {

TEST(Estimator, MassPropertiesOfTheLoadedRocket) {
  const Config c = DefaultConfig();
  const Estimator e(c);
  const double m = 1.9 + 0.215 + 0.272;
  const double cg = (1.9 * 0.85 + 0.487 * 1.334) / m;
  const double l2 = 0.232 * 0.232 / 12.0;
  const double inertia = 0.30 + 1.9 * (0.85 - cg) * (0.85 - cg) + 0.215 * (0.019 * 0.019 / 2 + l2) +
                         0.272 * (0.019 * 0.019 / 4 + l2) + 0.487 * (1.334 - cg) * (1.334 - cg);
  // Float arithmetic on O(1) figures: 1e-6 relative.
  EXPECT_NEAR(e.mass_kg(), m, 1e-5);
  EXPECT_NEAR(e.cg_m(), cg, 1e-5);
  EXPECT_NEAR(e.inertia_transverse_kgm2(), inertia, 1e-5);
  EXPECT_NEAR(e.moment_arm_m(), 1.35 - cg, 1e-5);
}

TEST(Estimator, ConstantSpecificForceAtRestGivesThrustAndMassInClosedForm) {
  // No drag (cd = 0), vertical, constant axial specific force f: T = m f exactly each step, and
  // dm/dt = -m f / v_e, so m(t) = m0 exp(-f t / v_e) (Euler steps: (1 - f dt / v_e)^n; with
  // f dt / v_e = 2.8e-4 the two differ by 1e-8 relative over the test, far under float's 6e-8
  // per operation times 100 steps).
  Config c = DefaultConfig();
  c.cd = 0.0f;
  c.propellant_mass_kg = 0.272f;
  Estimator e(c);
  const float f = 50.0f;
  const float dt = 0.01f;
  const double m0 = 1.9 + 0.215 + 0.272;
  for (int i = 0; i < 100; ++i) e.Update(Quat{}, {0.0f, 0.0f, f}, 0.0f, dt);
  const double burnt_mass = m0 * (1.0 - std::pow(1.0 - f * dt / c.exhaust_velocity_mps, 100));
  EXPECT_NEAR(e.mass_kg(), m0 - burnt_mass, 1e-5);
  EXPECT_NEAR(e.thrust_n(), e.mass_kg() * f / (1.0 - f * dt / c.exhaust_velocity_mps), 1e-3);
  // Velocity: (f - g) t straight up.
  EXPECT_NEAR(e.v_W().z, (f - units::kG0) * 1.0, 1e-3);
  EXPECT_NEAR(e.v_W().x, 0.0, 1e-6);
}

TEST(Estimator, DragIsAddedToThrustAndUsesTheBodyVelocity) {
  // Tilted 30 deg about x, specific force along body z only: a_W = R f - g. After one step,
  // D = 1/2 rho |v|^2 Cd A with rho the ISA density at the altitude given, and T = m f + D.
  const Config c = DefaultConfig();
  Estimator e(c);
  const float angle = 0.5235988f;
  const Quat q{std::cos(angle / 2), std::sin(angle / 2), 0, 0};
  const float f = 30.0f, dt = 0.01f, h = 1500.0f;
  const float m_before = e.mass_kg();
  e.Update(q, {0, 0, f}, h, dt);
  const Vec3 a_W{0.0f, -f * std::sin(angle), f * std::cos(angle) - units::kG0F};
  EXPECT_NEAR(e.a_W().y, a_W.y, 1e-4f);
  EXPECT_NEAR(e.a_W().z, a_W.z, 1e-4f);
  const Vec3 v_W = dt * a_W;
  const Vec3 v_B = RotateInverse(q, v_W);
  EXPECT_NEAR(e.v_B().z, v_B.z, 1e-6f);
  const double rho = 1.225 * std::pow(1.0 - 0.0065 * h / 288.15, 4.2558797);
  EXPECT_NEAR(Estimator::AirDensity(h), rho, 1e-5);
  const double drag = 0.5 * rho * Dot(v_W, v_W) * c.cd * c.reference_area_m2;
  EXPECT_NEAR(e.drag_n(), drag, 1e-7);
  EXPECT_NEAR(e.thrust_n(), m_before * f + drag, 1e-4);
}

TEST(Estimator, DragFollowsTheMachCurve) {
  // A curve doubling C_d from Mach 0.05 to 0.15; vertical, after 1 s at f = g + 40 m/s^2 the
  // speed is 40 m/s, Mach 0.120 at 1500 m (a = sqrt(1.4 R (288.15 - 9.75)) = 334.5 m/s):
  // r = 1 + (0.120 - 0.05) / 0.1 = 1.70.
  Config c = DefaultConfig();
  c.drag_curve_count = 3;
  const float mach[] = {0.05f, 0.15f, 1.0f}, ratio[] = {1.0f, 2.0f, 2.0f};
  for (int i = 0; i < 3; ++i) {
    c.drag_curve_mach[i] = mach[i];
    c.drag_curve_ratio[i] = ratio[i];
  }
  Estimator curved(c);
  Estimator flat(DefaultConfig());
  const float h = 1500.0f;
  for (int i = 0; i < 100; ++i) {
    curved.Update(Quat{}, {0, 0, 49.80665f}, h, 0.01f);
    flat.Update(Quat{}, {0, 0, 49.80665f}, h, 0.01f);
  }
  const double speed = curved.v_B().z;
  EXPECT_NEAR(speed, 40.0, 1e-3);
  const double a = std::sqrt(1.4 * 287.05287 * (288.15 - 0.0065 * h));
  EXPECT_NEAR(Estimator::SpeedOfSound(h), a, 1e-3);
  const double r = 1.0 + (speed / a - 0.05) / 0.1;
  EXPECT_NEAR(curved.drag_n() / flat.drag_n(), r, 1e-4);
}

TEST(Estimator, ThrustIsNeverNegativeAndPropellantNeverBelowZero) {
  Config c = DefaultConfig();
  Estimator e(c);
  e.Update(Quat{}, {0, 0, -20.0f}, 0.0f, 0.01f);  // decelerating harder than drag could
  EXPECT_EQ(e.thrust_n(), 0.0f);
  for (int i = 0; i < 100000; ++i) e.Update(Quat{}, {0, 0, 200.0f}, 0.0f, 0.01f);
  EXPECT_EQ(e.propellant_kg(), 0.0f);
  EXPECT_NEAR(e.mass_kg(), 1.9 + 0.215, 1e-6);
}

TEST(Estimator, NonFiniteInputLeavesTheStateAlone) {
  const Config c = DefaultConfig();
  Estimator e(c);
  e.Update(Quat{}, {0, 0, 20.0f}, 0.0f, 0.01f);
  const Vec3 v = e.v_W();
  const float m = e.mass_kg();
  e.Update(Quat{}, {NAN, 0, 20.0f}, 0.0f, 0.01f);
  e.Update(Quat{NAN, 0, 0, 0}, {0, 0, 20.0f}, 0.0f, 0.01f);
  e.Update(Quat{}, {0, 0, 20.0f}, 0.0f, NAN);
  EXPECT_EQ(e.v_W().z, v.z);
  EXPECT_EQ(e.mass_kg(), m);
  e.Update(Quat{}, {0, 0, 20.0f}, NAN, 0.01f);  // unknown altitude: sea-level density
  EXPECT_TRUE(std::isfinite(e.thrust_n()));
}

// A constant nominal thrust F from ignition (the launch detection then lags ignition by 0) and
// no drag: the clipped-accelerometer path must give T = F, m(t) = m0 - F t / v_e and the rocket
// equation's speed v(t) = -v_e ln(1 - F t / (m0 v_e)) - g t.
Config ConstantThrustConfig(float thrust_n) {
  Config c = DefaultConfig();
  c.cd = 0.0f;
  c.thrust_curve_count = 2;
  c.thrust_curve_time_s[0] = 0.0f;
  c.thrust_curve_time_s[1] = 5.0f;
  c.thrust_curve_n[0] = thrust_n;
  c.thrust_curve_n[1] = thrust_n;
  return c;
}

TEST(Estimator, ClippedReadingTakesTheNominalThrustInClosedForm) {
  const float F = 150.0f;  // about 6.4 g on the loaded rocket: the 4 g accelerometer clips
  const Config c = ConstantThrustConfig(F);
  Estimator e(c);
  const float clipped = 4.0f * units::kG0F;
  const float dt = 0.01f;
  const double m0 = 1.9 + 0.215 + 0.272, ve = c.exhaust_velocity_mps, g = units::kG0;
  for (int k = 0; k < 100; ++k) {
    e.Update(Quat{}, {0.0f, 0.0f, clipped}, 0.0f, dt, true, static_cast<float>(k) * dt);
    ASSERT_TRUE(e.clipped());
    // No drag: T = m (F / m) exactly, but for float rounding (1e-6 relative).
    ASSERT_NEAR(e.thrust_n(), F, 1e-3) << k;
  }
  const double t = 1.0;
  // Mass: linear in t, float sums of 100 steps: 1e-5 kg.
  EXPECT_NEAR(e.mass_kg(), m0 - F * t / ve, 1e-5);
  // Speed: Euler steps on an acceleration rising at F^2 / (m^2 v_e) = 2.2 m/s^3 lag the exact
  // integral by dt/2 of that rise times t: 0.011 m/s; float sums add 1e-3.
  const double v = -ve * std::log(1.0 - F * t / (m0 * ve)) - g * t;
  EXPECT_NEAR(e.v_W().z, v, 0.02);
  EXPECT_NEAR(e.axial_specific_force_mps2(), F / (m0 - F * (t - dt) / ve), 1e-3);
}

TEST(Estimator, ClippedReadingWithDragAndTheLaunchDelay) {
  // The default motor: the predicted specific force is (T_nom(t + delay) - D) / m, so the thrust
  // reported is T_nom to within the one-tick-old drag (D changes by a few 0.1 N per tick here).
  const Config c = DefaultConfig();
  ASSERT_GE(c.thrust_curve_count, 2u);
  Estimator e(c);
  const float delay = LaunchDetectDelay(c);
  const float dt = 0.01f;
  uint32_t hint = 0;
  for (int k = 0; k < 150; ++k) {
    const float t = static_cast<float>(k) * dt;
    e.Update(Quat{}, {0.0f, 0.0f, c.accel_clip_mps2 + 0.05f}, 0.0f, dt, true, t);
    const float nominal = NominalThrust(c, t + delay, hint);
    const float predicted = (nominal - e.drag_n()) / e.mass_kg();
    if (predicted > c.accel_clip_mps2 + 0.05f) {
      // The drag's one-tick change: dD = rho v a Cd A dt = 1.225 * 80 * 60 * 0.002 * 0.01 < 0.15 N.
      EXPECT_NEAR(e.thrust_n(), nominal, 0.2f) << k;
    }
  }
  EXPECT_TRUE(e.clipped());
  EXPECT_GT(e.v_W().z, 50.0f);  // 1.5 s at 5-6 g: the clipped reading alone would give 44 m/s
}

TEST(Estimator, UnclippedUnpoweredOrUntimedReadingsAreUsedAsTheyAre) {
  const Config c = ConstantThrustConfig(150.0f);
  const float m0 = 1.9f + 0.215f + 0.272f;
  // Below the band, above it (a wider-range sensor), or no launch time: the reading.
  for (const float f : {30.0f, c.accel_clip_max_mps2 + 1.0f}) {
    Estimator e(c);
    e.Update(Quat{}, {0, 0, f}, 0.0f, 0.01f, true, 0.5f);
    EXPECT_FALSE(e.clipped());
    EXPECT_NEAR(e.thrust_n(), m0 * f, 1e-3f);
  }
  for (const float t : {-1.0f, NAN}) {
    Estimator e(c);
    e.Update(Quat{}, {0, 0, c.accel_clip_mps2}, 0.0f, 0.01f, true, t);
    EXPECT_FALSE(e.clipped());
    EXPECT_NEAR(e.thrust_n(), m0 * c.accel_clip_mps2, 1e-3f);
  }
  // The clipped reading is a lower bound: a nominal curve predicting less does not lower it.
  {
    Estimator e(ConstantThrustConfig(50.0f));
    e.Update(Quat{}, {0, 0, c.accel_clip_mps2}, 0.0f, 0.01f, true, 0.5f);
    EXPECT_TRUE(e.clipped());
    EXPECT_NEAR(e.thrust_n(), m0 * c.accel_clip_mps2, 1e-3f);
  }
  // Unpowered: thrust 0, no propellant burnt, the velocity still integrated.
  Estimator e(c);
  e.Update(Quat{}, {0, 0, 30.0f}, 0.0f, 0.01f, false, 20.0f);
  EXPECT_EQ(e.thrust_n(), 0.0f);
  EXPECT_EQ(e.propellant_kg(), c.propellant_mass_kg);
  EXPECT_NEAR(e.v_W().z, (30.0f - units::kG0F) * 0.01f, 1e-6f);
}

TEST(Estimator, SpeedStaysBoundedOnGarbage) {
  const Config c = DefaultConfig();
  Estimator e(c);
  for (int k = 0; k < 1000; ++k) e.Update(Quat{}, {1e30f, -1e30f, 1e30f}, 0.0f, 0.01f);
  EXPECT_LE(Norm(e.v_W()), Estimator::kMaxSpeed_mps * 1.0001f);
  EXPECT_TRUE(std::isfinite(e.thrust_n()));
  EXPECT_TRUE(std::isfinite(e.drag_n()));
  EXPECT_TRUE(std::isfinite(e.mass_kg()));
}

TEST(Estimator, NominalCurveLookupAndLaunchDelay) {
  const Config c = DefaultConfig();
  uint32_t hint = 0;
  EXPECT_EQ(NominalThrust(c, -0.1f, hint), 0.0f);
  EXPECT_NEAR(NominalThrust(c, 0.12f, hint), 150.0f, 1e-4f);                        // a table point
  EXPECT_NEAR(NominalThrust(c, 0.1565f, hint), 0.5f * (150.0f + 147.857f), 1e-3f);  // midway
  EXPECT_NEAR(NominalThrust(c, 0.0275f, hint), 0.5f * (0.357f + 138.571f), 1e-3f);  // backwards
  EXPECT_EQ(NominalThrust(c, 9.0f, hint), 0.0f);
  EXPECT_NEAR(NominalBurnTime(c), 8.604f, 1e-6f);
  // Lift-off plus the detector's 2 m/s^2: m0 (g + 2) on the first segment past it.
  const double threshold = (1.9 + 0.215 + 0.272) * (units::kG0 + 2.0);
  EXPECT_NEAR(LaunchDetectDelay(c), 0.009 + (threshold - 0.357) / (138.571 - 0.357) * 0.037, 1e-6);
  Config none = c;
  none.thrust_curve_count = 0;
  EXPECT_EQ(LaunchDetectDelay(none), 0.0f);
  EXPECT_EQ(NominalBurnTime(none), 0.0f);
}

// Burnout: a low thrust early in the burn waits for burnout_min_fraction of the nominal burn; a
// thrust near zero (a failed motor) ends the burn after cato_hold_s wherever it happens.
TEST(StateMachine, BurnoutWaitsForTheNominalTailOffUnlessTheMotorFailed) {
  const Config c = DefaultConfig();
  const float earliest_s = c.burnout_min_fraction * NominalBurnTime(c) - LaunchDetectDelay(c);
  for (const bool failed : {false, true}) {
    StateMachine sm(c);
    StateMachineInputs in;
    in.imu_valid = true;
    in.altitude_valid = true;
    in.lin_accel_mps2 = 30.0f;
    in.thrust_n = 100.0f;
    uint32_t t = 0;
    for (int i = 0; i < 20; ++i, t += 10000) {
      in.time_us = t;
      sm.Update(in);
    }
    ASSERT_EQ(sm.state(), FlightState::kAscent);
    in.altitude_agl_m = 2.0f * c.launch_confirm_agl_m;  // climbing: a confirmed launch
    in.thrust_n = failed ? 0.5f * c.cato_thrust_n : 0.5f * (c.cato_thrust_n + c.burnout_thrust_n);
    float cruise_at = -1.0f;
    for (int i = 0; i < 1000 && cruise_at < 0.0f; ++i, t += 10000) {
      in.time_us = t;
      if (sm.Update(in) == FlightState::kCruise) cruise_at = sm.TimeSinceLaunch(t);
    }
    const float low_since = 0.2f - 0.01f;  // the first tick with the low thrust, after launch
    if (failed) {
      EXPECT_NEAR(cruise_at, low_since + c.cato_hold_s, 0.011f);  // one tick
    } else {
      EXPECT_NEAR(cruise_at, earliest_s, 0.011f);
    }
  }
}

}  // namespace
}  // namespace tvc::fw
