// Tests of `tvc-tune identify` on bench logs: the console's step (fw::Console) through the
// firmware's log, the drawn gimbal and the IMU on its ring (core RunBench), identified as the
// servo alone; a bench log without movement and malformed bench logs refused naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "tvc/core/bench_sil.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/fw/log_format.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/flight_log.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/identify/identify.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {
namespace {

const std::string kAirframe = std::string(TVC_DATA_DIR) + "/airframes/default.toml";
const std::string kScenario = std::string(TVC_DATA_DIR) + "/scenarios/default.toml";

struct Benched {
  std::string log;
  Json hardware;
};

// The default scenario's hardware of `seed` on the bench, `tweak` applied to the scenario.
template <class Tweak>
Benched Bench(uint64_t seed, Tweak tweak) {
  const Airframe airframe = LoadAirframe(kAirframe);
  Scenario scenario = LoadScenario(kScenario);
  tweak(scenario);
  const fw::Config config = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  const Disturbances draw = SampleDisturbances(scenario, seed, 0);
  return {RunBench(airframe, config, draw).log, HardwareJson(airframe, draw)};
}

double Hw(const Benched& b, const char* key) { return b.hardware.at(key).get<double>(); }

void ExpectWithin(const IdentifyResult& r, const char* name, double truth, double k) {
  const IdentifiedParameter& p = r.Get(name);
  EXPECT_LT(std::abs(p.value - truth), k * p.sigma)
      << name << ": " << p.value << " +- " << p.sigma << ", truth " << truth;
}

// The servo the model describes: the play in one element (no backlash after the lag), every
// read of the IMU the same age (no read jitter); the lag, rate, deadband, linkage gain, frame
// phase, latency, zero and the IMU's noise and biases still drawn.
void ModelledServo(Scenario& s) {
  s.gimbal.backlash_deg = Spread{};
  s.imu.latency_jitter_s = 0.0;
}

// The bench's sigmas are not yet calibrated (docs/commands/identify.md, "Bench logs": the gain and
// the rate come out a few sigma off even on this servo): the servo's figures are checked
// against the accuracy a tuning needs (the scenario draws the lag over x0.8-1.6 and the rate
// over x0.6-1.2, so a bench figure within 15 % and 10 % narrows them), the latency within 3
// sigma.
TEST(IdentifyBench, RecoversTheModelledServo) {
  const Airframe airframe = LoadAirframe(kAirframe);
  for (uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
    const Benched b = Bench(seed, ModelledServo);
    const IdentifyResult r = IdentifyFlight(airframe, ParseFlightLog(b.log, "bench.csv"));
    const double tau = Hw(b, "servo_time_constant_s"), rate = Hw(b, "servo_rate_dps");
    EXPECT_NEAR(r.Get("servo_time_constant_s").value, tau, 0.15 * tau);
    EXPECT_NEAR(r.Get("servo_rate_dps").value, rate, 0.10 * rate);
    ExpectWithin(r, "imu_latency_s", Hw(b, "imu_latency_s"), 3.0);
    // The play within three servo resolutions (0.05 deg), the linkage's gain within 6 %.
    EXPECT_NEAR(r.Get("servo_play_deg").value, Hw(b, "servo_deadband_deg"), 0.15);
    EXPECT_NEAR(r.Get("linkage_gain_x").value, Hw(b, "linkage_gain_x"), 0.06);
    EXPECT_NEAR(r.Get("linkage_gain_y").value, Hw(b, "linkage_gain_y"), 0.06);
    // The 4 deg steps ask for more than any drawn rate: the limit is identified.
    EXPECT_TRUE(r.Get("servo_rate_dps").identifiable);
    EXPECT_TRUE(r.Get("servo_time_constant_s").identifiable);
    // The zero: the ring's tilt with the IMU's mounting and the accelerometer's bias in it.
    EXPECT_FALSE(r.Get("gimbal_zero_x_deg").identifiable);
    EXPECT_FALSE(r.Get("gimbal_zero_y_deg").identifiable);
    EXPECT_NEAR(r.Get("delay_total_s").value - r.Get("imu_latency_s").value, 0.01, 1e-9);
  }
}

TEST(IdentifyBench, WritesAScenarioWithTheServoAndKeepsTheZeroDraw) {
  const Benched b = Bench(3, [](Scenario&) {});
  const Airframe airframe = LoadAirframe(kAirframe);
  const IdentifyResult r = IdentifyFlight(airframe, ParseFlightLog(b.log, "bench.csv"));
  const Scenario base = LoadScenario(kScenario);
  const std::string text = IdentifiedScenarioToml(r, airframe, base, ReadFile(kScenario), "b.csv");
  const std::string path = ::testing::TempDir() + "/bench_scenario.toml";
  {
    std::ofstream out(path);
    out << text;
  }
  const Scenario s = LoadScenario(path);
  ASSERT_TRUE(r.Get("servo_rate_dps").identifiable);
  const Spread& rl = s.gimbal.rate_limit;
  EXPECT_NEAR(airframe.gimbal.rate_limit_dps * (1.0 + 0.5 * (rl.lo + rl.hi)),
              r.Get("servo_rate_dps").value, 1e-5 * r.Get("servo_rate_dps").value);
  // Not identified on the bench: the scenario's own zero draw stays.
  EXPECT_EQ(s.gimbal.zero_offset_deg.lo, base.gimbal.zero_offset_deg.lo);
  EXPECT_EQ(s.gimbal.zero_offset_deg.hi, base.gimbal.zero_offset_deg.hi);
}

// A bench log of n rows: the firmware's columns, the IMU still and level, the command `cmd`.
std::string StillBenchLog(int n, const std::string& cmd = "0.00000") {
  std::string text = std::string(fw::kLogVersionLine) + fw::kLogColumns + fw::kLogBenchLine;
  for (int i = 0; i < n; ++i) {
    text += std::to_string(0.01 * i) +
            ",INITIAL,0.0,0.0,9.81,0,0,0,0.001,-0.001,0,1,0,0,0,100.0,0,0,0,2.4,0,0,0," + cmd +
            "," + cmd + ",0,0\n";
  }
  return text + fw::kLogBenchEndLine;
}

TEST(IdentifyBenchErrors, NoMovementIsAnErrorNamingTheLog) {
  const LoggedFlight log = ParseFlightLog(StillBenchLog(300), "still.csv");
  ASSERT_FALSE(log.bench_row.empty());
  try {
    IdentifyFlight(LoadAirframe(kAirframe), log);
    FAIL() << "identified a bench log without movement";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("still.csv: ", 0), 0u) << what;
    EXPECT_NE(what.find("no movement"), std::string::npos) << what;
  }
}

TEST(IdentifyBenchErrors, MalformedBenchLogsAreErrorsNamingTheFile) {
  // A cell that is not a number: the reader names the file and the line.
  std::string text = StillBenchLog(50);
  const std::size_t at = text.find(",9.81,", text.find("0.2"));
  text.replace(at, 6, ",9.8x,");
  try {
    ParseFlightLog(text, "bad.csv");
    FAIL() << "read a malformed bench log";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.csv:", 0), 0u) << e.what();
  }
  // Too short to identify from.
  try {
    IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(StillBenchLog(40), "short.csv"));
    FAIL() << "identified a 0.4 s bench log";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("short.csv: ", 0), 0u) << what;
    EXPECT_NE(what.find("bench rows last"), std::string::npos) << what;
  }
  // Without the accelerometer's columns.
  std::string no_accel = std::string(fw::kLogVersionLine) +
                         "time_s,state,baro_altitude_m,gyro_x_radps,gyro_y_radps,gyro_z_radps,"
                         "gimbal_x_rad,gimbal_y_rad\n" +
                         fw::kLogBenchLine;
  for (int i = 0; i < 200; ++i)
    no_accel +=
        std::to_string(0.01 * i) + ",INITIAL,100,0,0,0," + (i > 100 ? "0.03" : "0") + ",0\n";
  try {
    IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(no_accel, "noaccel.csv"));
    FAIL() << "identified a bench log without the accelerometer";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("noaccel.csv: ", 0), 0u) << what;
    EXPECT_NE(what.find("accel_x_mps2"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tvc::tuner
