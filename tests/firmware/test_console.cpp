// The bench console: commands, refusals once armed or in flight, the arming sequence, servo
// trim and reverse, the bench gimbal.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "firmware_test_util.hpp"
#include "tvc/fw/console.hpp"
#include "tvc/fw/units.hpp"

namespace tvc::fw {
namespace {

class FakeHardware final : public ConsoleHardware {
 public:
  void Print(const char* text) override { out += text; }
  void ReadSensors(ImuSample* imu, BaroSample* baro) override {
    *imu = test::StillImu();
    imu->valid = imu_ok;
    *baro = {100.0f, true, baro_ok};
  }
  bool PyroContinuity(int channel) override { return continuity[channel]; }
  void ListLogs() override { out += "[logs]\n"; }
  bool DumpLog(uint32_t number) override {
    dumped = static_cast<int>(number);
    return number == 3;
  }
  void SaveServoSettings(const ServoSettings& s) override {
    saved = s;
    ++saves;
  }
  void PrintHardwareStatus() override { out += "[hardware]\n"; }
  std::string Take() {
    std::string s = out;
    out.clear();
    return s;
  }
  std::string out;
  bool imu_ok = true, baro_ok = true;
  bool continuity[2] = {true, true};
  int dumped = -1;
  ServoSettings saved;
  int saves = 0;
};

bool Has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

struct Bench {
  Config config = DefaultConfig();
  FlightComputer fc{config};
  FakeHardware hw;
  ServoSettings servo;
  Console console{hw, fc, servo};
  uint32_t now = 0;
  std::string Run(const std::string& line) {
    for (char c : line) console.Feed(c, now);
    console.Feed('\n', now);
    return hw.Take();
  }
  void Tick(const ImuSample& imu) {
    Inputs in{};
    in.time_us = now;
    in.imu = imu;
    in.baro = {100.0f, true, true};
    fc.Update(in, nullptr);
    now += 10000;
  }
};

TEST(Console, ArmingNeedsChecksAndAConfirmWithinTenSeconds) {
  Bench b;
  b.hw.continuity[1] = false;
  EXPECT_TRUE(Has(b.Run("arm"), "refused: no continuity on main"));
  b.hw.continuity[1] = true;
  b.hw.baro_ok = false;
  EXPECT_TRUE(Has(b.Run("arm"), "refused: barometer not reading"));
  b.hw.baro_ok = true;
  EXPECT_TRUE(Has(b.Run("arm confirm"), "refused: 'arm' first"));
  EXPECT_TRUE(Has(b.Run("arm"), "checks passed"));
  b.now += Console::kArmConfirm_us + 1;
  EXPECT_TRUE(Has(b.Run("arm confirm"), "refused"));
  EXPECT_FALSE(b.fc.armed());
  EXPECT_TRUE(Has(b.Run("arm"), "checks passed"));
  b.now += Console::kArmConfirm_us / 2;
  EXPECT_TRUE(Has(b.Run("arm confirm"), "ARMED"));
  EXPECT_TRUE(b.fc.armed());
}

TEST(Console, ArmedOnlyStatusAndDisarm) {
  Bench b;
  b.Run("arm");
  b.Run("arm confirm");
  ASSERT_TRUE(b.fc.armed());
  for (const char* cmd : {"sensors", "centre", "servo x 2", "sweep", "trim x 1", "reverse y",
                          "save", "pyro", "arm", "logs", "dump 3"}) {
    EXPECT_TRUE(Has(b.Run(cmd), "refused: armed")) << cmd;
  }
  EXPECT_EQ(b.hw.saves, 0);
  EXPECT_EQ(b.hw.dumped, -1);
  float x = 0, y = 0;
  EXPECT_FALSE(b.console.BenchGimbal(b.now, &x, &y));
  EXPECT_TRUE(Has(b.Run("status"), "ARMED"));
  EXPECT_TRUE(Has(b.Run("disarm"), "disarmed"));
  EXPECT_FALSE(b.fc.armed());
  EXPECT_TRUE(Has(b.Run("pyro"), "drogue continuity"));
}

TEST(Console, InFlightEverythingButStatusIsRefused) {
  Bench b;
  b.Run("servo x 3");
  float x = 0, y = 0;
  ASSERT_TRUE(b.console.BenchGimbal(b.now, &x, &y));
  // A launch: 3 g of linear acceleration held past launch_hold_s.
  // (with a real sensor's noise: a sample repeated exactly is a frozen IMU)
  ImuSample boost = test::StillImu(4.0 * units::kG0);
  for (int k = 0; k < 30; ++k) {
    boost.gyro_radps[0] = (k % 2 == 0 ? 1e-3f : -1e-3f) * static_cast<float>(k % 3 + 1);
    b.Tick(boost);
  }
  ASSERT_NE(b.fc.state(), FlightState::kInitial);
  EXPECT_FALSE(b.console.BenchGimbal(b.now, &x, &y));  // the flight computer has the gimbal
  for (const char* cmd : {"disarm", "servo x 1", "arm", "trim y 0.5", "dump 3", "sensors"}) {
    EXPECT_TRUE(Has(b.Run(cmd), "refused: in flight (ASCENT)")) << cmd;
  }
  EXPECT_TRUE(Has(b.Run("status"), "state ASCENT"));
}

TEST(Console, ServoCommandsTrimReverseAndSweep) {
  Bench b;
  const float limit = b.config.max_gimbal_rad;
  EXPECT_TRUE(Has(b.Run("servo x 9"), "refused: beyond"));
  EXPECT_TRUE(Has(b.Run("servo z 1"), "usage"));
  EXPECT_TRUE(Has(b.Run("servo y 2.5"), "moved"));
  float x = 1, y = 0;
  ASSERT_TRUE(b.console.BenchGimbal(b.now, &x, &y));
  EXPECT_FLOAT_EQ(x, 0.0f);
  EXPECT_NEAR(y, 2.5f * units::kDegToRadF, 1e-6f);
  b.Run("trim x 0.5");
  b.Run("reverse y");
  EXPECT_NEAR(ServoAngle(b.servo, 0, 0.0f, limit), 0.5f * units::kDegToRadF, 1e-6f);
  EXPECT_NEAR(ServoAngle(b.servo, 1, y, limit), -2.5f * units::kDegToRadF, 1e-6f);
  EXPECT_FLOAT_EQ(ServoAngle(b.servo, 0, limit, limit), limit);  // the trim stops at the limit
  EXPECT_TRUE(Has(b.Run("trim x 2"), "refused: beyond"));        // a quarter of the limit at most
  b.Run("save");
  EXPECT_EQ(b.hw.saves, 1);
  EXPECT_TRUE(b.hw.saved.reversed[1]);
  EXPECT_NEAR(b.hw.saved.trim_rad[0], 0.5f * units::kDegToRadF, 1e-6f);

  b.Run("sweep");
  const uint32_t t0 = b.now;
  float peak_x = 0, peak_y = 0;
  for (uint32_t t = 0; t < 2 * Console::kSweepAxis_us; t += 10000) {
    ASSERT_TRUE(b.console.BenchGimbal(t0 + t, &x, &y));
    EXPECT_FLOAT_EQ(t < Console::kSweepAxis_us ? y : x, 0.0f);
    peak_x = std::fmax(peak_x, std::fabs(x));
    peak_y = std::fmax(peak_y, std::fabs(y));
  }
  EXPECT_NEAR(peak_x, limit, 1e-4f);
  EXPECT_NEAR(peak_y, limit, 1e-4f);
  ASSERT_TRUE(b.console.BenchGimbal(t0 + 2 * Console::kSweepAxis_us + 1, &x, &y));
  EXPECT_FLOAT_EQ(x, 0.0f);  // ends centred
  EXPECT_FLOAT_EQ(y, 0.0f);
}

// The boot banner and the status name the header the image was built from by its hash (the
// build's TVC_GAINS_HASH, tagged in the image as "TVCHDR:<hash>"), for the bench check against
// tvc-tune preflight's.
TEST(Console, TheBannerAndTheStatusShowTheHeadersHash) {
  Bench b;
  const std::string tag = kGainsHeaderTag;
  ASSERT_EQ(tag.rfind("TVCHDR:", 0), 0u);
  const std::string hash = tag.substr(kGainsHeaderTagPrefix);
  ASSERT_EQ(hash.size(), 16u);
  for (const char c : hash) EXPECT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << hash;
  EXPECT_EQ(std::string(b.config.header_hash), hash);
  b.console.PrintBanner();
  const std::string banner = b.hw.Take();
  EXPECT_TRUE(Has(banner, "tvc flight computer; gains: tool=")) << banner;
  EXPECT_TRUE(Has(banner, "; header=" + hash + "\n")) << banner;
  EXPECT_TRUE(Has(b.Run("status"), "; header=" + hash + "\n"));
}

TEST(Console, LinesLogsAndNumbers) {
  Bench b;
  EXPECT_TRUE(Has(b.Run("frobnicate"), "unknown command 'frobnicate'"));
  EXPECT_TRUE(Has(b.Run(std::string(80, 'a')), "refused: line longer"));
  EXPECT_TRUE(Has(b.Run("logs"), "[logs]"));
  EXPECT_EQ(b.Run("dump 3"), "");
  EXPECT_TRUE(Has(b.Run("dump 4"), "no such log"));
  EXPECT_TRUE(Has(b.Run("dump 2.5"), "usage"));
  EXPECT_TRUE(Has(b.Run("sensors"), "baro_altitude_m 100.00"));
  EXPECT_TRUE(Has(b.Run("status"), "gains: tool=tvc-tune"));
  float v = 0;
  EXPECT_TRUE(ParseDecimal("-1.25", &v));
  EXPECT_FLOAT_EQ(v, -1.25f);
  EXPECT_TRUE(ParseDecimal(".5", &v));
  EXPECT_FLOAT_EQ(v, 0.5f);
  EXPECT_FALSE(ParseDecimal("1e3", &v));
  EXPECT_FALSE(ParseDecimal("-", &v));
  EXPECT_FALSE(ParseDecimal("1.2.3", &v));
}

}  // namespace
}  // namespace tvc::fw
