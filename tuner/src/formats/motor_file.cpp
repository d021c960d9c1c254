#include "tvc/tuner/formats/motor_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <pugixml.hpp>
#include <stdexcept>
#include <system_error>

#include "tvc/core/rasp.hpp"
#include "tvc/tuner/base/fs_util.hpp"

namespace tvc::tuner {
namespace {

bool IsFile(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

// FILE[:DESIGNATION]: the longest prefix that names an existing file (paths may hold ':').
std::pair<std::filesystem::path, std::string> SplitSpec(const std::filesystem::path& spec) {
  const std::string s = spec.string();
  if (IsFile(spec)) return {spec, ""};
  for (std::size_t colon = s.rfind(':'); colon != std::string::npos && colon > 0;
       colon = s.rfind(':', colon - 1)) {
    const std::filesystem::path file = s.substr(0, colon);
    if (IsFile(file)) return {file, s.substr(colon + 1)};
    if (colon == 0) break;
  }
  return {spec, ""};
}

// Line number (from 1) of byte `offset` in `text`.
int LineOf(const std::string& text, std::ptrdiff_t offset) {
  if (offset < 0) return 0;
  const auto end = text.begin() + std::min<std::ptrdiff_t>(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
}

bool IsRse(const std::filesystem::path& p) { return Lower(p.extension().string()) == ".rse"; }

// Every motor of the file; a RASP library's malformed motors are left out into `skipped`.
std::vector<MotorData> ParseAny(const std::filesystem::path& path, const std::string& bytes,
                                std::vector<RaspSkipped>* skipped) {
  if (bytes.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw std::runtime_error(path.string() +
                             ": empty motor file (expected a RASP .eng header and thrust points, "
                             "or a RockSim .rse engine list)");
  }
  if (IsRse(path)) return ParseRse(bytes, path.string());
  if (IsThrustCsv(path)) return {ParseThrustCsv(bytes, path.string())};
  return ParseRaspLibrary(bytes, path.string(), skipped);
}

}  // namespace

bool IsThrustCsv(const std::filesystem::path& path) {
  return Lower(path.extension().string()) == ".csv";
}

MotorData ParseThrustCsv(const std::string& text, const std::string& source) {
  MotorData m;
  m.source = source;
  m.designation = std::filesystem::path(source).stem().string();
  std::size_t pos = 0;
  int line_no = 0;
  bool first_content = true;
  const auto fail = [&](int line, const std::string& what) -> void {
    throw std::runtime_error(source + ":" + std::to_string(line) + ": " + what);
  };
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    std::vector<std::string> cells;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && line[i] == ' ') ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ') ++j;
      if (j > i) cells.push_back(line.substr(i, j - i));
      i = j;
    }
    if (cells.empty()) continue;
    double v[2] = {0.0, 0.0};
    bool numeric = cells.size() == 2;
    for (std::size_t i = 0; numeric && i < 2; ++i) {
      char* stop = nullptr;
      v[i] = std::strtod(cells[i].c_str(), &stop);
      numeric = stop != cells[i].c_str() && *stop == '\0' && std::isfinite(v[i]);
    }
    if (!numeric) {
      if (first_content) {
        first_content = false;
        continue;  // a header line of names ("time,thrust")
      }
      fail(line_no, "expected two numbers \"time_s,thrust_N\", got \"" + line + "\"");
    }
    first_content = false;
    const double t = v[0], f = v[1];
    if (t < 0.0) fail(line_no, "time must not be negative, got " + cells[0]);
    if (f < 0.0) fail(line_no, "thrust must not be negative, got " + cells[1]);
    if (!m.time_s.empty() && !(t > m.time_s.back())) {
      fail(line_no,
           "time " + cells[0] + " s must be above the previous row's (strictly increasing)");
    }
    if (m.time_s.empty() && t > 0.0) {
      m.time_s.push_back(0.0);
      m.thrust_n.push_back(0.0);
    }
    m.time_s.push_back(t);
    m.thrust_n.push_back(f);
  }
  if (m.time_s.size() < 2) fail(line_no, "the thrust curve needs at least 2 points");
  if (!(*std::max_element(m.thrust_n.begin(), m.thrust_n.end()) > 0.0)) {
    fail(line_no, "the thrust curve never rises above zero");
  }
  return m;
}

MotorData ThrustCsvMotor(MotorData m, const ThrustCsvFigures& f) {
  const auto fail = [&](const std::string& what) -> void {
    throw std::runtime_error(m.source + ": " + what);
  };
  if (!(f.propellant_mass_kg > 0.0)) fail("propellant mass must be > 0");
  if (!(f.dry_mass_kg >= 0.0) || !std::isfinite(f.dry_mass_kg)) fail("dry mass must be >= 0");
  if (!(f.length_m > 0.0) || !std::isfinite(f.length_m)) fail("length must be > 0");
  if (!(f.diameter_m > 0.0) || !std::isfinite(f.diameter_m)) fail("diameter must be > 0");
  m.propellant_kg = f.propellant_mass_kg;
  m.loaded_kg = f.propellant_mass_kg + f.dry_mass_kg;
  m.length_m = f.length_m;
  m.diameter_m = f.diameter_m;
  if (f.burn_time_s) {
    const double tb = *f.burn_time_s;
    if (!(tb > 0.0 && tb <= m.time_s.back())) {
      fail("burn time " + std::to_string(tb) + " s must lie in (0, the curve's last time " +
           std::to_string(m.time_s.back()) + " s]");
    }
    std::size_t k = 1;
    while (k < m.time_s.size() && m.time_s[k] < tb) ++k;  // first point at or after tb
    if (m.time_s[k] > tb) {
      const double w = (tb - m.time_s[k - 1]) / (m.time_s[k] - m.time_s[k - 1]);
      m.thrust_n[k] = m.thrust_n[k - 1] + w * (m.thrust_n[k] - m.thrust_n[k - 1]);
      m.time_s[k] = tb;
    }
    m.time_s.resize(k + 1);
    m.thrust_n.resize(k + 1);
    if (!(*std::max_element(m.thrust_n.begin(), m.thrust_n.end()) > 0.0)) {
      fail("the thrust curve cut at the burn time never rises above zero");
    }
  }
  return m;
}

std::vector<MotorData> ParseRse(const std::string& text, const std::string& source) {
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_buffer(text.data(), text.size());
  const auto fail = [&](std::ptrdiff_t offset, const std::string& what) -> void {
    throw std::runtime_error(source + ":" + std::to_string(LineOf(text, offset)) + ": " + what);
  };
  if (!ok) fail(ok.offset, std::string("not well-formed XML: ") + ok.description());
  const pugi::xml_node list = doc.child("engine-database").child("engine-list");
  if (!list) fail(0, "no <engine-database><engine-list> (not a RockSim .rse file)");
  std::vector<MotorData> motors;
  for (pugi::xml_node e = list.child("engine"); e; e = e.next_sibling("engine")) {
    const std::ptrdiff_t at = e.offset_debug();
    const auto number = [&](pugi::xml_node n, const char* name, bool required,
                            double fallback) -> double {
      const pugi::xml_attribute a = n.attribute(name);
      if (!a) {
        if (required)
          fail(n.offset_debug(), std::string("<") + n.name() + "> has no " + name + "=");
        return fallback;
      }
      char* end = nullptr;
      const double v = std::strtod(a.value(), &end);
      if (end == a.value() || *end != '\0' || !std::isfinite(v)) {
        fail(n.offset_debug(), std::string(name) + "=\"" + a.value() + "\" is not a number");
      }
      return v;
    };
    MotorData m;
    m.source = source;
    std::string code = e.attribute("code").value();
    if (code.empty()) fail(at, "<engine> has no code= (designation)");
    // "F15-4": the designation without its delay.
    if (const auto dash = code.find('-');
        dash != std::string::npos && dash + 1 < code.size() &&
        std::isdigit(static_cast<unsigned char>(code[dash + 1]))) {
      code.resize(dash);
    }
    m.designation = code;
    m.maker = e.attribute("mfg").value();
    m.delays = e.attribute("delays").value();
    m.diameter_m = number(e, "dia", true, 0.0) * 1e-3;
    m.length_m = number(e, "len", true, 0.0) * 1e-3;
    m.loaded_kg = number(e, "initWt", true, 0.0) * 1e-3;
    m.propellant_kg = number(e, "propWt", true, 0.0) * 1e-3;
    if (!(m.diameter_m > 0.0)) fail(at, "dia must be positive");
    if (!(m.length_m > 0.0)) fail(at, "len must be positive");
    if (!(m.propellant_kg > 0.0)) fail(at, "propWt must be positive");
    if (!(m.loaded_kg > m.propellant_kg)) fail(at, "initWt must exceed propWt");
    const bool calc_mass = std::string(e.attribute("auto-calc-mass").value()) == "1";
    const bool calc_cg = std::string(e.attribute("auto-calc-cg").value()) == "1";
    bool have_mass = !calc_mass, have_cg = !calc_cg;
    const pugi::xml_node data = e.child("data");
    if (!data) fail(at, m.designation + ": no <data> (thrust points)");
    int rows = 0;
    for (pugi::xml_node p = data.child("eng-data"); p; p = p.next_sibling("eng-data")) {
      const double t = number(p, "t", true, 0.0);
      const double f = number(p, "f", true, 0.0);
      const double mg = number(p, "m", false, NAN);
      const double cg = number(p, "cg", false, NAN);
      if (t < 0.0) fail(p.offset_debug(), "time must not be negative");
      if (f < 0.0) fail(p.offset_debug(), "thrust must not be negative");
      if (!m.time_s.empty() && !(t > m.time_s.back())) {
        fail(p.offset_debug(), "time must be strictly increasing");
      }
      if (m.time_s.empty() && t > 0.0) {
        m.time_s.push_back(0.0);
        m.thrust_n.push_back(0.0);
        m.mass_kg.push_back(mg * 1e-3);
        m.cg_m.push_back(cg * 1e-3);
      }
      m.time_s.push_back(t);
      m.thrust_n.push_back(f);
      m.mass_kg.push_back(mg * 1e-3);
      m.cg_m.push_back(cg * 1e-3);
      have_mass = have_mass && std::isfinite(mg);
      have_cg = have_cg && std::isfinite(cg);
      if (std::isfinite(cg) && (cg < 0.0 || cg * 1e-3 > m.length_m + 1e-9)) {
        fail(p.offset_debug(), "cg=\"" + std::to_string(cg) + "\" mm lies outside the motor");
      }
      ++rows;
    }
    if (rows < 2)
      fail(data.offset_debug(), m.designation + ": the thrust curve needs at least 2 points");
    if (!(*std::max_element(m.thrust_n.begin(), m.thrust_n.end()) > 0.0)) {
      fail(data.offset_debug(), "the thrust curve never rises above zero");
    }
    if (have_cg) {
      m.cg_from_nozzle_m = m.length_m - m.cg_m.front();
    } else {
      m.cg_m.clear();
    }
    if (!have_mass) m.mass_kg.clear();
    motors.push_back(std::move(m));
  }
  if (motors.empty()) fail(list.offset_debug(), "the engine list holds no <engine>");
  return motors;
}

std::string WithoutDelaySuffix(const std::string& d) {
  const auto dash = d.rfind('-');
  if (dash == std::string::npos || dash == 0 || dash + 1 >= d.size()) return d;
  const std::string tail = d.substr(dash + 1);
  const bool delay = Lower(tail) == "p" || std::all_of(tail.begin(), tail.end(), [](char c) {
                       return std::isdigit(static_cast<unsigned char>(c)) != 0;
                     });
  return delay ? d.substr(0, dash) : d;
}

std::vector<MotorData> LoadAllMotors(const std::filesystem::path& path,
                                     std::vector<RaspSkipped>* skipped) {
  std::vector<RaspSkipped> left_out;
  std::vector<MotorData> all =
      ParseAny(path, ReadFile(path, kMaxConfigBytes, "a motor file"), &left_out);
  if (skipped) *skipped = std::move(left_out);
  return all;
}

bool SameDesignation(const std::string& a, const std::string& b) {
  return Lower(a) == Lower(b) || Lower(WithoutDelaySuffix(a)) == Lower(WithoutDelaySuffix(b));
}

MotorData LoadMotorFile(const std::filesystem::path& spec, std::string& bytes) {
  const auto [path, wanted] = SplitSpec(spec);
  bytes = ReadFile(path, kMaxConfigBytes, "a motor file");
  std::vector<RaspSkipped> skipped;
  std::vector<MotorData> motors = ParseAny(path, bytes, &skipped);
  if (wanted.empty()) {
    if (!skipped.empty()) throw std::runtime_error(skipped.front().message);
    if (motors.size() == 1) return motors.front();
    std::string names;
    for (std::size_t i = 0; i < motors.size() && i < 5; ++i) names += " " + motors[i].designation;
    throw std::runtime_error(
        path.string() + ": holds " + std::to_string(motors.size()) + " motors; name one as " +
        path.string() + ":DESIGNATION (the first:" + names + (motors.size() > 5 ? " ...)" : ")"));
  }
  std::string maker, designation = wanted;
  if (const auto colon = wanted.find(':'); colon != std::string::npos) {
    maker = wanted.substr(0, colon);
    designation = wanted.substr(colon + 1);
  }
  const auto maker_ok = [&](const std::string& m) {
    return maker.empty() || Lower(m) == Lower(maker);
  };
  // The wanted motor malformed in the file: its own error, naming it and its line.
  for (const RaspSkipped& k : skipped)
    if (SameDesignation(k.designation, designation) && maker_ok(k.maker))
      throw std::runtime_error(k.message);
  std::vector<const MotorData*> found;
  for (const MotorData& m : motors) {
    if (Lower(m.designation) == Lower(designation) && maker_ok(m.maker)) found.push_back(&m);
  }
  // Else as OpenRocket names motors, without the delay suffix ("B6" finds "B6-0").
  if (found.empty())
    for (const MotorData& m : motors)
      if (SameDesignation(m.designation, designation) && maker_ok(m.maker)) found.push_back(&m);
  if (found.empty()) {
    throw std::runtime_error(path.string() + ": no motor " + wanted + " among its " +
                             std::to_string(motors.size()) + " motors");
  }
  if (found.size() > 1) {
    std::string makers;
    for (const MotorData* m : found) makers += " " + m->maker;
    throw std::runtime_error(path.string() + ": " + designation + " appears under " +
                             std::to_string(found.size()) + " makers (" + makers.substr(1) +
                             "); name one as " + path.string() + ":MAKER:" + designation);
  }
  MotorData out = *found.front();
  out.source = path.string() + ":" + out.maker + ":" + out.designation;
  bytes += "\n" + out.maker + ":" + out.designation;
  return out;
}

MotorData LoadMotorFile(const std::filesystem::path& spec) {
  std::string bytes;
  return LoadMotorFile(spec, bytes);
}

}  // namespace tvc::tuner
