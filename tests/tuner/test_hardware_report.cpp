// sim's report gives each flight's hardware in numbers: the airframe's [gimbal] figures with the
// scenario's draws applied, in the units the keys name, and the airframe's own under a nominal
// scenario.
#include <gtest/gtest.h>

#include <cmath>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {
namespace {

TEST(HardwareReport, TheDrawsOfTheDefaultScenarioWithinItsSpreads) {
  const Airframe a = LoadAirframe(TVC_DATA_DIR "/airframes/default.toml");
  const Scenario s = LoadScenario(TVC_DATA_DIR "/scenarios/default.toml");
  const GimbalParams& g = a.gimbal;
  double largest_zero = 0.0;
  double bias_sq = 0.0;
  for (uint64_t i = 0; i < 200; ++i) {
    const Json h = HardwareJson(a, SampleDisturbances(s, 77, i));
    // data/scenarios/default.toml: time constant -20..+60 %, rate -40..+20 %, deadband +0.1..0.5
    // deg, latency 10-20 ms plus half of a 10 ms jitter, zero offsets 0.15 deg sigma per axis.
    const double tc = h["servo_time_constant_s"].get<double>();
    EXPECT_GE(tc, 0.8 * g.time_constant_s - 1e-12);
    EXPECT_LE(tc, 1.6 * g.time_constant_s + 1e-12);
    const double rate = h["servo_rate_dps"].get<double>();
    EXPECT_GE(rate, 0.6 * g.rate_limit_dps - 1e-9);
    EXPECT_LE(rate, 1.2 * g.rate_limit_dps + 1e-9);
    const double deadband = h["servo_deadband_deg"].get<double>();
    EXPECT_GE(deadband, g.deadband_deg + 0.1 - 1e-12);
    EXPECT_LE(deadband, g.deadband_deg + 0.5 + 1e-12);
    const double latency = h["imu_latency_s"].get<double>();
    EXPECT_GE(latency, 0.015 - 1e-12);
    EXPECT_LE(latency, 0.025 + 1e-12);
    for (const char* k : {"gimbal_zero_x_deg", "gimbal_zero_y_deg"}) {
      largest_zero = std::max(largest_zero, std::abs(h[k].get<double>()));
    }
    for (const char* k : {"gyro_bias_x_radps", "gyro_bias_y_radps", "gyro_bias_z_radps"}) {
      bias_sq += h[k].get<double>() * h[k].get<double>();
    }
  }
  // The gyro's bias: the BNO055 figure's 0.2 deg/s one sigma per axis, in rad/s; 600 draws put
  // the RMS within 10 % of it (its standard error is 3 %).
  const double bias_rms = std::sqrt(bias_sq / 600.0);
  EXPECT_NEAR(bias_rms, 0.2 * kDegToRad, 0.1 * 0.2 * kDegToRad);
  // Degrees, not radians: 200 x 2 normal draws of 0.15 deg reach past 0.3 deg (2 sigma) and stay
  // within 0.75 deg (5 sigma).
  EXPECT_GT(largest_zero, 0.3);
  EXPECT_LT(largest_zero, 0.75);
}

TEST(HardwareReport, ANominalFlightFliesTheAirframesOwnFigures) {
  const Airframe a = LoadAirframe(TVC_DATA_DIR "/airframes/heavy_K.toml");
  Scenario s = LoadScenario(TVC_DATA_DIR "/scenarios/default.toml");
  s.nominal = true;
  const Json h = HardwareJson(a, SampleDisturbances(s, 1, 0));
  EXPECT_EQ(h["servo_time_constant_s"].get<double>(), a.gimbal.time_constant_s);
  EXPECT_EQ(h["servo_rate_dps"].get<double>(), a.gimbal.rate_limit_dps);
  EXPECT_EQ(h["servo_update_hz"].get<double>(), a.gimbal.update_hz);
  EXPECT_EQ(h["gimbal_zero_x_deg"].get<double>(), 0.0);
  EXPECT_EQ(h["servo_backlash_deg"].get<double>(), 0.0);
}

TEST(HardwareReport, TheGyroBiasIsTheOneTheFlightsImuCarries) {
  const Airframe a = LoadAirframe(TVC_DATA_DIR "/airframes/default.toml");
  Scenario s = LoadScenario(TVC_DATA_DIR "/scenarios/default.toml");
  const Disturbances d = SampleDisturbances(s, 5, 0);
  const Json h = HardwareJson(a, d);
  const Eigen::Vector3d b = MakeImu(d).gyro_bias();
  EXPECT_EQ(h["gyro_bias_x_radps"].get<double>(), b.x());
  EXPECT_EQ(h["gyro_bias_y_radps"].get<double>(), b.y());
  // Off with the scenario's bias switch.
  s.sensors.imu_bias = false;
  const Json off = HardwareJson(a, SampleDisturbances(s, 5, 0));
  EXPECT_EQ(off["gyro_bias_x_radps"].get<double>(), 0.0);
}

}  // namespace
}  // namespace tvc::tuner
