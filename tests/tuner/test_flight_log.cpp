// Flight-log readers: the three formats on hand-made fixtures (tests/tuner/data), unit
// conversions, and bad input reported with file and line.
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.hpp"
#include "tvc/tuner/formats/flight_log.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ReadText;
using testing::Replace;

const std::filesystem::path kFixtures = std::filesystem::path(TVC_SOURCE_DIR) / "tests/tuner/data";
// The definition of the unit g, written out rather than taken from tvc/fw/units.hpp: these tests
// check the readers' conversions against it.
constexpr double kG0 = 9.80665;
// Values pass through decimal text and one scale factor: a few ulps of the value.
constexpr double kConversionTol = 1e-12;

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(OwnFlightLog, ReadsTheFixture) {
  const auto path = kFixtures / "own_log.csv";
  const LoggedFlight f = ReadFlightLog(path);
  EXPECT_EQ(f.format, LogFormat::kOwn);
  EXPECT_EQ(LogFormatName(f.format), "tvc-flight-log 1");
  EXPECT_EQ(f.source, path.string());
  ASSERT_EQ(f.time_s.size(), 12u);
  EXPECT_DOUBLE_EQ(f.time_s.front(), 10.0);
  // Pad altitude: the mean of the four INITIAL rows (250.1, 249.9, 250.2, 249.8) = 250.0.
  ASSERT_TRUE(f.site_elevation_m);
  EXPECT_NEAR(*f.site_elevation_m, 250.0, kConversionTol * 250.0);
  EXPECT_NEAR(f.altitude_agl_m[0], 0.1, 1e-9);
  EXPECT_NEAR(f.altitude_agl_m[11], 15.1, 1e-9);
  ASSERT_TRUE(f.launch_time_s);
  EXPECT_DOUBLE_EQ(*f.launch_time_s, 10.04);
  ASSERT_TRUE(f.burnout_time_s);
  EXPECT_DOUBLE_EQ(*f.burnout_time_s, 10.08);
  ASSERT_TRUE(f.axial_accel_mps2);
  EXPECT_DOUBLE_EQ((*f.axial_accel_mps2)[0], 9.807);  // +g at rest: specific force
  // The channels' facts: the IMU clips at 4 g and lags one 10 ms fusion period; the vertical
  // speed is the firmware estimator's output, not a measurement.
  ASSERT_TRUE(f.axial_accel_facts.clip_limit);
  EXPECT_DOUBLE_EQ(*f.axial_accel_facts.clip_limit, 4.0 * kG0);
  EXPECT_DOUBLE_EQ(f.axial_accel_facts.latency_s, 0.01);
  EXPECT_TRUE(f.axial_accel_facts.measurement);
  EXPECT_TRUE(f.altitude_facts.measurement);
  EXPECT_FALSE(f.vertical_speed_facts.measurement);
  EXPECT_EQ(f.altitude_facts.time_column, "time_s");
  ASSERT_TRUE(f.vertical_speed_mps);
  EXPECT_DOUBLE_EQ((*f.vertical_speed_mps)[9], 32.0);
  ASSERT_TRUE(f.q_WB);
  EXPECT_EQ((*f.q_WB)[3][0], 1.0);
  ASSERT_EQ(f.state.size(), 12u);
  EXPECT_EQ(f.state[0], "INITIAL");
  EXPECT_EQ(f.state[11], "CRUISE");
  EXPECT_TRUE(f.notes.empty());
}

std::string OwnLog() { return ReadText(kFixtures / "own_log.csv"); }

TEST(OwnFlightLog, ColumnsAreFoundByNameAndStatesMayBeNumbers) {
  // Drop every column the reader does not need and reorder the rest; states as indices.
  std::string text = "# tvc-flight-log 1\nbaro_altitude_m,state,time_s\n";
  for (int i = 0; i < 10; ++i) {
    text += std::to_string(100 + i) + "," + (i < 2 ? "0" : "1") + "," + std::to_string(i) + ".5\n";
  }
  const LoggedFlight f = ParseFlightLog(text, "mem.csv");
  EXPECT_FALSE(f.axial_accel_mps2);
  EXPECT_FALSE(f.q_WB);
  EXPECT_FALSE(f.vertical_speed_mps);
  EXPECT_EQ(f.state[1], "INITIAL");
  EXPECT_EQ(f.state[2], "ASCENT");
  EXPECT_DOUBLE_EQ(*f.launch_time_s, 2.5);
  EXPECT_DOUBLE_EQ(f.altitude_agl_m[9], 8.5);  // 109 - mean(100, 101)
}

TEST(OwnFlightLog, BadInputNamesFileAndLine) {
  const std::string base = OwnLog();
  std::string e =
      ErrorOf([&] { ParseFlightLog(Replace(base, "baro_altitude_m,", "baro_alt,"), "log.csv"); });
  EXPECT_TRUE(Contains(e, "log.csv:2: missing column 'baro_altitude_m'")) << e;

  e = ErrorOf([&] { ParseFlightLog(Replace(base, "250.200", "25o.200"), "log.csv"); });
  EXPECT_TRUE(Contains(e, "log.csv:5: column 'baro_altitude_m': not a number: '25o.200'")) << e;

  e = ErrorOf([&] { ParseFlightLog(Replace(base, "250.200", "nan"), "log.csv"); });
  EXPECT_TRUE(Contains(e, "log.csv:5: column 'baro_altitude_m': nan")) << e;

  e = ErrorOf([&] { ParseFlightLog(Replace(base, "39.227,0.000,0.000", "nan,0.000,0.000"), "l"); });
  EXPECT_TRUE(Contains(e, "l:7: column 'accel_z_mps2'")) << e;

  e = ErrorOf([&] { ParseFlightLog(Replace(base, "10.030,", "10.010,"), "log.csv"); });
  EXPECT_TRUE(Contains(e, "log.csv:6: time 10.01 s does not increase")) << e;

  e = ErrorOf([&] { ParseFlightLog(Replace(base, "10.020,INITIAL", "10.020,HOVER"), "log.csv"); });
  EXPECT_TRUE(Contains(e, "log.csv:5: column 'state': unknown state 'HOVER'")) << e;

  e = ErrorOf([&] { ParseFlightLog(Replace(base, ",0,0\n10.010", ",0\n10.010"), "log.csv"); });
  EXPECT_TRUE(Contains(e, "log.csv:3: has 26 cells, the header has 27")) << e;

  e = ErrorOf([&] { ParseFlightLog("# tvc-flight-log 2\ntime_s\n", "log.csv"); });
  EXPECT_TRUE(Contains(e, "log.csv:1: unsupported tvc-flight-log version '2'")) << e;

  const auto cut = base.substr(0, base.find("10.050"));  // header + 5 rows
  e = ErrorOf([&] { ParseFlightLog(cut, "log.csv"); });
  EXPECT_TRUE(Contains(e, "log.csv:2: only 5 data rows")) << e;

  e = ErrorOf([&] { ParseFlightLog("\n  \n", "log.csv"); });
  EXPECT_TRUE(Contains(e, "log.csv:1: empty file")) << e;

  e = ErrorOf([&] { ReadFlightLog(kFixtures / "no_such_log.csv"); });
  EXPECT_TRUE(Contains(e, "no_such_log.csv: cannot read")) << e;

  e = ErrorOf([&] { ParseFlightLog("a,b\n1,2\n", "x.csv"); });
  EXPECT_TRUE(Contains(e, "x.csv:1: unknown log format")) << e;
}

// A log's cost is bounded: 2 million lines at most (blank ones count), refused naming the file.
TEST(OwnFlightLog, ALogOfTooManyLinesIsRefused) {
  const std::string e = ErrorOf([] { ParseFlightLog(std::string(2'000'001, '\n'), "long.csv"); });
  EXPECT_NE(e.find("long.csv: more than 2000000 lines (the limit for a flight log"),
            std::string::npos)
      << e;
}

TEST(AltosLog, ReadsTheFixture) {
  const LoggedFlight f = ReadFlightLog(kFixtures / "altos_telemetrum.csv");
  EXPECT_EQ(f.format, LogFormat::kAltos);
  // 12 rows, one repeating the previous row's time.
  ASSERT_EQ(f.time_s.size(), 11u);
  ASSERT_EQ(f.notes.size(), 1u);
  EXPECT_TRUE(Contains(f.notes[0], "1 rows repeating")) << f.notes[0];
  EXPECT_DOUBLE_EQ(f.time_s[0], -0.2);
  EXPECT_DOUBLE_EQ(*f.launch_time_s, 0.0);
  EXPECT_DOUBLE_EQ(*f.burnout_time_s, 0.4);
  EXPECT_DOUBLE_EQ(*f.site_elevation_m, 500.0);  // the barometric altitude, not the GPS one
  EXPECT_DOUBLE_EQ(f.altitude_agl_m[4], 2.6);
  ASSERT_TRUE(f.vertical_speed_mps);
  EXPECT_DOUBLE_EQ((*f.vertical_speed_mps)[4], 14.0);
  // AltOS removes 1 g: 0 on the pad is +g0 of specific force, -9.81 in coast is about 0.
  ASSERT_TRUE(f.axial_accel_mps2);
  EXPECT_NEAR((*f.axial_accel_mps2)[0], kG0, kConversionTol * kG0);
  EXPECT_NEAR((*f.axial_accel_mps2)[10], -9.81 + kG0, kConversionTol * kG0);
  EXPECT_FALSE(f.axial_accel_facts.clip_limit);
  EXPECT_DOUBLE_EQ(f.axial_accel_facts.latency_s, 0.0);
  EXPECT_FALSE(f.vertical_speed_facts.measurement);  // AltOS's Kalman filter's speed
  EXPECT_FALSE(f.q_WB);
  EXPECT_EQ(f.state[7], "coast");
}

TEST(AltosLog, PartialChannelIsDroppedWithANote) {
  std::string text = ReadText(kFixtures / "altos_telemetrum.csv");
  text = Replace(text, "   14.00,", "     NaN,");
  const LoggedFlight f = ParseFlightLog(text, "a.csv");
  EXPECT_FALSE(f.vertical_speed_mps);
  EXPECT_TRUE(f.axial_accel_mps2);
  ASSERT_EQ(f.notes.size(), 2u);
  EXPECT_TRUE(Contains(f.notes[0], "speed: 1 of 11 rows are not numbers; channel dropped"))
      << f.notes[0];
}

TEST(AltosLog, BadInputNamesFileAndLine) {
  const std::string base = ReadText(kFixtures / "altos_telemetrum.csv");
  std::string e = ErrorOf(
      [&] { ParseFlightLog(Replace(base, "N0CALL,     0.30,", "N0CALL,     0.15,"), "a.csv"); });
  EXPECT_TRUE(Contains(e, "a.csv:8: time 0.15 s does not increase (previous row 0.2 s)")) << e;
  e = ErrorOf(
      [&] { ParseFlightLog(Replace(base, "502.60,    2.60,", "502.60,     NaN,"), "a.csv"); });
  EXPECT_TRUE(Contains(e, "a.csv:7: column 'height': NaN")) << e;
  e = ErrorOf([&] { ParseFlightLog(Replace(base, "-15.00,", "  fast,"), "a.csv"); });
  EXPECT_TRUE(Contains(e, "a.csv:9: column 'acceleration': not a number: 'fast'")) << e;
  e = ErrorOf([&] { ParseFlightLog(Replace(base, ",height,", ",hgt,"), "a.csv"); });
  EXPECT_TRUE(Contains(e, "a.csv:1: missing column 'height'")) << e;
}

TEST(GenericLog, MappingConvertsUnits) {
  const auto path = kFixtures / "generic.csv";
  const LoggedFlight f =
      ReadFlightLog(path, std::string("time=t_ms:ms, altitude=alt_ft:ft,vertical_speed=vz_fps:fps,"
                                      "axial_accel=ax_g:g"));
  EXPECT_EQ(f.format, LogFormat::kGeneric);
  // A mapped vertical speed is a measurement (e.g. GPS); each channel keeps its time column.
  EXPECT_TRUE(f.vertical_speed_facts.measurement);
  EXPECT_EQ(f.altitude_facts.time_column, "t_ms");
  ASSERT_EQ(f.time_s.size(), 10u);
  EXPECT_NEAR(f.time_s[3], 0.3, kConversionTol);
  EXPECT_NEAR(f.altitude_agl_m[3], 90.0 * 0.3048, kConversionTol * 100.0);
  EXPECT_NEAR((*f.vertical_speed_mps)[3], 60.0 * 0.3048, kConversionTol * 100.0);
  EXPECT_NEAR((*f.axial_accel_mps2)[3], 1.5 * kG0, kConversionTol * 100.0);
  EXPECT_NEAR((*f.axial_accel_mps2)[7], 1.0 * kG0, kConversionTol * 100.0);

  const LoggedFlight g = ReadFlightLog(
      path, std::string("time=t_ms:ms,altitude_msl=alt_ft,axial_accel_gravity_removed=ax_g:mps2"));
  EXPECT_NEAR(g.altitude_agl_m[2], 40.0, kConversionTol * 100.0);  // no unit: SI
  EXPECT_DOUBLE_EQ(*g.site_elevation_m, 0.0);
  EXPECT_NEAR((*g.axial_accel_mps2)[0], 1.5 + kG0, kConversionTol * 100.0);
  EXPECT_FALSE(g.vertical_speed_mps);
}

TEST(GenericLog, BadMappingsAndCellsAreNamed) {
  const auto path = kFixtures / "generic.csv";
  const auto err = [&](const std::string& map) {
    return ErrorOf([&] { ReadFlightLog(path, map); });
  };
  std::string e = err("time=t_ms:ms");
  EXPECT_TRUE(Contains(e, "generic.csv: column mapping: an altitude")) << e;
  e = err("altitude=alt_ft:ft");
  EXPECT_TRUE(Contains(e, "the time field is required")) << e;
  e = err("time=t_ms:min,altitude=alt_ft:ft");
  EXPECT_TRUE(Contains(e, "unknown unit 'min' for time (s, ms, us)")) << e;
  e = err("time=t_ms:ms,altitude=alt_ft:ft,speed=vz_fps:fps");
  EXPECT_TRUE(Contains(e, "unknown field 'speed'")) << e;
  e = err("time=t_ms:ms,altitude=alt_ft:ft,time=t_ms:s");
  EXPECT_TRUE(Contains(e, "field 'time' given twice")) << e;
  e = err("time=t:s,altitude=alt_ft:ft");
  EXPECT_TRUE(Contains(e, "generic.csv:1: missing column 't'")) << e;
  e = ErrorOf([&] {
    ParseFlightLog(Replace(ReadText(path), "300,90.0", "300,9O.0"), "g.csv",
                   std::string("time=t_ms:ms,altitude=alt_ft:ft"));
  });
  EXPECT_TRUE(Contains(e, "g.csv:5: column 'alt_ft': not a number: '9O.0'")) << e;
}

TEST(GenericLog, SemicolonSeparatedWithHashHeader) {
  std::string text = "# time;h\n";
  for (int i = 0; i < 10; ++i) text += std::to_string(i) + ";" + std::to_string(2 * i) + "\n";
  const LoggedFlight f = ParseFlightLog(text, "s.csv", std::string("time=time,altitude=h:m"));
  EXPECT_EQ(f.altitude_agl_m[9], 18.0);
}

}  // namespace
}  // namespace tvc::tuner
