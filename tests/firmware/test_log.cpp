// The flight-log record: version line, column names (the log reader's contract), one row per
// tick, the fixed-point formatter, and no formatting work without a sink.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "firmware_test_util.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/log_format.hpp"

namespace tvc::fw {
namespace {

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

std::string Fixed(float v, int decimals) {
  char buf[64];
  TextBuffer b(buf, sizeof(buf));
  b.AppendFixed(v, decimals);
  return std::string(b.data(), b.size());
}

TEST(LogFormat, FixedPointFormatter) {
  EXPECT_EQ(Fixed(0.0f, 3), "0.000");
  EXPECT_EQ(Fixed(1.5f, 0), "2");
  EXPECT_EQ(Fixed(-0.0004f, 3), "0.000");  // rounds to zero: no "-0.000"
  EXPECT_EQ(Fixed(-12.3456f, 3), "-12.346");
  EXPECT_EQ(Fixed(9.80665f, 5), "9.80665");
  EXPECT_EQ(Fixed(0.00001f, 5), "0.00001");
  EXPECT_EQ(Fixed(1234.5f, 1), "1234.5");
  EXPECT_EQ(Fixed(NAN, 3), "nan");
  EXPECT_EQ(Fixed(INFINITY, 3), "inf");
  EXPECT_EQ(Fixed(-INFINITY, 3), "-inf");
  EXPECT_EQ(Fixed(3e30f, 2), "1000000000000000.00");
  // Round trip: the printed value parses back within half a unit of the last place.
  for (float v : {0.123456f, -987.654f, 61.0f, 1e-3f, 171.786f}) {
    EXPECT_NEAR(std::strtod(Fixed(v, 3).c_str(), nullptr), v, 0.0005 + 1e-6 * std::fabs(v));
  }
  char small[4];
  TextBuffer b(small, sizeof(small));
  b.AppendFixed(123.456f, 3);
  EXPECT_EQ(b.size(), sizeof(small));
  EXPECT_TRUE(b.overflowed());
}

TEST(LogFormat, MicrosecondsPrintExactly) {
  char buf[32];
  TextBuffer b(buf, sizeof(buf));
  b.AppendMicrosAsSeconds(4294967295u);  // the clock's last value before it wraps
  EXPECT_EQ(std::string(b.data(), b.size()), "4294.967");
  TextBuffer b2(buf, sizeof(buf));
  b2.AppendMicrosAsSeconds(10000u);
  EXPECT_EQ(std::string(b2.data(), b2.size()), "0.010");
}

TEST(LogFormat, HeaderColumnsAndOneRowPerTick) {
  FlightComputer fc(DefaultConfig());
  test::StringSink sink;
  const test::FlightResult r = test::Fly(fc, test::VerticalFlight{}, test::Faults{}, &sink);
  const std::vector<std::string> lines = Split(sink.text, '\n');
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines[0], "# tvc-flight-log 1");
  const std::vector<std::string> expected = {"time_s",
                                             "state",
                                             "accel_x_mps2",
                                             "accel_y_mps2",
                                             "accel_z_mps2",
                                             "lin_accel_x_mps2",
                                             "lin_accel_y_mps2",
                                             "lin_accel_z_mps2",
                                             "gyro_x_radps",
                                             "gyro_y_radps",
                                             "gyro_z_radps",
                                             "q_w",
                                             "q_x",
                                             "q_y",
                                             "q_z",
                                             "baro_altitude_m",
                                             "altitude_agl_m",
                                             "vertical_speed_mps",
                                             "thrust_n",
                                             "mass_kg",
                                             "vel_x_mps",
                                             "vel_y_mps",
                                             "vel_z_mps",
                                             "gimbal_x_rad",
                                             "gimbal_y_rad",
                                             "pyro_drogue",
                                             "pyro_main"};
  EXPECT_EQ(Split(lines[1], ','), expected);
  EXPECT_EQ(static_cast<int>(expected.size()), kLogColumnCount);
  // The gains' provenance as a comment line under the column names (the log reader skips it).
  EXPECT_EQ(lines[2].rfind("# gains: tool=", 0), 0u) << lines[2];
  // ... ending with the hash of the header the firmware was built from.
  const std::string hash_field = std::string("; header=") + DefaultConfig().header_hash;
  ASSERT_GT(lines[2].size(), hash_field.size());
  EXPECT_EQ(lines[2].substr(lines[2].size() - hash_field.size()), hash_field) << lines[2];
  ASSERT_EQ(static_cast<int>(lines.size()) - 3, r.ticks);
  double last_time = 0.0;
  for (size_t i = 3; i < lines.size(); ++i) {
    const std::vector<std::string> f = Split(lines[i], ',');
    ASSERT_EQ(f.size(), expected.size()) << lines[i];
    const double time = std::strtod(f[0].c_str(), nullptr);
    // Every tick, in order: the first at 0.01 s, then 0.01 s apart (to the printed 1 ms).
    EXPECT_NEAR(time, i == 3 ? 0.01 : last_time + 0.01, 1e-6) << i;
    last_time = time;
    for (size_t j = 2; j < f.size(); ++j) {
      char* end = nullptr;
      std::strtod(f[j].c_str(), &end);
      ASSERT_EQ(*end, '\0') << lines[i];
    }
  }
  // The state column names states; the last row is on the ground.
  EXPECT_EQ(Split(lines[3], ',')[1], "INITIAL");
  EXPECT_EQ(Split(lines.back(), ',')[1], "GROUND");
}

TEST(LogFormat, NoSinkNoHeaderUntilOne) {
  FlightComputer fc(DefaultConfig());
  Inputs in{};
  in.imu = test::StillImu();
  for (int i = 0; i < 10; ++i, in.time_us += 10000) fc.Update(in, nullptr);
  test::StringSink sink;
  fc.Update(in, &sink);
  const std::vector<std::string> lines = Split(sink.text, '\n');
  ASSERT_EQ(lines.size(), 4u);  // the header comes with the first row that has a sink
  EXPECT_EQ(lines[0], "# tvc-flight-log 1");
  fc.Update(in, &sink);
  EXPECT_EQ(Split(sink.text, '\n').size(), 5u);
}

}  // namespace
}  // namespace tvc::fw
