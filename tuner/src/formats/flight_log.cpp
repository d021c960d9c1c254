#include "tvc/tuner/formats/flight_log.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "tvc/core/math.hpp"
#include "tvc/fw/log_format.hpp"
#include "tvc/tuner/base/fs_util.hpp"

namespace tvc::tuner {

namespace {

constexpr double kMile = 1609.344;  // m
constexpr double kKmh = 1.0 / 3.6;  // m/s
constexpr double kImuClipG = 4.0;   // BNO055 accelerometer range in fusion modes

struct Line {
  std::size_t number;  // 1-based
  std::string_view text;
};

// A log's lines, at most kMaxLogLines of them (blank and comment lines count: a file of line ends
// alone would otherwise cost a record each).
constexpr std::size_t kMaxLogLines = 2'000'000;

std::vector<Line> SplitLines(std::string_view text, const std::string& source) {
  std::vector<Line> lines;
  std::size_t number = 1;
  std::size_t start = 0;
  // Line ends: LF, CR LF, or a CR alone (old Mac exports).
  while (start <= text.size()) {
    auto end = text.find_first_of("\r\n", start);
    if (end == std::string_view::npos) end = text.size();
    if (lines.size() == kMaxLogLines) {
      throw std::runtime_error(source + ": more than " + std::to_string(kMaxLogLines) +
                               " lines (the limit for a flight log: 5.5 hours at 100 Hz)");
    }
    lines.push_back({number, text.substr(start, end - start)});
    ++number;
    if (end == text.size()) break;
    start = end + (text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n' ? 2 : 1);
  }
  return lines;
}

// Cells of one line; double quotes protect delimiters (RFC 4180), surrounding blanks trimmed.
std::vector<std::string> SplitCells(std::string_view line, char delim) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == delim) {
      cells.emplace_back(Trim(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.emplace_back(Trim(cell));
  return cells;
}

// A parsed table: column names and rows of cells with their line numbers.
struct Table {
  std::string source;
  std::vector<std::string> columns;
  std::vector<Line> rows;
  std::vector<std::vector<std::string>> cells;
  char delim = ',';

  [[noreturn]] void Fail(std::size_t line, const std::string& what) const {
    throw std::runtime_error(source + ":" + std::to_string(line) + ": " + what);
  }

  // Index of the first column with this name, or -1.
  int Find(std::string_view name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return static_cast<int>(i);
    }
    return -1;
  }

  int Require(std::string_view name, std::size_t header_line, const std::string& format) const {
    const int i = Find(name);
    if (i < 0) Fail(header_line, "missing column '" + std::string(name) + "' (" + format + ")");
    return i;
  }

  // A finite number, else an error naming line and column.
  double Number(std::size_t row, int col) const {
    const std::string& cell = cells[row][static_cast<std::size_t>(col)];
    double v = 0.0;
    if (!ParseDouble(cell, v)) {
      Fail(rows[row].number, "column '" + columns[static_cast<std::size_t>(col)] +
                                 "': not a number: '" + Excerpt(cell) + "'");
    }
    if (!std::isfinite(v)) {
      Fail(rows[row].number, "column '" + columns[static_cast<std::size_t>(col)] + "': " + cell +
                                 " (every cell of this column must be a finite number)");
    }
    return v;
  }

  // A number, NaN allowed (an AltOS channel that is not available in this row).
  double NumberOrNan(std::size_t row, int col) const {
    const std::string& cell = cells[row][static_cast<std::size_t>(col)];
    double v = 0.0;
    if (!ParseDouble(cell, v)) {
      Fail(rows[row].number, "column '" + columns[static_cast<std::size_t>(col)] +
                                 "': not a number: '" + Excerpt(cell) + "'");
    }
    return v;
  }
};

// Header line `header_index` and data below it; '#' lines and blank lines after it are skipped.
Table ReadTable(const std::vector<Line>& lines, std::size_t header_index, std::string source,
                bool strip_hash, bool auto_delim) {
  Table t;
  t.source = std::move(source);
  std::string_view header = Trim(lines[header_index].text);
  if (strip_hash && !header.empty() && header.front() == '#') header.remove_prefix(1);
  if (auto_delim && header.find(',') == std::string_view::npos) {
    if (header.find(';') != std::string_view::npos) {
      t.delim = ';';
    } else if (header.find('\t') != std::string_view::npos) {
      t.delim = '\t';
    }
  }
  t.columns = SplitCells(header, t.delim);
  if (t.columns.size() == 1 && t.columns[0].empty()) {
    t.Fail(lines[header_index].number, "empty header line (expected column names)");
  }
  for (std::size_t i = header_index + 1; i < lines.size(); ++i) {
    const std::string_view s = Trim(lines[i].text);
    if (s.empty() || s.front() == '#') continue;
    auto cells = SplitCells(s, t.delim);
    if (cells.size() != t.columns.size()) {
      t.Fail(lines[i].number, "has " + std::to_string(cells.size()) + " cells, the header has " +
                                  std::to_string(t.columns.size()));
    }
    t.rows.push_back(lines[i]);
    t.cells.push_back(std::move(cells));
  }
  return t;
}

void CheckRows(const Table& t, std::size_t n, std::size_t header_line) {
  if (n == 0) t.Fail(header_line, "no data rows");
  if (n < kMinLogRows) {
    t.Fail(header_line, "only " + std::to_string(n) + " data rows; a fit needs at least " +
                            std::to_string(kMinLogRows));
  }
}

void CheckIncreasing(const Table& t, std::size_t row, double previous, double now) {
  if (!(now > previous)) {
    t.Fail(t.rows[row].number, "time " + FormatDouble(now) + " s does not increase (previous row " +
                                   FormatDouble(previous) + " s)");
  }
}

std::size_t FirstNonBlank(const std::vector<Line>& lines, const std::string& source) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!Trim(lines[i].text).empty()) return i;
  }
  throw std::runtime_error(source + ":1: empty file");
}

const std::vector<std::string> kOwnStates = {"INITIAL", "ASCENT", "CRUISE",
                                             "DROGUE",  "MAIN",   "GROUND"};

// The own log's first line, "# tvc-flight-log 1", as the firmware writes it (fw::kLogVersionLine):
// its magic and the version this reader knows.
constexpr std::string_view kOwnLogMagic = "# tvc-flight-log";
constexpr std::string_view OwnLogVersion() {
  std::string_view line = fw::kLogVersionLine;
  line.remove_prefix(kOwnLogMagic.size() + 1);
  line.remove_suffix(1);  // the newline
  return line;
}
static_assert(std::string_view(fw::kLogVersionLine).substr(0, kOwnLogMagic.size()) == kOwnLogMagic);
// Whether `name` is one of the columns the firmware writes (fw::kLogColumns).
constexpr bool IsOwnLogColumn(std::string_view name) {
  std::string_view columns = fw::kLogColumns;
  while (!columns.empty()) {
    const std::size_t end = columns.find_first_of(",\n");
    if (columns.substr(0, end) == name) return true;
    if (end == std::string_view::npos) break;
    columns.remove_prefix(end + 1);
  }
  return false;
}
// The own log's columns this reader uses, each checked at compile time against the firmware's.
constexpr std::string_view kColTime = "time_s", kColState = "state", kColBaro = "baro_altitude_m",
                           kColAxialAccel = "accel_z_mps2",
                           kColVerticalSpeed = "vertical_speed_mps";
constexpr std::array<std::string_view, 4> kColQuaternion = {"q_w", "q_x", "q_y", "q_z"};
constexpr std::array<std::string_view, 3> kColGyro = {"gyro_x_radps", "gyro_y_radps",
                                                      "gyro_z_radps"};
constexpr std::array<std::string_view, 2> kColGimbal = {"gimbal_x_rad", "gimbal_y_rad"};
constexpr std::array<std::string_view, 3> kColAccel = {"accel_x_mps2", "accel_y_mps2",
                                                       "accel_z_mps2"};
constexpr std::array<std::string_view, 3> kColVelocity = {"vel_x_mps", "vel_y_mps", "vel_z_mps"};
constexpr std::string_view kColThrust = "thrust_n", kColMass = "mass_kg";
static_assert(IsOwnLogColumn(kColGyro[0]) && IsOwnLogColumn(kColGyro[1]) &&
              IsOwnLogColumn(kColGyro[2]) && IsOwnLogColumn(kColGimbal[0]) &&
              IsOwnLogColumn(kColGimbal[1]) && IsOwnLogColumn(kColVelocity[0]) &&
              IsOwnLogColumn(kColVelocity[1]) && IsOwnLogColumn(kColVelocity[2]) &&
              IsOwnLogColumn(kColThrust) && IsOwnLogColumn(kColMass));

// The columns of `names` found in t: all of them, or none (then empty).
template <std::size_t N>
std::optional<std::array<int, N>> FindAll(const Table& t,
                                          const std::array<std::string_view, N>& names) {
  std::array<int, N> c{};
  for (std::size_t k = 0; k < N; ++k) {
    c[k] = t.Find(names[k]);
    if (c[k] < 0) return std::nullopt;
  }
  return c;
}
static_assert(IsOwnLogColumn(kColTime) && IsOwnLogColumn(kColState) && IsOwnLogColumn(kColBaro) &&
              IsOwnLogColumn(kColAxialAccel) && IsOwnLogColumn(kColVerticalSpeed) &&
              IsOwnLogColumn(kColQuaternion[0]) && IsOwnLogColumn(kColQuaternion[1]) &&
              IsOwnLogColumn(kColQuaternion[2]) && IsOwnLogColumn(kColQuaternion[3]) &&
              !IsOwnLogColumn("time"));
// The IMU values of the own log lag the world by one 10 ms fusion period (docs/DESIGN.md, "Sensor
// and actuator figures").
constexpr double kOwnLogImuLatency = 0.01;

LoggedFlight ParseOwnLog(const std::vector<Line>& lines, std::size_t first,
                         const std::string& source) {
  const std::string_view version_line = Trim(lines[first].text);
  const std::string_view version = Trim(version_line.substr(kOwnLogMagic.size()));
  if (version != OwnLogVersion()) {
    throw std::runtime_error(source + ":" + std::to_string(lines[first].number) +
                             ": unsupported tvc-flight-log version '" + std::string(version) +
                             "' (this reader knows version " + std::string(OwnLogVersion()) + ")");
  }
  if (first + 1 >= lines.size() || Trim(lines[first + 1].text).empty()) {
    throw std::runtime_error(source + ":" + std::to_string(lines[first].number + 1) +
                             ": missing the column-name line");
  }
  const std::size_t header_line = lines[first + 1].number;
  const Table t = ReadTable(lines, first + 1, source, false, false);
  const std::string fmt = LogFormatName(LogFormat::kOwn);
  const int c_time = t.Require(kColTime, header_line, fmt);
  const int c_state = t.Require(kColState, header_line, fmt);
  const int c_baro = t.Require(kColBaro, header_line, fmt);
  const int c_az = t.Find(kColAxialAccel);
  const int c_vz = t.Find(kColVerticalSpeed);
  std::array<int, 4> c_q{};
  for (std::size_t k = 0; k < 4; ++k) c_q[k] = t.Find(kColQuaternion[k]);
  const int q_found =
      static_cast<int>(std::count_if(c_q.begin(), c_q.end(), [](int c) { return c >= 0; }));
  if (q_found != 0 && q_found != 4) t.Fail(header_line, "needs all of q_w, q_x, q_y, q_z or none");

  const std::size_t n = t.rows.size();
  CheckRows(t, n, header_line);
  LoggedFlight f;
  f.source = source;
  f.format = LogFormat::kOwn;
  f.altitude_facts.time_column = kColTime;
  // The firmware's vertical speed is its estimator's output, from the barometer and accelerometer.
  f.vertical_speed_facts = {false, 0.0, std::nullopt, std::string(kColTime)};
  f.axial_accel_facts = {true, kOwnLogImuLatency, kImuClipG * kG0, std::string(kColTime)};
  f.time_s.reserve(n);
  f.state.reserve(n);
  std::vector<double> baro;
  baro.reserve(n);
  if (c_az >= 0) {
    f.axial_accel_mps2.emplace();
  }
  if (c_vz >= 0) f.vertical_speed_mps.emplace();
  if (q_found == 4) f.q_WB.emplace();
  const auto c_gyro = FindAll(t, kColGyro);
  const auto c_gimbal = FindAll(t, kColGimbal);
  const auto c_vel = FindAll(t, kColVelocity);
  const int c_thrust = t.Find(kColThrust);
  const int c_mass = t.Find(kColMass);
  if (c_gyro) f.gyro_radps.emplace();
  if (c_gimbal) f.gimbal_cmd_rad.emplace();
  const auto c_accel = FindAll(t, kColAccel);
  if (c_accel) f.accel_mps2.emplace();
  // The bench's marks (comment lines, which the table skips): the line ranges of its sequences.
  const std::string_view bench_start = Trim(fw::kLogBenchLine);
  const std::string_view bench_end = Trim(fw::kLogBenchEndLine);
  std::vector<std::pair<std::size_t, std::size_t>> bench_lines;  // [start, end) line numbers
  for (std::size_t i = first + 2; i < lines.size(); ++i) {
    const std::string_view text = Trim(lines[i].text);
    if (text == bench_start) {
      bench_lines.push_back({lines[i].number, static_cast<std::size_t>(-1)});
    } else if (text == bench_end && !bench_lines.empty() &&
               bench_lines.back().second == static_cast<std::size_t>(-1)) {
      bench_lines.back().second = lines[i].number;
    }
  }
  if (c_vel) f.vel_W_mps.emplace();
  if (c_thrust >= 0) f.thrust_n.emplace();
  if (c_mass >= 0) f.mass_kg.emplace();
  for (std::size_t r = 0; r < n; ++r) {
    const double time = t.Number(r, c_time);
    if (r > 0) CheckIncreasing(t, r, f.time_s.back(), time);
    f.time_s.push_back(time);
    std::string state = Upper(t.cells[r][static_cast<std::size_t>(c_state)]);
    double index = 0.0;
    if (ParseDouble(state, index) && index >= 0.0 && index < 6.0 && index == std::floor(index)) {
      state = kOwnStates[static_cast<std::size_t>(index)];
    }
    if (std::find(kOwnStates.begin(), kOwnStates.end(), state) == kOwnStates.end()) {
      t.Fail(t.rows[r].number, "column 'state': unknown state '" +
                                   Excerpt(t.cells[r][static_cast<std::size_t>(c_state)]) + "'");
    }
    if (state == "ASCENT" && !f.launch_time_s) f.launch_time_s = time;
    if (state == "CRUISE" && !f.burnout_time_s) f.burnout_time_s = time;
    f.state.push_back(std::move(state));
    baro.push_back(t.Number(r, c_baro));
    if (c_az >= 0) f.axial_accel_mps2->push_back(t.Number(r, c_az));
    if (c_vz >= 0) f.vertical_speed_mps->push_back(t.Number(r, c_vz));
    if (q_found == 4) {
      f.q_WB->push_back(
          {t.Number(r, c_q[0]), t.Number(r, c_q[1]), t.Number(r, c_q[2]), t.Number(r, c_q[3])});
    }
    if (c_gyro) {
      const auto& c = *c_gyro;
      f.gyro_radps->push_back({t.Number(r, c[0]), t.Number(r, c[1]), t.Number(r, c[2])});
    }
    if (c_gimbal) {
      f.gimbal_cmd_rad->push_back({t.Number(r, (*c_gimbal)[0]), t.Number(r, (*c_gimbal)[1])});
    }
    if (c_vel) {
      const auto& c = *c_vel;
      f.vel_W_mps->push_back({t.Number(r, c[0]), t.Number(r, c[1]), t.Number(r, c[2])});
    }
    if (c_thrust >= 0) f.thrust_n->push_back(t.Number(r, c_thrust));
    if (c_mass >= 0) f.mass_kg->push_back(t.Number(r, c_mass));
    if (c_accel) {
      const auto& c = *c_accel;
      f.accel_mps2->push_back({t.Number(r, c[0]), t.Number(r, c[1]), t.Number(r, c[2])});
    }
  }
  if (!bench_lines.empty()) {
    f.bench_row.assign(n, false);
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t line = t.rows[r].number;
      for (const auto& [start, end] : bench_lines)
        if (line > start && line < end) f.bench_row[r] = true;
    }
  }
  double pad_sum = 0.0;
  std::size_t pad_rows = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (f.state[r] == "INITIAL") {
      pad_sum += baro[r];
      ++pad_rows;
    }
  }
  double pad = baro.front();
  if (pad_rows > 0) {
    pad = pad_sum / static_cast<double>(pad_rows);
  } else {
    f.notes.push_back("no INITIAL rows: pad altitude taken from the first row");
  }
  f.site_elevation_m = pad;
  f.altitude_agl_m.reserve(n);
  for (const double b : baro) f.altitude_agl_m.push_back(b - pad);
  return f;
}

bool LooksLikeAltos(std::string_view first_line) {
  if (first_line.empty() || first_line.front() != '#') return false;
  const auto cells = SplitCells(first_line.substr(1), ',');
  const auto has = [&](std::string_view name) {
    return std::find(cells.begin(), cells.end(), name) != cells.end();
  };
  return has("version") && has("serial") && has("flight");
}

LoggedFlight ParseAltos(const std::vector<Line>& lines, std::size_t first,
                        const std::string& source) {
  const std::size_t header_line = lines[first].number;
  const Table t = ReadTable(lines, first, source, true, false);
  const std::string fmt = "AltOS CSV";
  const int c_time = t.Require("time", header_line, fmt);
  const int c_height = t.Require("height", header_line, fmt);
  const int c_state = t.Find("state_name");
  const int c_accel = t.Find("acceleration");
  const int c_speed = t.Find("speed");
  const int c_alt = t.Find("altitude");  // the first "altitude" is the barometric one

  LoggedFlight f;
  f.source = source;
  f.format = LogFormat::kAltos;
  f.altitude_facts.time_column = "time";
  // AltOS's speed is its Kalman filter's, from the barometer and the accelerometer.
  f.vertical_speed_facts = {false, 0.0, std::nullopt, "time"};
  f.axial_accel_facts.time_column = "time";
  f.launch_time_s = 0.0;  // AltOS time counts from launch detection
  std::vector<double> accel;
  std::vector<double> speed;
  std::size_t accel_nan = 0;
  std::size_t speed_nan = 0;
  std::size_t repeats = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double time = t.Number(r, c_time);
    if (!f.time_s.empty() && time == f.time_s.back()) {
      ++repeats;
      continue;
    }
    if (!f.time_s.empty()) CheckIncreasing(t, r, f.time_s.back(), time);
    f.time_s.push_back(time);
    const double height = t.Number(r, c_height);
    f.altitude_agl_m.push_back(height);
    if (c_alt >= 0 && !f.site_elevation_m) {
      const double alt = t.NumberOrNan(r, c_alt);
      if (std::isfinite(alt)) f.site_elevation_m = alt - height;
    }
    if (c_state >= 0) {
      std::string state = Lower(t.cells[r][static_cast<std::size_t>(c_state)]);
      if (state == "coast" && !f.burnout_time_s) f.burnout_time_s = time;
      f.state.push_back(std::move(state));
    }
    if (c_accel >= 0) {
      const double a = t.NumberOrNan(r, c_accel);
      if (!std::isfinite(a)) ++accel_nan;
      accel.push_back(a + kG0);  // gravity removed by AltOS -> specific force
    }
    if (c_speed >= 0) {
      const double v = t.NumberOrNan(r, c_speed);
      if (!std::isfinite(v)) ++speed_nan;
      speed.push_back(v);
    }
  }
  CheckRows(t, f.time_s.size(), header_line);
  const auto keep = [&](const char* name, std::vector<double>& channel, std::size_t nan_rows,
                        std::optional<std::vector<double>>& out) {
    if (nan_rows == 0) {
      out = std::move(channel);
    } else {
      f.notes.push_back(std::string(name) + ": " + std::to_string(nan_rows) + " of " +
                        std::to_string(channel.size()) + " rows are not numbers; channel dropped");
    }
  };
  if (c_accel >= 0) keep("acceleration", accel, accel_nan, f.axial_accel_mps2);
  if (c_speed >= 0) keep("speed", speed, speed_nan, f.vertical_speed_mps);
  if (repeats > 0) {
    f.notes.push_back(std::to_string(repeats) +
                      " rows repeating the previous row's time were dropped");
  }
  return f;
}

ColumnMap ParseOneMap(std::string_view entry, std::string_view field, std::string_view rest,
                      const std::vector<std::pair<std::string, double>>& units) {
  ColumnMap m;
  const auto colon = rest.rfind(':');
  m.column = std::string(Trim(colon == std::string_view::npos ? rest : rest.substr(0, colon)));
  if (m.column.empty()) {
    throw std::runtime_error("column mapping '" + std::string(entry) + "': empty column name");
  }
  if (colon == std::string_view::npos) return m;  // SI
  const std::string unit = Lower(Trim(rest.substr(colon + 1)));
  std::string known;
  for (const auto& [name, scale] : units) {
    if (unit == name) {
      m.scale = scale;
      return m;
    }
    known += (known.empty() ? "" : ", ") + name;
  }
  throw std::runtime_error("column mapping '" + std::string(entry) + "': unknown unit '" + unit +
                           "' for " + std::string(field) + " (" + known + ")");
}

LoggedFlight ParseGeneric(const std::vector<Line>& lines, std::size_t first,
                          const std::string& source, const ColumnMapping& map) {
  const std::size_t header_line = lines[first].number;
  const Table t = ReadTable(lines, first, source, true, true);
  const std::string fmt = "named in the column mapping";
  const std::size_t n = t.rows.size();
  CheckRows(t, n, header_line);

  // The channels, each with its value column and its time column.
  enum { kAlt = 0, kVz = 1, kAx = 2 };
  struct Channel {
    const ColumnMap* value;
    const ColumnMap* time;
    int c_value = -1;
    int c_time = -1;
  };
  const ColumnMap& alt_map = map.altitude ? *map.altitude : *map.altitude_msl;
  std::array<Channel, 3> ch = {
      Channel{&alt_map, map.altitude_time ? &*map.altitude_time : &map.time},
      Channel{map.vertical_speed ? &*map.vertical_speed : nullptr,
              map.vertical_speed_time ? &*map.vertical_speed_time : &map.time},
      Channel{map.axial_accel ? &*map.axial_accel : nullptr,
              map.axial_accel_time ? &*map.axial_accel_time : &map.time}};
  for (Channel& c : ch) {
    if (c.value == nullptr) continue;
    c.c_value = t.Require(c.value->column, header_line, fmt);
    c.c_time = t.Require(c.time->column, header_line, fmt);
  }
  // Every sample (time, channel, value), each time column strictly increasing down the rows.
  struct Sample {
    double time;
    int channel;
    double value;
  };
  std::vector<Sample> samples;
  struct LastTime {
    int column;
    std::size_t row;
    double time;
  };
  std::vector<LastTime> last_time;  // per time column used so far
  for (std::size_t r = 0; r < n; ++r) {
    for (int k = 0; k < 3; ++k) {
      const Channel& c = ch[static_cast<std::size_t>(k)];
      if (c.value == nullptr) continue;
      if (t.cells[r][static_cast<std::size_t>(c.c_value)].empty()) continue;  // not sampled
      if (t.cells[r][static_cast<std::size_t>(c.c_time)].empty()) {
        t.Fail(t.rows[r].number, "column '" + c.value->column +
                                     "' has a value but its time column '" + c.time->column +
                                     "' is blank");
      }
      const double time = t.Number(r, c.c_time) * c.time->scale;
      auto it = std::find_if(last_time.begin(), last_time.end(),
                             [&](const LastTime& l) { return l.column == c.c_time; });
      if (it == last_time.end()) {
        last_time.push_back({c.c_time, r, time});
      } else if (it->row != r) {
        CheckIncreasing(t, r, it->time, time);
        it->row = r;
        it->time = time;
      }
      samples.push_back({time, k, t.Number(r, c.c_value) * c.value->scale + c.value->offset});
    }
  }
  if (std::none_of(samples.begin(), samples.end(),
                   [](const Sample& x) { return x.channel == kAlt; }))
    t.Fail(header_line, "column '" + alt_map.column + "' (altitude) has no values");
  std::stable_sort(samples.begin(), samples.end(),
                   [](const Sample& x, const Sample& y) { return x.time < y.time; });

  LoggedFlight f;
  f.source = source;
  f.format = LogFormat::kGeneric;
  f.altitude_facts.time_column = ch[kAlt].time->column;
  if (ch[kVz].value) f.vertical_speed_facts.time_column = ch[kVz].time->column;
  if (ch[kAx].value) f.axial_accel_facts.time_column = ch[kAx].time->column;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<std::vector<double>, 3> values;
  for (const Sample& x : samples) {
    if (f.time_s.empty() || x.time != f.time_s.back()) {
      f.time_s.push_back(x.time);
      for (auto& v : values) v.push_back(nan);
    }
    values[static_cast<std::size_t>(x.channel)].back() = x.value;
  }
  f.altitude_agl_m = std::move(values[kAlt]);
  if (map.vertical_speed) f.vertical_speed_mps = std::move(values[kVz]);
  if (map.axial_accel) f.axial_accel_mps2 = std::move(values[kAx]);
  if (map.altitude_msl) {
    const double pad = *std::find_if(f.altitude_agl_m.begin(), f.altitude_agl_m.end(),
                                     [](double a) { return std::isfinite(a); });
    f.site_elevation_m = pad;
    for (auto& a : f.altitude_agl_m) a -= pad;
    f.notes.push_back("altitude above the first sample's (" + FormatDouble(pad) +
                      " m) taken as AGL");
  }
  return f;
}

}  // namespace

ColumnMapping ParseColumnMapping(std::string_view spec) {
  const std::vector<std::pair<std::string, double>> time_units = {
      {"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}};
  const std::vector<std::pair<std::string, double>> length_units = {
      {"m", 1.0}, {"ft", kFoot}, {"feet", kFoot}, {"foot", kFoot}, {"km", 1000.0}};
  const std::vector<std::pair<std::string, double>> speed_units = {
      {"mps", 1.0},   {"m/s", 1.0},  {"fps", kFoot},         {"ft/s", kFoot},
      {"km/h", kKmh}, {"kmh", kKmh}, {"mph", kMile / 3600.0}};
  const std::vector<std::pair<std::string, double>> accel_units = {
      {"mps2", 1.0}, {"m/s^2", 1.0}, {"m/s2", 1.0}, {"g", kG0}, {"fps2", kFoot}, {"ft/s^2", kFoot}};
  ColumnMapping m;
  bool has_time = false;
  std::vector<std::string> seen;
  std::size_t start = 0;
  while (start <= spec.size()) {
    auto end = spec.find(',', start);
    if (end == std::string_view::npos) end = spec.size();
    const std::string_view entry = Trim(spec.substr(start, end - start));
    start = end + 1;
    if (entry.empty()) {
      if (end == spec.size()) break;
      continue;
    }
    const auto eq = entry.find('=');
    if (eq == std::string_view::npos) {
      throw std::runtime_error("column mapping '" + std::string(entry) +
                               "': expected field=column:unit");
    }
    const std::string field(Trim(entry.substr(0, eq)));
    const std::string_view rest = entry.substr(eq + 1);
    if (std::find(seen.begin(), seen.end(), field) != seen.end()) {
      throw std::runtime_error("column mapping: field '" + field + "' given twice");
    }
    seen.push_back(field);
    if (field == "time") {
      m.time = ParseOneMap(entry, field, rest, time_units);
      has_time = true;
    } else if (field == "altitude_time") {
      m.altitude_time = ParseOneMap(entry, field, rest, time_units);
    } else if (field == "vertical_speed_time") {
      m.vertical_speed_time = ParseOneMap(entry, field, rest, time_units);
    } else if (field == "axial_accel_time") {
      m.axial_accel_time = ParseOneMap(entry, field, rest, time_units);
    } else if (field == "altitude") {
      m.altitude = ParseOneMap(entry, field, rest, length_units);
    } else if (field == "altitude_msl") {
      m.altitude_msl = ParseOneMap(entry, field, rest, length_units);
    } else if (field == "vertical_speed") {
      m.vertical_speed = ParseOneMap(entry, field, rest, speed_units);
    } else if (field == "axial_accel" || field == "axial_accel_gravity_removed") {
      if (m.axial_accel) {
        throw std::runtime_error(
            "column mapping: give axial_accel or axial_accel_gravity_removed, not both");
      }
      m.axial_accel = ParseOneMap(entry, field, rest, accel_units);
      if (field == "axial_accel_gravity_removed") m.axial_accel->offset = kG0;
    } else {
      throw std::runtime_error("column mapping '" + std::string(entry) + "': unknown field '" +
                               field +
                               "' (time, altitude, altitude_msl, vertical_speed, axial_accel, "
                               "axial_accel_gravity_removed, altitude_time, vertical_speed_time, "
                               "axial_accel_time)");
    }
    if (end == spec.size()) break;
  }
  if (!has_time) throw std::runtime_error("column mapping: the time field is required");
  if (!m.altitude && !m.altitude_msl) {
    throw std::runtime_error("column mapping: an altitude (or altitude_msl) field is required");
  }
  if (m.altitude && m.altitude_msl) {
    throw std::runtime_error("column mapping: give altitude or altitude_msl, not both");
  }
  if (m.vertical_speed_time && !m.vertical_speed)
    throw std::runtime_error("column mapping: vertical_speed_time without vertical_speed");
  if (m.axial_accel_time && !m.axial_accel)
    throw std::runtime_error("column mapping: axial_accel_time without axial_accel");
  return m;
}

LoggedFlight ParseFlightLog(std::string_view text, std::string_view source_view,
                            const std::optional<std::string>& mapping) {
  const std::string source(source_view);
  const std::vector<Line> lines = SplitLines(text, source);
  const std::size_t first = FirstNonBlank(lines, source);
  const std::string_view head = Trim(lines[first].text);
  if (mapping) {
    ColumnMapping map;
    try {
      map = ParseColumnMapping(*mapping);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(source + ": " + e.what());
    }
    return ParseGeneric(lines, first, source, map);
  }
  if (head.starts_with(kOwnLogMagic)) return ParseOwnLog(lines, first, source);
  if (LooksLikeAltos(head)) return ParseAltos(lines, first, source);
  throw std::runtime_error(source + ":" + std::to_string(lines[first].number) +
                           ": unknown log format (expected '" + std::string(kOwnLogMagic) + " " +
                           std::string(OwnLogVersion()) +
                           "', an AltOS CSV "
                           "export whose first line is '#version,serial,...', or a column "
                           "mapping for a generic CSV)");
}

std::string LogFormatName(LogFormat format) {
  switch (format) {
    case LogFormat::kOwn:
      return std::string(kOwnLogMagic.substr(2)) + " " + std::string(OwnLogVersion());
    case LogFormat::kAltos:
      return "altos";
    case LogFormat::kGeneric:
      return "generic";
  }
  return "unknown";
}

LoggedFlight ReadFlightLog(const std::filesystem::path& path,
                           const std::optional<std::string>& mapping) {
  return ParseFlightLog(ReadFile(path, kMaxLogBytes, "a flight log"), path.string(), mapping);
}

}  // namespace tvc::tuner
