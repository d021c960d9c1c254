// Tests of the per-flight disturbance draw: nominal switch, determinism, independence of the
// quantities, distributions, and errors for bad spreads.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core_test_util.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"

namespace tvc {
namespace {

TEST(SampleDisturbances, NominalTurnsEveryDisturbanceOffButKeepsTheSensors) {
  Scenario s = test::ClubFieldScenario();
  s.nominal = true;
  s.sensors.baro_noise_m = 0.7;
  const Disturbances d = SampleDisturbances(s, 1, 0);
  const VehicleVariation& v = d.vehicle;
  EXPECT_EQ(v.thrust_scale, 1.0);
  EXPECT_EQ(v.ignition_delay_s, 0.0);
  EXPECT_EQ(v.misalignment_rad, 0.0);
  EXPECT_EQ(v.thrust_offset_m, 0.0);
  EXPECT_EQ(v.mass_scale, 1.0);
  EXPECT_EQ(v.inertia_scale, 1.0);
  EXPECT_EQ(v.cd_scale, 1.0);
  EXPECT_EQ(v.cg_shift_m, 0.0);
  EXPECT_EQ(v.rail_tilt_rad, 0.0);
  EXPECT_EQ(d.gimbal_zero_offset_rad[0], 0.0);
  EXPECT_EQ(d.gimbal_zero_offset_rad[1], 0.0);
  EXPECT_EQ(d.imu_mounting_rotvec_rad, Eigen::Vector3d::Zero());
  EXPECT_EQ(d.wind.speed_mps, 0.0);
  EXPECT_FALSE(d.wind.turbulence);
  EXPECT_EQ(d.sensors.baro_noise_m, 0.7);
  EXPECT_TRUE(d.sensors.imu_noise);
  // The sensor streams still exist and differ from flight to flight.
  EXPECT_NE(d.imu_key, SampleDisturbances(s, 1, 1).imu_key);
}

TEST(SampleDisturbances, SameSeedAndFlightGiveTheSameDraw) {
  const Scenario s = test::ClubFieldScenario();
  const Disturbances a = SampleDisturbances(s, 7, 3);
  const Disturbances b = SampleDisturbances(s, 7, 3);
  EXPECT_EQ(DescribeDisturbances(a), DescribeDisturbances(b));
  EXPECT_EQ(a.vehicle.thrust_scale, b.vehicle.thrust_scale);
  EXPECT_EQ(a.wind.from_direction_rad, b.wind.from_direction_rad);
  EXPECT_EQ(a.imu_key, b.imu_key);
  const Disturbances c = SampleDisturbances(s, 7, 4);
  EXPECT_NE(a.vehicle.thrust_scale, c.vehicle.thrust_scale);
  EXPECT_NE(a.turbulence_key, c.turbulence_key);
  EXPECT_NE(a.turbulence_key, a.imu_key);
  EXPECT_NE(a.imu_key, a.baro_key);
}

TEST(SampleDisturbances, ChangingOneSpreadLeavesTheOthersAlone) {
  Scenario s = test::ClubFieldScenario();
  Scenario t = s;
  t.thrust.scale = Spread{};              // off
  t.wind.speed_mps = Spread::Fixed(3.0);  // fixed
  t.imu.mounting_error_deg = Spread::Normal(1.0);
  const Disturbances a = SampleDisturbances(s, 11, 5);
  const Disturbances b = SampleDisturbances(t, 11, 5);
  EXPECT_EQ(b.vehicle.thrust_scale, 1.0);
  EXPECT_EQ(b.wind.speed_mps, 3.0);
  EXPECT_EQ(a.vehicle.misalignment_rad, b.vehicle.misalignment_rad);
  EXPECT_EQ(a.vehicle.misalignment_azimuth_rad, b.vehicle.misalignment_azimuth_rad);
  EXPECT_EQ(a.vehicle.mass_scale, b.vehicle.mass_scale);
  EXPECT_EQ(a.vehicle.rail_tilt_rad, b.vehicle.rail_tilt_rad);
  EXPECT_EQ(a.wind.from_direction_rad, b.wind.from_direction_rad);
  EXPECT_EQ(a.gimbal_zero_offset_rad, b.gimbal_zero_offset_rad);
  EXPECT_EQ(a.imu_key, b.imu_key);
  // The mounting error's spread grew from 0.3 to 1.0 deg: the same normal draws, scaled.
  EXPECT_NEAR(b.imu_mounting_rotvec_rad.x(), a.imu_mounting_rotvec_rad.x() / 0.3, 1e-15);
}

TEST(SampleDisturbances, DrawsFollowTheScenarioDistributions) {
  // Over M flights the sample mean of a draw has standard error sigma / sqrt(M) and the sample
  // standard deviation a relative 1 / sqrt(2 M); tolerances are 5 of them.
  Scenario s = test::ClubFieldScenario();
  s.thrust.misalignment_deg = Spread::Fixed(3.0);
  const int m = 4000;
  double sum_scale = 0.0;
  double sum_scale_sq = 0.0;
  double sum_az = 0.0;
  double sum_gx = 0.0;
  double sum_gx_sq = 0.0;
  for (int i = 0; i < m; ++i) {
    const Disturbances d = SampleDisturbances(s, 2024, static_cast<uint64_t>(i));
    const double e = d.vehicle.thrust_scale - 1.0;
    sum_scale += e;
    sum_scale_sq += e * e;
    sum_az += d.vehicle.misalignment_azimuth_rad;
    sum_gx += d.gimbal_zero_offset_rad[0];
    sum_gx_sq += d.gimbal_zero_offset_rad[0] * d.gimbal_zero_offset_rad[0];
    EXPECT_NEAR(d.vehicle.misalignment_rad, 3.0 * kDegToRad, 1e-15);
    EXPECT_GE(d.vehicle.misalignment_azimuth_rad, 0.0);
    EXPECT_LT(d.vehicle.misalignment_azimuth_rad, 2.0 * kPi);
    EXPECT_GE(d.vehicle.ignition_delay_s, 0.0);
    EXPECT_LE(d.vehicle.ignition_delay_s, 0.3);
    EXPECT_LE(d.vehicle.rail_tilt_rad, 3.0 * kDegToRad);
    EXPECT_GE(d.wind.speed_mps, 0.0);
    EXPECT_LE(d.wind.speed_mps, 5.0);
    EXPECT_GE(d.wind.turbulence_scale, 0.5);
    EXPECT_LE(d.wind.turbulence_scale, 1.5);
    EXPECT_TRUE(d.wind.turbulence);
  }
  const double sig = 0.03;
  EXPECT_NEAR(sum_scale / m, 0.0, 5.0 * sig / std::sqrt(m));
  EXPECT_NEAR(std::sqrt(sum_scale_sq / m) / sig, 1.0, 5.0 / std::sqrt(2.0 * m));
  // Uniform azimuth on [0, 2 pi): mean pi, standard deviation 2 pi / sqrt(12).
  EXPECT_NEAR(sum_az / m, kPi, 5.0 * 2.0 * kPi / std::sqrt(12.0 * m));
  const double sig_g = 0.15 * kDegToRad;
  EXPECT_NEAR(sum_gx / m, 0.0, 5.0 * sig_g / std::sqrt(m));
  EXPECT_NEAR(std::sqrt(sum_gx_sq / m) / sig_g, 1.0, 5.0 / std::sqrt(2.0 * m));
}

TEST(SampleDisturbances, HardwareDrawsFollowTheScenario) {
  // The default scenario's hardware spreads: every draw inside its documented range, the phase
  // uniform on [0, 1), and the means within 5 standard errors over M flights.
  const Scenario s = test::ClubFieldScenario();
  const int m = 2000;
  double sum_rate = 0.0;
  double sum_phase = 0.0;
  double sum_latency = 0.0;
  for (int i = 0; i < m; ++i) {
    const Disturbances d = SampleDisturbances(s, 99, static_cast<uint64_t>(i));
    const GimbalVariation& g = d.gimbal;
    EXPECT_GE(g.rate_limit_scale, 0.6 - 1e-12);
    EXPECT_LE(g.rate_limit_scale, 1.2 + 1e-12);
    EXPECT_GE(g.time_constant_scale, 0.8 - 1e-12);
    EXPECT_LE(g.time_constant_scale, 1.6 + 1e-12);
    EXPECT_GE(g.extra_deadband_deg, 0.1);
    EXPECT_LE(g.extra_deadband_deg, 0.5);
    EXPECT_GE(g.backlash_deg, 0.0);
    EXPECT_LE(g.backlash_deg, 0.3);
    EXPECT_EQ(g.update_hz, 0.0);  // none: the airframe's
    EXPECT_GE(g.update_phase, 0.0);
    EXPECT_LT(g.update_phase, 1.0);
    EXPECT_GE(d.imu_timing.latency_s, 0.010);
    EXPECT_LE(d.imu_timing.latency_s, 0.020);
    EXPECT_EQ(d.imu_timing.latency_jitter_s, s.imu.latency_jitter_s);
    EXPECT_EQ(d.loop_jitter_s, s.flight_computer.loop_jitter_s);
    EXPECT_GE(d.vibration.scale, 0.5);
    EXPECT_LE(d.vibration.scale, 1.5);
    EXPECT_GE(d.vibration.frequency_hz, 40.0);
    EXPECT_LE(d.vibration.frequency_hz, 120.0);
    EXPECT_EQ(d.vibration.gyro_tone_dps, s.vibration.gyro_tone_dps);
    EXPECT_LE(std::abs(d.vehicle.shape_warp), kMaxShapeWarp);
    sum_rate += g.rate_limit_scale;
    sum_phase += g.update_phase;
    sum_latency += d.imu_timing.latency_s;
  }
  EXPECT_NEAR(sum_rate / m, 0.9, 5.0 * 0.6 / std::sqrt(12.0 * m));
  EXPECT_NEAR(sum_phase / m, 0.5, 5.0 / std::sqrt(12.0 * m));
  EXPECT_NEAR(sum_latency / m, 0.015, 5.0 * 0.010 / std::sqrt(12.0 * m));
  // A frame rate given in the scenario replaces the airframe's; turning a hardware spread off
  // leaves every other draw of the flight alone.
  Scenario t = s;
  t.gimbal.update_hz = Spread::Fixed(50.0);
  t.vibration.scale = Spread{};
  t.gimbal.backlash_deg = Spread{};
  const Disturbances a = SampleDisturbances(s, 5, 7);
  const Disturbances b = SampleDisturbances(t, 5, 7);
  EXPECT_EQ(b.gimbal.update_hz, 50.0);
  EXPECT_EQ(b.vibration.scale, 0.0);
  EXPECT_EQ(b.gimbal.backlash_deg, 0.0);
  EXPECT_EQ(a.gimbal.rate_limit_scale, b.gimbal.rate_limit_scale);
  EXPECT_EQ(a.gimbal.update_phase, b.gimbal.update_phase);
  EXPECT_EQ(a.vibration.frequency_hz, b.vibration.frequency_hz);
  EXPECT_EQ(a.imu_timing.latency_s, b.imu_timing.latency_s);
  EXPECT_EQ(a.vehicle.thrust_scale, b.vehicle.thrust_scale);
  EXPECT_EQ(a.loop_key, b.loop_key);
  // Nominal: the nominal gimbal, 10 ms latency without jitter, no vibration, no loop jitter.
  Scenario n = s;
  n.nominal = true;
  const Disturbances z = SampleDisturbances(n, 5, 7);
  EXPECT_EQ(z.gimbal.rate_limit_scale, 1.0);
  EXPECT_EQ(z.gimbal.backlash_deg, 0.0);
  EXPECT_EQ(z.gimbal.update_phase, 0.0);
  EXPECT_EQ(z.imu_timing.latency_s, ImuTiming{}.latency_s);
  EXPECT_EQ(z.imu_timing.latency_jitter_s, 0.0);
  EXPECT_EQ(z.vibration.scale, 0.0);
  EXPECT_EQ(z.loop_jitter_s, 0.0);
  EXPECT_EQ(z.vehicle.burn_time_scale, 1.0);
  EXPECT_EQ(z.vehicle.shape_warp, 0.0);
  EXPECT_EQ(z.vehicle.pivot_shift_m, 0.0);
}

TEST(SampleDisturbances, BadSpreadNamesTheScenarioAndKey) {
  Scenario s = test::ClubFieldScenario();
  s.source = "data/scenarios/broken.toml";
  s.rail.tilt_deg = Spread::Uniform(3.0, 1.0);
  try {
    SampleDisturbances(s, 1, 0);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("broken.toml"), std::string::npos) << what;
    EXPECT_NE(what.find("rail.tilt_deg"), std::string::npos) << what;
  }
  s.rail.tilt_deg = Spread::Normal(-1.0);
  EXPECT_THROW(SampleDisturbances(s, 1, 0), std::runtime_error);
}

TEST(SampleDisturbances, WorldModelsBuildFromTheDraw) {
  const Disturbances d = SampleDisturbances(test::ClubFieldScenario(), 3, 1);
  WindField w1 = MakeWindField(d);
  WindField w2 = MakeWindField(d);
  ImuModel imu = MakeImu(d);
  Barometer baro = MakeBarometer(d, 100.0);
  const GimbalActuator g = MakeGimbalActuator(GimbalParams{}, d);
  EXPECT_DOUBLE_EQ(g.angle_x_rad(), d.gimbal_zero_offset_rad[0]);
  for (int i = 0; i < 10; ++i) {
    w1.Step(0.01, 20.0, 30.0);
    w2.Step(0.01, 20.0, 30.0);
    EXPECT_EQ(w1.wind_W(), w2.wind_W());
  }
  EXPECT_TRUE(imu.Sample(ImuTruth{}).valid);
  EXPECT_TRUE(baro.Sample(0.0, 0.0, 0.0).fresh);
  const std::string text = DescribeDisturbances(d);
  EXPECT_NE(text.find("thrust: scale"), std::string::npos);
  EXPECT_NE(text.find("wind:"), std::string::npos);
}

}  // namespace
}  // namespace tvc
