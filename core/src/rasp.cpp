// RASP (.eng) motor file parser; see rasp.hpp for the format.
#include "tvc/core/rasp.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace tvc {
namespace {

[[noreturn]] void Fail(std::string_view source, int line, const std::string& what) {
  throw std::runtime_error(std::string(source) + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    fields.push_back(line.substr(i, j - i));
    i = j;
  }
  return fields;
}

double ParseNumber(std::string_view field, std::string_view what, std::string_view source,
                   int line) {
  double value = 0.0;
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (!field.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last) {
    Fail(source, line, std::string(what) + " '" + std::string(field) + "' is not a number");
  }
  if (!std::isfinite(value)) {
    Fail(source, line, std::string(what) + " '" + std::string(field) + "' is not finite");
  }
  return value;
}

}  // namespace

std::vector<MotorData> ParseRaspAll(std::string_view text, std::string_view source) {
  std::vector<MotorData> motors;
  MotorData motor;
  bool have_header = false;
  int line_no = 0;
  int last_line = 0;
  int rows = 0;
  // Closes the motor being read: checks its curve and appends it.
  const auto finish = [&]() {
    if (!have_header) return;
    if (rows < 2) {
      Fail(source, last_line,
           motor.designation + ": the thrust curve needs at least 2 points, found " +
               std::to_string(rows));
    }
    double peak = 0.0;
    for (const double f : motor.thrust_n) peak = f > peak ? f : peak;
    if (!(peak > 0.0)) Fail(source, last_line, "the thrust curve never rises above zero");
    motors.push_back(std::move(motor));
    motor = MotorData{};
    have_header = false;
    rows = 0;
  };
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const auto fields = SplitFields(line);
    if (fields.empty()) continue;
    if (fields[0].front() == ';') {
      // A ';' line after a curve ends that motor (files may carry several).
      if (have_header && rows > 0) finish();
      continue;
    }
    // A line whose first field is not a number starts the next motor.
    const char c0 = fields[0].front();
    const bool numeric = (c0 >= '0' && c0 <= '9') || c0 == '.' || c0 == '+' || c0 == '-';
    if (have_header && rows > 0 && (!numeric || fields.size() >= 7)) finish();
    last_line = line_no;
    if (!have_header) {
      if (fields.size() < 7) {
        Fail(source, line_no,
             "header needs 7 fields (designation diameter_mm length_mm delays propellant_kg "
             "loaded_kg maker), found " +
                 std::to_string(fields.size()));
      }
      motor.source = std::string(source);
      motor.designation = std::string(fields[0]);
      motor.diameter_m = ParseNumber(fields[1], "diameter", source, line_no) * 1e-3;
      motor.length_m = ParseNumber(fields[2], "length", source, line_no) * 1e-3;
      motor.delays = std::string(fields[3]);
      motor.propellant_kg = ParseNumber(fields[4], "propellant mass", source, line_no);
      motor.loaded_kg = ParseNumber(fields[5], "loaded mass", source, line_no);
      motor.maker = std::string(fields[6]);
      if (!(motor.diameter_m > 0.0)) Fail(source, line_no, "diameter must be positive");
      if (!(motor.length_m > 0.0)) Fail(source, line_no, "length must be positive");
      if (!(motor.propellant_kg > 0.0)) Fail(source, line_no, "propellant mass must be positive");
      if (!(motor.loaded_kg > motor.propellant_kg)) {
        Fail(source, line_no, "loaded mass must exceed the propellant mass");
      }
      have_header = true;
      continue;
    }
    if (fields.size() != 2) {
      Fail(source, line_no,
           "expected 'time thrust', found " + std::to_string(fields.size()) + " fields");
    }
    const double t = ParseNumber(fields[0], "time", source, line_no);
    const double f = ParseNumber(fields[1], "thrust", source, line_no);
    if (t < 0.0) Fail(source, line_no, "time must not be negative");
    if (f < 0.0) Fail(source, line_no, "thrust must not be negative");
    if (motor.time_s.empty()) {
      if (t > 0.0) {
        motor.time_s.push_back(0.0);
        motor.thrust_n.push_back(0.0);
      }
    } else if (!(t > motor.time_s.back())) {
      Fail(source, line_no, "time must be strictly increasing");
    }
    motor.time_s.push_back(t);
    motor.thrust_n.push_back(f);
    ++rows;
  }
  finish();
  if (motors.empty()) Fail(source, line_no, "no header line (the file is empty or all comments)");
  return motors;
}

MotorData ParseRasp(std::string_view text, std::string_view source) {
  return ParseRaspAll(text, source).front();
}

}  // namespace tvc
