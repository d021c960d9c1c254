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

// Repeated time points, read as OpenRocket reads them (its RASP loader's clean-up): two points at
// t = 0 keep the second; a point repeating the one before it exactly is dropped; the last two
// points at one time, one of them zero thrust, keep the other. Any other repeated or decreasing
// time is an error at the offending point's line.
void TidyRepeatedTimes(MotorData& m, std::vector<int>& lines, std::string_view source) {
  const auto drop = [&](size_t i) {
    m.time_s.erase(m.time_s.begin() + static_cast<std::ptrdiff_t>(i));
    m.thrust_n.erase(m.thrust_n.begin() + static_cast<std::ptrdiff_t>(i));
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
  };
  if (m.time_s.size() >= 2 && m.time_s[0] == 0.0 && m.time_s[1] == 0.0) drop(0);
  for (size_t i = 0; i + 1 < m.time_s.size();) {
    if (m.time_s[i] == m.time_s[i + 1] && m.thrust_n[i] == m.thrust_n[i + 1]) {
      drop(i + 1);
    } else {
      ++i;
    }
  }
  const size_t n = m.time_s.size();
  if (n >= 2 && m.time_s[n - 2] == m.time_s[n - 1]) {
    if (m.thrust_n[n - 2] == 0.0) {
      drop(n - 2);
    } else if (m.thrust_n[n - 1] == 0.0) {
      drop(n - 1);
    }
  }
  for (size_t i = 1; i < m.time_s.size(); ++i)
    if (!(m.time_s[i] > m.time_s[i - 1]))
      Fail(source, lines[i], m.designation + ": time must be strictly increasing");
}

// A motor left out of a library read, and why.
struct Skip {
  std::string message;
};

std::vector<MotorData> ParseRasp(std::string_view text, std::string_view source,
                                 std::vector<RaspSkipped>* skipped) {
  std::vector<MotorData> motors;
  MotorData motor;
  std::vector<int> point_lines;  // the line of each point of `motor`
  bool have_header = false;
  int line_no = 0;
  int last_line = 0;
  int rows = 0;
  bool skipping = false;  // a malformed motor's lines, up to the next ';' line or header
  const auto reset = [&]() {
    motor = MotorData{};
    point_lines.clear();
    have_header = false;
    rows = 0;
  };
  // Closes the motor being read: checks its curve and appends it.
  const auto finish = [&]() {
    if (!have_header) return;
    if (rows < 2) {
      Fail(source, last_line,
           motor.designation + ": the thrust curve needs at least 2 points, found " +
               std::to_string(rows));
    }
    TidyRepeatedTimes(motor, point_lines, source);
    double peak = 0.0;
    for (const double f : motor.thrust_n) peak = f > peak ? f : peak;
    if (!(peak > 0.0)) Fail(source, last_line, "the thrust curve never rises above zero");
    motors.push_back(std::move(motor));
    reset();
  };
  // In a library read, a malformed motor is left out (and named) and reading goes on.
  const auto guarded = [&](auto&& step) {
    try {
      step();
    } catch (const std::runtime_error& e) {
      if (skipped == nullptr) throw;
      skipped->push_back({motor.designation, motor.maker, e.what()});
      reset();
      skipping = true;
    }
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
      skipping = false;
      if (have_header && rows > 0) guarded(finish);
      continue;
    }
    // A line whose first field is not a number starts the next motor.
    const char c0 = fields[0].front();
    const bool numeric = (c0 >= '0' && c0 <= '9') || c0 == '.' || c0 == '+' || c0 == '-';
    if (skipping) {
      if (numeric && fields.size() < 7) continue;
      skipping = false;
    }
    if (have_header && rows > 0 && (!numeric || fields.size() >= 7)) guarded(finish);
    last_line = line_no;
    guarded([&]() {
      if (!have_header) {
        if (fields.size() < 7) {
          Fail(source, line_no,
               "header needs 7 fields (designation diameter_mm length_mm delays propellant_kg "
               "loaded_kg maker), found " +
                   std::to_string(fields.size()));
        }
        motor.source = std::string(source);
        motor.designation = std::string(fields[0]);
        motor.maker = std::string(fields[6]);
        motor.diameter_m = ParseNumber(fields[1], "diameter", source, line_no) * 1e-3;
        motor.length_m = ParseNumber(fields[2], "length", source, line_no) * 1e-3;
        motor.delays = std::string(fields[3]);
        motor.propellant_kg = ParseNumber(fields[4], "propellant mass", source, line_no);
        motor.loaded_kg = ParseNumber(fields[5], "loaded mass", source, line_no);
        if (!(motor.diameter_m > 0.0)) Fail(source, line_no, "diameter must be positive");
        if (!(motor.length_m > 0.0)) Fail(source, line_no, "length must be positive");
        if (!(motor.propellant_kg > 0.0)) Fail(source, line_no, "propellant mass must be positive");
        if (!(motor.loaded_kg > motor.propellant_kg)) {
          Fail(source, line_no, "loaded mass must exceed the propellant mass");
        }
        have_header = true;
        return;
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
          point_lines.push_back(line_no);
        }
      } else if (t < motor.time_s.back()) {
        Fail(source, line_no, motor.designation + ": time must be strictly increasing");
      }
      motor.time_s.push_back(t);
      motor.thrust_n.push_back(f);
      point_lines.push_back(line_no);
      ++rows;
    });
  }
  guarded(finish);
  if (motors.empty()) {
    if (skipped != nullptr && !skipped->empty()) Fail(source, line_no, "no motor could be read");
    Fail(source, line_no, "no header line (the file is empty or all comments)");
  }
  return motors;
}

}  // namespace

std::vector<MotorData> ParseRaspAll(std::string_view text, std::string_view source) {
  return ParseRasp(text, source, nullptr);
}

std::vector<MotorData> ParseRaspLibrary(std::string_view text, std::string_view source,
                                        std::vector<RaspSkipped>* skipped) {
  return ParseRasp(text, source, skipped);
}

MotorData ParseRasp(std::string_view text, std::string_view source) {
  return ParseRaspAll(text, source).front();
}

}  // namespace tvc
