// Generic CSV logs whose channels have their own time columns or blank cells (channels logged
// at different rates in one file), and the unit names of the column mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "tvc/tuner/formats/flight_log.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;

// The definitions of the units g and ft, written out rather than taken from tvc/fw/units.hpp:
// these tests check the column-unit conversions against them.
constexpr double kG0 = 9.80665;
constexpr double kFoot = 0.3048;
constexpr double kTol = 1e-12;

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Acceleration every 2.5 ms (400 Hz) with its own ms clock; altitude every 50 ms (20 Hz) on a
// clock in seconds, blank in the other rows.
std::string TwoRateLog() {
  std::string text = "t_acc,ax,t_baro,alt\n";
  for (int i = 0; i < 100; ++i) {
    const double t_ms = 2.5 * i;
    text += std::to_string(t_ms) + "," + std::to_string(1.0 + 0.01 * i) + ",";
    text += i % 20 == 0 ? std::to_string(t_ms / 1000.0) + "," + std::to_string(3.0 * i) : ",";
    text += "\n";
  }
  return text;
}

TEST(GenericChannels, OwnTimeColumnsMergeOnTheirTimes) {
  const LoggedFlight f = ParseFlightLog(
      TwoRateLog(), "two.csv",
      std::string("time=t_acc:ms,axial_accel=ax:g,altitude=alt:feet,altitude_time=t_baro:s"));
  // Both clocks say the same instants at every 20th row: 100 distinct times.
  ASSERT_EQ(f.time_s.size(), 100u);
  ASSERT_TRUE(f.axial_accel_mps2);
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_NEAR(f.time_s[i], 2.5e-3 * static_cast<double>(i), kTol);
    EXPECT_NEAR((*f.axial_accel_mps2)[i], (1.0 + 0.01 * static_cast<double>(i)) * kG0, 1e-9);
    if (i % 20 == 0) {
      EXPECT_NEAR(f.altitude_agl_m[i], 3.0 * static_cast<double>(i) * kFoot, 1e-9);
    } else {
      EXPECT_TRUE(std::isnan(f.altitude_agl_m[i])) << i;  // not sampled
    }
  }
}

TEST(GenericChannels, ClocksThatDisagreeGiveRowsOfTheirOwn) {
  // The barometer's clock 1 ms behind the accelerometer's: its samples fall between.
  std::string text = "ta,ax,tb,h\n";
  for (int i = 0; i < 12; ++i)
    text += std::to_string(10 * i) + ",1.0," + std::to_string(10 * i + 1) + "," +
            std::to_string(i) + "\n";
  const LoggedFlight f = ParseFlightLog(
      text, "c.csv", std::string("time=ta:ms,axial_accel=ax:g,altitude=h,altitude_time=tb:ms"));
  ASSERT_EQ(f.time_s.size(), 24u);
  EXPECT_NEAR(f.time_s[1], 0.001, kTol);
  EXPECT_TRUE(std::isnan(f.altitude_agl_m[0]));
  EXPECT_EQ(f.altitude_agl_m[1], 0.0);
  EXPECT_TRUE(std::isnan((*f.axial_accel_mps2)[1]));
}

TEST(GenericChannels, BlankCellsAreNotSampled) {
  std::string text = "t,h,v\n";
  for (int i = 0; i < 12; ++i)
    text += std::to_string(i) + "," + (i % 3 == 0 ? std::to_string(i) : "") + "," +
            (i % 2 == 0 ? std::to_string(2 * i) : "") + "\n";
  const LoggedFlight f =
      ParseFlightLog(text, "b.csv", std::string("time=t:s,altitude=h:m,vertical_speed=v:m/s"));
  // Rows 1, 5, 7 and 11 have neither: no sample at those times.
  const std::vector<double> want = {0, 2, 3, 4, 6, 8, 9, 10};
  ASSERT_EQ(f.time_s, want);
  EXPECT_EQ(f.altitude_agl_m[2], 3.0);           // t = 3
  EXPECT_TRUE(std::isnan(f.altitude_agl_m[3]));  // t = 4
  EXPECT_EQ((*f.vertical_speed_mps)[3], 8.0);
  EXPECT_TRUE(std::isnan((*f.vertical_speed_mps)[2]));
}

TEST(GenericChannels, UnitNames) {
  std::string text = "t,h,v,a\n";
  for (int i = 0; i < 10; ++i) text += std::to_string(i) + ",10,36,2\n";
  auto read = [&](const std::string& map) { return ParseFlightLog(text, "u.csv", map); };
  const struct {
    const char* map;
    double altitude, speed, accel, time3;
  } cases[] = {
      {"time=t:s,altitude=h:feet,vertical_speed=v:ft/s,axial_accel=a:g", 10 * kFoot, 36 * kFoot,
       2 * kG0, 3.0},
      {"time=t:ms,altitude=h:foot,vertical_speed=v:km/h,axial_accel=a:m/s^2", 10 * kFoot, 10.0, 2.0,
       3e-3},
      {"time=t:us,altitude=h:km,vertical_speed=v:mph,axial_accel=a:ft/s^2", 1e4,
       36 * 1609.344 / 3600.0, 2 * kFoot, 3e-6},
      {"time=t,altitude=h:ft,vertical_speed=v:fps,axial_accel=a:fps2", 10 * kFoot, 36 * kFoot,
       2 * kFoot, 3.0},
      {"time=t,altitude=h:m,vertical_speed=v:mps,axial_accel=a:m/s2", 10.0, 36.0, 2.0, 3.0},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.map);
    const LoggedFlight f = read(c.map);
    EXPECT_NEAR(f.altitude_agl_m[0], c.altitude, 1e-9);
    EXPECT_NEAR((*f.vertical_speed_mps)[0], c.speed, 1e-9);
    EXPECT_NEAR((*f.axial_accel_mps2)[0], c.accel, 1e-9);
    EXPECT_NEAR(f.time_s[3], c.time3, kTol);
  }
}

TEST(GenericChannels, BadInputIsNamed) {
  const std::string map = "time=t_acc:ms,axial_accel=ax:g,altitude=alt:feet,altitude_time=t_baro:s";
  // A value whose time cell is blank.
  std::string text = TwoRateLog();
  const std::size_t row3 = text.find("\n", text.find("\n", text.find("\n") + 1) + 1) + 1;
  std::string bad = text.substr(0, row3) + "7.5,1.03,,9\n" + text.substr(text.find("\n", row3) + 1);
  std::string e = ErrorOf([&] { ParseFlightLog(bad, "two.csv", map); });
  EXPECT_TRUE(
      Contains(e, "two.csv:4: column 'alt' has a value but its time column 't_baro' is blank"))
      << e;
  // A channel's own clock running backwards.
  bad = text.substr(0, row3) + "7.5,1.03,0.0,9\n" + text.substr(text.find("\n", row3) + 1);
  e = ErrorOf([&] { ParseFlightLog(bad, "two.csv", map); });
  EXPECT_TRUE(Contains(e, "two.csv:4: time 0 s does not increase")) << e;
  // An altitude column with no value at all.
  std::string none = "t,h\n";
  for (int i = 0; i < 10; ++i) none += std::to_string(i) + ",\n";
  e = ErrorOf([&] { ParseFlightLog(none, "n.csv", std::string("time=t,altitude=h")); });
  EXPECT_TRUE(Contains(e, "n.csv:1: column 'h' (altitude) has no values")) << e;
  e = ErrorOf([&] {
    ParseFlightLog(text, "two.csv", std::string("time=t_acc:ms,altitude=alt,axial_accel_time=t:s"));
  });
  EXPECT_TRUE(Contains(e, "axial_accel_time without axial_accel")) << e;
  e = ErrorOf(
      [&] { ParseFlightLog(text, "two.csv", std::string("time=t_acc:ms,altitude=alt:furlong")); });
  EXPECT_TRUE(Contains(e, "unknown unit 'furlong' for altitude (m, ft, feet, foot, km)")) << e;
}

}  // namespace
}  // namespace tvc::tuner
