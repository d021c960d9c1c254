// Flight logs -> LoggedFlight, the one shape `tvc-tune fit` consumes.
//
// Three formats, told apart by the first line (a column mapping forces the generic one):
//  1. The project's own flight log (docs/FORMATS.md, written by the firmware): first line
//     "# tvc-flight-log 1", second the column names, one row per control tick. Columns are found by
//     name. altitude_agl_m = baro_altitude_m minus the pad altitude (the mean over the INITIAL
//     rows; the first row's when there are none); axial_accel_mps2 = accel_z_mps2 (the IMU's
//     specific force along the body axis; it clips at +-4 g, its clip_limit, and lags by 10 ms);
//     q_WB from q_w..q_z as logged (the fused quaternion the firmware read); vertical_speed_mps is
//     the firmware estimator's (not a measurement); launch = first ASCENT row, burnout = first
//     CRUISE row; site_elevation_m = the pad's barometric altitude.
//  2. AltOS CSV exports (TeleMetrum, TeleMega, EasyMega, ...): first line the header prefixed by
//     '#'. time is seconds from launch (so launch_time_s = 0), height is AGL, speed the vertical
//     speed, and acceleration the axial acceleration with one g removed: it reads 0 at rest on the
//     pad and about -9.6 m/s^2 in coast near apogee, where drag vanishes and the specific force is
//     0. Hence axial specific force = acceleration + g0. The first of duplicated column names
//     wins (AltOS writes "altitude" twice: barometric, then GPS). site_elevation_m = altitude -
//     height (the pad's pressure altitude in the standard atmosphere). Partial rows: AltOS repeats
//     a row when only the GPS part changed, so rows whose time equals the previous row's are
//     dropped; an optional channel (speed, acceleration) with "NaN" in any row is dropped as a
//     whole, with a note (TeleMega leaves speed NaN during the ascent). time and height must be
//     numbers in every row.
//  3. Generic CSV with a column mapping "field=column:unit,...": fields time, altitude (AGL) or
//     altitude_msl (AGL = value - first value), vertical_speed, axial_accel (specific force, what
//     an accelerometer reads, +1 g at rest) or axial_accel_gravity_removed (reads 0 at rest), and
//     optionally a time column of a channel's own, altitude_time, vertical_speed_time and
//     axial_accel_time (channels logged at different rates in one file); a channel without one
//     uses `time`. Units (a missing unit means SI): time s|ms|us; length m|ft|feet|foot|km;
//     speed mps|m/s|fps|ft/s|km/h|kmh|mph; acceleration mps2|m/s^2|m/s2|g|fps2|ft/s^2. The first
//     line (a leading '#' allowed) names the columns; cells split on ',' (or ';' or tab when the
//     header has no comma). A blank channel cell is "not sampled in this row"; a channel value
//     whose time cell is blank is an error. The samples of all channels are merged on their
//     times: time_s is every distinct sample time, and a channel is NaN at the times it was not
//     sampled. Each time column must increase strictly down the rows where it is used.
// Own logs allow no gaps: a cell that is not a finite number is an error naming the file, line
// and column; so is, in a generic log, a non-blank cell that is not one. In every format time must
// increase strictly (AltOS: after dropping the repeats) and there must be at least kMinLogRows
// rows. Lines starting with '#' after the header and blank lines are skipped. Every error is a
// std::runtime_error "<file>:<line>: <problem>".
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tvc::tuner {

inline constexpr std::size_t kMinLogRows = 10;

enum class LogFormat { kOwn, kAltos, kGeneric };

// "tvc-flight-log 1", "altos", "generic": the names `fit --format` and the report use.
std::string LogFormatName(LogFormat format);

// What one logged channel's numbers are, as its format defines them: the fit weighs a channel by
// these facts, not by the name of the format it came in.
struct ChannelFacts {
  // A sensor's reading (fitted); false: an estimator's output computed from other channels (the
  // firmware's or AltOS's vertical speed), which adds no information and is not fitted.
  bool measurement = true;
  // The reading shows the world this long before its time stamp (the own log's IMU values are one
  // 10 ms fusion period old, docs/DESIGN.md, "Sensor and actuator figures").
  double latency_s = 0.0;
  std::optional<double> clip_limit;  // |reading| at which the sensor saturates, if known
  // A reading within this fraction of clip_limit counts as clipped (the chip's range is nominal;
  // its last counts are already compressed).
  static constexpr double kClipMargin = 0.98;
  std::string time_column;  // the column its time stamps come from
};

struct LoggedFlight {
  std::string source;  // file path
  LogFormat format = LogFormat::kOwn;
  std::vector<double> time_s;  // strictly increasing
  // Same length as time_s; NaN where a generic log's channel was not sampled (every other format:
  // all finite).
  std::vector<double> altitude_agl_m;
  std::optional<std::vector<double>> vertical_speed_mps;
  // Specific force along the body axis, +up through the nose: what an axial accelerometer reads
  // (+g at rest on the pad).
  std::optional<std::vector<double>> axial_accel_mps2;
  ChannelFacts altitude_facts, vertical_speed_facts, axial_accel_facts;
  std::optional<std::vector<std::array<double, 4>>> q_WB;  // w, x, y, z as logged
  // The own log's control channels (tvc-tune identify), each present when all its columns are:
  // the raw gyro rates (body x, y, z, rad/s, with the chip's bias, latency ImuTiming's), the
  // flight computer's gimbal command of the tick (x, y, rad, before the servo), and the
  // estimator's thrust (N), mass (kg) and velocity (launch frame, m/s).
  std::optional<std::vector<std::array<double, 3>>> gyro_radps;
  std::optional<std::vector<std::array<double, 2>>> gimbal_cmd_rad;
  std::optional<std::vector<double>> thrust_n;
  std::optional<std::vector<double>> mass_kg;
  std::optional<std::vector<std::array<double, 3>>> vel_W_mps;
  // The own log's raw accelerometer (body x, y, z, m/s^2, specific force), when all three
  // columns are there.
  std::optional<std::vector<std::array<double, 3>>> accel_mps2;
  // A bench log (the console's recorded sequence, fw::kLogBenchLine): per row, whether it lies
  // between a "# bench" line and its "# bench end" (or the log's end); empty: not a bench log.
  std::vector<bool> bench_row;
  std::vector<std::string> state;  // per row, as logged (upper-case for the own log); or empty
  std::optional<double> launch_time_s;
  std::optional<double> burnout_time_s;
  std::optional<double> site_elevation_m;
  std::vector<std::string> notes;  // what the reader dropped or assumed, for the report
};

// One field of a generic CSV mapping.
struct ColumnMap {
  std::string column;
  double scale = 1.0;   // to SI
  double offset = 0.0;  // added after scaling (g removed -> specific force)
};

struct ColumnMapping {
  ColumnMap time;
  // A channel's own time column (scale to seconds); none: `time`.
  std::optional<ColumnMap> altitude_time, vertical_speed_time, axial_accel_time;
  std::optional<ColumnMap> altitude;      // AGL
  std::optional<ColumnMap> altitude_msl;  // AGL = value - first value
  std::optional<ColumnMap> vertical_speed;
  std::optional<ColumnMap> axial_accel;  // specific force (offset folded in)
};

// Parses "time=t:s,altitude=alt:ft,..."; throws std::runtime_error naming the bad entry.
ColumnMapping ParseColumnMapping(std::string_view spec);

// Reads a log file (format detected from the first line, or generic when `mapping` is given).
LoggedFlight ReadFlightLog(const std::filesystem::path& path,
                           const std::optional<std::string>& mapping = std::nullopt);

// The same on text in memory; `source` names it in messages.
LoggedFlight ParseFlightLog(std::string_view text, std::string_view source,
                            const std::optional<std::string>& mapping = std::nullopt);

}  // namespace tvc::tuner
