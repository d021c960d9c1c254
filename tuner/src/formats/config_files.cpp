#include "tvc/tuner/formats/config_files.hpp"

#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/drag_estimate.hpp"
#include "tvc/core/fault_params.hpp"
#include "tvc/core/sensors.hpp"
#include "tvc/core/vehicle_variation.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner {

namespace {

std::string Num(double v) { return FormatDouble(v); }

// The keys each file may hold. Spread-valued scenario keys appear twice: "x" and "x_sigma".
const std::vector<std::string> kAirframeKeys = {
    "name",
    "body.diameter_m",
    "body.length_m",
    "mass.mass_kg",
    "mass.cg_m",
    "mass.inertia_transverse_kgm2",
    "mass.inertia_axial_kgm2",
    "nose.shape",
    "nose.length_m",
    "nose.shape_parameter",
    "transitions.position_m",
    "transitions.length_m",
    "transitions.aft_diameter_m",
    "fins.count",
    "fins.shape",
    "fins.root_chord_m",
    "fins.tip_chord_m",
    "fins.span_m",
    "fins.sweep_m",
    "fins.position_m",
    "fins.thickness_m",
    "fins.cross_section",
    "fins.points",
    "rail_buttons.count",
    "rail_buttons.position_m",
    "rail_buttons.separation_m",
    "rail_buttons.outer_diameter_m",
    "rail_buttons.inner_diameter_m",
    "rail_buttons.height_m",
    "rail_buttons.inner_height_m",
    "launch_lugs.count",
    "launch_lugs.position_m",
    "launch_lugs.length_m",
    "launch_lugs.outer_diameter_m",
    "launch_lugs.inner_diameter_m",
    "aero.cd",
    "aero.cd_mach",
    "aero.cd_mach_file",
    "aero.cd_scale",
    "aero.surface_roughness_m",
    "aero.reference_area_m2",
    "aero.cn_alpha_per_rad",
    "aero.cp_m",
    "aero.pitch_damping",
    "motor.file",
    "motor.position_m",
    "motor.cg_from_nozzle_m",
    "motor.casing_radius_m",
    "motor.exhaust_velocity_mps",
    "gimbal.pivot_m",
    "gimbal.max_angle_deg",
    "gimbal.rate_limit_dps",
    "gimbal.time_constant_s",
    "gimbal.deadband_deg",
    "gimbal.resolution_deg",
    "gimbal.update_hz",
    "rail.length_m",
    "recovery.drogue_cds_m2",
    "recovery.main_cds_m2",
    "recovery.main_altitude_m",
    "recovery.inflation_time_s",
    "site.elevation_m",
    "site.gravity_inverse_square",
    "tuning.kp",
    "tuning.ki",
    "tuning.kd",
    "tuning.cutoff_hz",
    "tuning.min_gain_margin_db",
    "tuning.min_phase_margin_deg",
    "tuning.min_delay_margin_ticks",
};

const std::vector<std::string> kScenarioSpreads = {
    "wind.speed_mps",
    "wind.direction_deg",
    "wind.turbulence_scale",
    "thrust.misalignment_deg",
    "thrust.offset_m",
    "thrust.scale",
    "thrust.ignition_delay_s",
    "gimbal.zero_offset_deg",
    "imu.mounting_error_deg",
    "rail.tilt_deg",
    "rail.tilt_direction_deg",
    "airframe.mass",
    "airframe.inertia",
    "airframe.cd",
    "airframe.cg_m",
    // Hardware uncertainty: thrust-curve shape, servos and linkage, IMU timing, vibration.
    "thrust.burn_time",
    "thrust.shape_warp",
    "gimbal.rate_limit",
    "gimbal.time_constant",
    "gimbal.deadband_deg",
    "gimbal.backlash_deg",
    "gimbal.update_hz",
    "gimbal.linkage_gain",
    "gimbal.pivot_m",
    "imu.latency_s",
    "vibration.scale",
    "vibration.frequency_hz",
};

std::vector<std::string> MakeScenarioKeys() {
  std::vector<std::string> keys = {
      "name",
      "nominal",
      "wind.reference_height_m",
      "wind.shear_exponent",
      "wind.turbulence",
      "sensors.imu_noise",
      "sensors.imu_bias",
      "sensors.imu_quantisation",
      "sensors.imu_latency",
      "sensors.fusion_tilt_gain",
      "sensors.baro_noise",
      "sensors.baro_noise_m",
      "sensors.baro_rate_hz",
      "sensors.baro_port_cp",
      "imu.latency_jitter_s",
      "flight_computer.loop_jitter_s",
      "vibration.accel_tone_mps2",
      "vibration.accel_broadband_mps2",
      "vibration.gyro_tone_dps",
      "vibration.gyro_broadband_dps",
      "tuning.kp",
      "tuning.ki",
      "tuning.kd",
      "tuning.cutoff_hz",
  };
  for (const auto& s : kScenarioSpreads) {
    keys.push_back(s);
    keys.push_back(s + "_sigma");
  }
  for (const char* k :
       {"faults.onset_s", "faults.duration_s", "faults.baro_spike_m", "faults.baro_spike_fraction",
        "faults.i2c_fail_fraction", "faults.servo_slow_dps", "faults.loop_overrun_fraction"})
    keys.push_back(k);
  for (int k = 0; k < kFaultKindCount; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    if (!FaultSupported(kind)) continue;
    const std::string name = std::string("faults.") + FaultName(kind);
    keys.push_back(name);
    if (kind == FaultKind::kFcReset) continue;  // drawn over the flight, down reset_down_s
    keys.push_back(name + "_onset_s");
    keys.push_back(name + "_duration_s");
  }
  return keys;
}

const std::vector<std::string> kScenarioKeys = MakeScenarioKeys();

// Keys whose value is text: a --set value that is not a TOML string is taken verbatim.
const std::set<std::string> kStringKeys = {"name",       "nose.shape",         "motor.file",
                                           "fins.shape", "fins.cross_section", "aero.cd_mach_file"};

// Sections that may also be arrays of tables ([[fins]] for several fin sets); their entries are
// named "fins[1]", "fins[2]", ... in messages.
const std::set<std::string> kArraySections = {"fins", "transitions", "rail_buttons", "launch_lugs"};

bool Contains(const std::vector<std::string>& v, std::string_view k) {
  return std::find(v.begin(), v.end(), k) != v.end();
}

std::string TypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    default:
      return "nothing";
  }
}

std::string ParseErrorText(const toml::parse_error& e) {
  std::ostringstream os;
  os << e.description();
  return os.str();
}

// Parses the value text of a --set as TOML; a bare word that is not TOML is a string.
toml::table ParseSetValue(const std::string& key, const std::string& text) {
  const std::string doc = "v = " + text + "\n";
  try {
    toml::table t = toml::parse(doc);
    if (kStringKeys.count(key) && !t["v"].is_string()) {
      toml::table s;
      s.insert("v", text);
      return s;
    }
    return t;
  } catch (const toml::parse_error& e) {
    if (kStringKeys.count(key) ||
        (text.find_first_of("\"'[]{}=") == std::string::npos && !text.empty())) {
      toml::table s;
      s.insert("v", text);
      return s;
    }
    throw std::runtime_error("'" + text + "' is not a TOML value (" + ParseErrorText(e) + ")");
  }
}

// Reads and checks values of one parsed file, naming file, line and key in every message.
class Reader {
 public:
  // `option` is the command-line option the overrides came from (--set, --scenario-set).
  Reader(toml::table& root, std::string file, const std::vector<std::string>& known,
         std::string option = "--set")
      : root_(root), file_(std::move(file)), known_(known), option_(std::move(option)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    std::string where = file_;
    if (auto it = set_origin_.find(key); it != set_origin_.end()) {
      where += ": " + option_ + " " + it->second + ": ";
    } else if (const toml::node* n = Find(key); n != nullptr && n->source().begin.line > 0) {
      where += ":" + std::to_string(n->source().begin.line) + ": ";
    } else {
      where += ": ";
    }
    throw std::runtime_error(where + key + ": " + what);
  }

  // "section.key", or "section[i].key" for the i-th (from 1) table of an array of tables.
  const toml::node* Find(const std::string& key) const {
    const auto dot = key.rfind('.');
    if (dot == std::string::npos) return root_.get(key);
    std::string name = key.substr(0, dot);
    std::size_t index = 0;
    if (const auto br = name.find('['); br != std::string::npos && name.back() == ']') {
      index = std::stoul(name.substr(br + 1, name.size() - br - 2));
      name = name.substr(0, br);
    }
    const toml::node* section = root_.get(name);
    if (section == nullptr) return nullptr;
    if (index > 0) {
      const auto* arr = section->as_array();
      if (arr == nullptr || index > arr->size()) return nullptr;
      section = arr->get(index - 1);
    }
    if (!section->is_table()) return nullptr;
    return section->as_table()->get(key.substr(dot + 1));
  }

  // The key prefixes of a section that may repeat: {} when absent, {"fins"} for a table,
  // {"fins[1]", "fins[2]", ...} for an array of tables.
  std::vector<std::string> Entries(const std::string& section) const {
    const toml::node* n = root_.get(section);
    if (n == nullptr) return {};
    if (n->is_table()) return {section};
    std::vector<std::string> out;
    if (const auto* arr = n->as_array()) {
      for (std::size_t i = 1; i <= arr->size(); ++i) {
        out.push_back(section + "[" + std::to_string(i) + "]");
      }
    }
    return out;
  }

  const std::string& file() const { return file_; }

  bool Has(const std::string& key) const { return Find(key) != nullptr; }

  void ApplySet(const std::string& set) {
    const auto [key, text] = SplitSetOption(set, option_);
    if (!Contains(known_, key)) {
      throw std::runtime_error(file_ + ": " + option_ + " " + set + ": unknown key " + key);
    }
    toml::table parsed;
    try {
      parsed = ParseSetValue(key, text);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(file_ + ": " + option_ + " " + set + ": " + key + ": " + e.what());
    }
    toml::node* value = parsed.get("v");
    toml::table* target = &root_;
    std::string leaf = key;
    if (const auto dot = key.rfind('.'); dot != std::string::npos) {
      const std::string section = key.substr(0, dot);
      leaf = key.substr(dot + 1);
      if (toml::node* s = root_.get(section); s != nullptr && !s->is_table()) {
        throw std::runtime_error(file_ + ": " + option_ + " " + set + ": " + section +
                                 " is not a table in the file");
      }
      if (!root_.contains(section)) root_.insert(section, toml::table{});
      target = root_.get(section)->as_table();
    }
    // A spread set one way replaces the other form, so --set wins over the file.
    if (leaf.size() > 6 && leaf.ends_with("_sigma")) {
      target->erase(leaf.substr(0, leaf.size() - 6));
    } else {
      target->erase(leaf + "_sigma");
    }
    target->insert_or_assign(leaf, std::move(*value));
    set_origin_[key] = set;
  }

  // Every key of the file must be known: typo protection.
  void RejectUnknown() const {
    std::set<std::string> sections;
    for (const auto& k : known_) {
      if (const auto dot = k.rfind('.'); dot != std::string::npos)
        sections.insert(k.substr(0, dot));
    }
    for (const auto& [k, node] : root_) {
      const std::string key(k.str());
      if (node.is_table() && sections.count(key)) {
        for (const auto& [k2, node2] : *node.as_table()) {
          const std::string dotted = key + "." + std::string(k2.str());
          if (!Contains(known_, dotted)) Fail(dotted, "unknown key " + dotted);
        }
      } else if (node.is_array() && kArraySections.count(key) && sections.count(key)) {
        const auto& arr = *node.as_array();
        for (std::size_t i = 0; i < arr.size(); ++i) {
          const std::string entry = key + "[" + std::to_string(i + 1) + "]";
          const auto* t = arr.get(i)->as_table();
          if (t == nullptr) {
            throw std::runtime_error(file_ + ": " + entry + ": expected a table ([[" + key +
                                     "]]), got " + TypeName(*arr.get(i)));
          }
          for (const auto& [k2, node2] : *t) {
            const std::string dotted = key + "." + std::string(k2.str());
            if (!Contains(known_, dotted)) {
              Fail(entry + "." + std::string(k2.str()), "unknown key " + dotted);
            }
          }
        }
      } else if (sections.count(key)) {
        Fail(key, "expected a table [" + key + "], got " + TypeName(node));
      } else if (!Contains(known_, key)) {
        Fail(key, node.is_table() ? "unknown table [" + key + "]" : "unknown key " + key);
      }
    }
  }

  std::optional<double> OptNumber(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    double v = 0.0;
    if (const auto* i = n->as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = n->as_floating_point()) {
      v = f->get();
    } else {
      Fail(key, "expected a number, got " + TypeName(*n));
    }
    if (!std::isfinite(v)) Fail(key, "must be finite, got " + Num(v));
    return v;
  }

  double Number(const std::string& key) const {
    if (auto v = OptNumber(key)) return *v;
    Fail(key, "missing required key");
  }

  double NumberOr(const std::string& key, double fallback) const {
    return OptNumber(key).value_or(fallback);
  }

  std::optional<std::int64_t> OptInteger(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    if (const auto* i = n->as_integer()) return i->get();
    Fail(key, "expected an integer, got " + TypeName(*n));
  }

  std::optional<bool> OptBool(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    if (const auto* b = n->as_boolean()) return b->get();
    Fail(key, "expected true or false, got " + TypeName(*n));
  }

  std::optional<std::string> OptString(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    if (const auto* s = n->as_string()) return s->get();
    Fail(key, "expected a string, got " + TypeName(*n));
  }

  // A two-element numeric array.
  std::optional<std::array<double, 2>> OptPair(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    const auto* a = n->as_array();
    if (a == nullptr || a->size() != 2) {
      Fail(key, "expected a two-element array [lo, hi], got " +
                    (a ? "an array of " + std::to_string(a->size()) : TypeName(*n)));
    }
    return PairOf(key, *a, "", "in [lo, hi]");
  }

  // The two finite numbers of a two-element array; `at` and `what` word the messages.
  std::array<double, 2> PairOf(const std::string& key, const toml::array& a, const std::string& at,
                               const std::string& what) const {
    std::array<double, 2> out{};
    for (std::size_t i = 0; i < 2; ++i) {
      const toml::node& e = *a.get(i);
      if (const auto* iv = e.as_integer()) {
        out[i] = static_cast<double>(iv->get());
      } else if (const auto* fv = e.as_floating_point()) {
        out[i] = fv->get();
      } else {
        Fail(key, at + "expected numbers " + what + ", got " + TypeName(e));
      }
      if (!std::isfinite(out[i])) Fail(key, at + "must be finite, got " + Num(out[i]));
    }
    return out;
  }

  // A table of (x, y) points, [[x0, y0], [x1, y1], ...]: at least two, finite numbers.
  std::vector<std::array<double, 2>> PointTable(const std::string& key,
                                                const std::string& what) const {
    std::vector<std::array<double, 2>> out;
    const toml::node* n = Find(key);
    if (n == nullptr) return out;
    const auto* a = n->as_array();
    if (a == nullptr) Fail(key, "expected an array of " + what + " pairs, got " + TypeName(*n));
    if (a->size() < 2) {
      Fail(key, "expected at least two " + what + " points, got " + std::to_string(a->size()));
    }
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto* p = a->get(i)->as_array();
      const std::string at = "point " + std::to_string(i + 1) + ": ";
      if (p == nullptr || p->size() != 2) Fail(key, at + "expected a pair [" + what + "]");
      out.push_back(PairOf(key, *p, at, "[" + what + "]"));
    }
    return out;
  }

  // Tuning bounds: 0 < lo < hi (they are searched in log space).
  std::array<double, 2> Bounds(const std::string& key, std::array<double, 2> fallback) const {
    const auto b = OptPair(key);
    if (!b) return fallback;
    if ((*b)[0] <= 0.0)
      Fail(key, "lower bound must be > 0 (searched in log space), got " + Num((*b)[0]));
    if ((*b)[0] >= (*b)[1]) {
      Fail(key, "bounds out of order: lo " + Num((*b)[0]) + " must be < hi " + Num((*b)[1]));
    }
    return *b;
  }

  // A filter cutoff range below the Nyquist frequency of the flight computer's loop.
  void BelowNyquist(const std::string& key, const std::array<double, 2>& b) const {
    const double nyquist = static_cast<double>(fw::DefaultConfig().control_rate_hz) / 2.0;
    if (!(b[1] < nyquist)) {
      Fail(key, "upper bound " + Num(b[1]) + " Hz must be below the Nyquist frequency " +
                    Num(nyquist) + " Hz (half the flight computer's control rate)");
    }
  }

  Spread ReadSpread(const std::string& key) const {
    const std::string sigma_key = key + "_sigma";
    const bool has_base = Has(key);
    const bool has_sigma = Has(sigma_key);
    if (has_base && has_sigma) Fail(key, "give either " + key + " or " + sigma_key + ", not both");
    if (has_sigma) {
      const double s = Number(sigma_key);
      if (s < 0.0) Fail(sigma_key, "a standard deviation must be >= 0, got " + Num(s));
      return Spread::Normal(s);
    }
    if (!has_base) return Spread{};
    const toml::node* n = Find(key);
    if (n->is_array()) {
      const auto p = *OptPair(key);
      if (p[0] > p[1]) Fail(key, "range out of order: " + Num(p[0]) + " > " + Num(p[1]));
      return Spread::Uniform(p[0], p[1]);
    }
    if (!n->is_number()) {
      Fail(key, "expected [lo, hi], a number, or " + sigma_key + " = sigma; got " + TypeName(*n));
    }
    return Spread::Fixed(*OptNumber(key));
  }

  // Range checks on a spread's possible values.
  void SpreadWithin(const std::string& key, const Spread& s, double lo, double hi,
                    const std::string& why) const {
    if (s.kind == Spread::Kind::kNormal) {
      const double max_sigma = (hi - lo) / 2.0;
      if (s.sigma > max_sigma) {
        Fail(key + "_sigma",
             "must be <= " + Num(max_sigma) + " (" + why + "), got " + Num(s.sigma));
      }
    } else if (s.kind == Spread::Kind::kUniform) {
      if (s.lo < lo || s.hi > hi) {
        Fail(key, "values must lie in [" + Num(lo) + ", " + Num(hi) + "] (" + why + "), got [" +
                      Num(s.lo) + ", " + Num(s.hi) + "]");
      }
    }
  }

  // An optional number in [lo, hi]; absent: `fallback`.
  double NumberWithin(const std::string& key, double fallback, double lo, double hi,
                      const std::string& why) const {
    const double v = NumberOr(key, fallback);
    if (v < lo || v > hi) {
      Fail(key, "must lie in [" + Num(lo) + ", " + Num(hi) + "] (" + why + "), got " + Num(v));
    }
    return v;
  }

  void Positive(const std::string& key, double v) const {
    if (!(v > 0.0)) Fail(key, "must be > 0, got " + Num(v));
  }
  void NonNegative(const std::string& key, double v) const {
    if (!(v >= 0.0)) Fail(key, "must be >= 0, got " + Num(v));
  }

 private:
  toml::table& root_;
  std::string file_;
  const std::vector<std::string>& known_;
  std::string option_;
  std::map<std::string, std::string> set_origin_;
};

toml::table ParseFile(const std::filesystem::path& path, const std::string& text) {
  try {
    return toml::parse(text, path.string());
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw std::runtime_error(path.string() + ":" + std::to_string(src.begin.line) + ":" +
                             std::to_string(src.begin.column) +
                             ": TOML parse error: " + ParseErrorText(e));
  }
}

std::uint64_t HashWithSets(const std::string& text, const std::vector<std::string>& sets) {
  std::uint64_t h = Fnv1a64(text);
  for (const auto& s : sets) {
    h = Fnv1a64Update(h, std::string_view("\n--set ", 7));
    h = Fnv1a64Update(h, s);
  }
  return h;
}

// [faults] (fault_params.hpp): per kind a probability and its onset and duration ranges, with
// table-wide default ranges, and the size of each kind's effect.
void ReadFaults(const Reader& r, FaultScenario& f) {
  auto range = [&](const std::string& key, std::array<double, 2> fallback, double min,
                   const std::string& what) {
    const auto p = r.OptPair(key);
    if (!p) return fallback;
    if ((*p)[0] > (*p)[1])
      r.Fail(key, "range out of order: " + Num((*p)[0]) + " > " + Num((*p)[1]));
    if ((*p)[0] < min) r.Fail(key, what + " must be >= " + Num(min) + ", got " + Num((*p)[0]));
    return *p;
  };
  auto fraction = [&](const std::string& key, double fallback) {
    const double v = r.NumberOr(key, fallback);
    if (v < 0.0 || v > 1.0) r.Fail(key, "a probability must lie in [0, 1], got " + Num(v));
    return v;
  };
  // Onsets may be negative (on the pad, before the igniter command); 10 min is past any flight.
  const auto onset = range("faults.onset_s", FaultSpec{}.onset_s, -600.0, "an onset");
  const auto duration = range("faults.duration_s", FaultSpec{}.duration_s, 0.0, "a duration");
  for (int k = 0; k < kFaultKindCount; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    FaultSpec& spec = f.kinds[static_cast<size_t>(k)];
    spec.onset_s = onset;
    spec.duration_s = duration;
    if (!FaultSupported(kind)) continue;
    const std::string name = std::string("faults.") + FaultName(kind);
    spec.probability = fraction(name, 0.0);
    if (kind == FaultKind::kFcReset) continue;  // its tick is drawn over the flight
    spec.onset_s = range(name + "_onset_s", onset, -600.0, "an onset");
    // A rebooting BNO055 is out for its power-on time (650 ms) and its set-up, whatever the
    // table-wide durations say.
    const std::array<double, 2> kind_duration =
        kind == FaultKind::kImuReset ? std::array<double, 2>{0.65, 1.0} : duration;
    spec.duration_s = range(name + "_duration_s", kind_duration, 0.0, "a duration");
  }
  f.baro_spike_m = r.NumberOr("faults.baro_spike_m", f.baro_spike_m);
  r.Positive("faults.baro_spike_m", f.baro_spike_m);
  f.baro_spike_fraction = fraction("faults.baro_spike_fraction", f.baro_spike_fraction);
  f.i2c_fail_fraction = fraction("faults.i2c_fail_fraction", f.i2c_fail_fraction);
  f.servo_slow_dps = r.NumberOr("faults.servo_slow_dps", f.servo_slow_dps);
  r.Positive("faults.servo_slow_dps", f.servo_slow_dps);
  f.loop_overrun_fraction = fraction("faults.loop_overrun_fraction", f.loop_overrun_fraction);
}

NoseShape ParseNoseShape(const Reader& r, const std::string& text) {
  if (text == "ogive") return NoseShape::kOgive;
  if (text == "conical") return NoseShape::kConical;
  if (text == "parabolic") return NoseShape::kParabolic;
  if (text == "von_karman") return NoseShape::kVonKarman;
  if (text == "ellipsoid") return NoseShape::kEllipsoid;
  if (text == "power") return NoseShape::kPower;
  if (text == "parabolic_series") return NoseShape::kParabolicSeries;
  if (text == "haack") return NoseShape::kHaack;
  r.Fail("nose.shape", "unknown shape \"" + text +
                           "\" (ogive, conical, parabolic, von_karman, ellipsoid, power, "
                           "parabolic_series, haack)");
}

// A C_d(Mach) table as CSV: "Mach,C_d" per line (comma, semicolon, tab or space separated), an
// optional header line of names first, '#' comments and blank lines skipped.
std::vector<std::array<double, 2>> ReadDragCurveCsv(const std::filesystem::path& path) {
  const std::string text = ReadFile(path);
  std::vector<std::array<double, 2>> out;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    for (char& c : line) {
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    }
    std::istringstream fields(line);
    std::vector<std::string> cells;
    for (std::string f; fields >> f;) cells.push_back(f);
    if (cells.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(line_no) + ": ";
    std::array<double, 2> v{};
    bool numeric = cells.size() == 2;
    for (std::size_t i = 0; numeric && i < 2; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(cells[i].c_str(), &end);
      numeric = end != cells[i].c_str() && *end == '\0' && std::isfinite(v[i]);
    }
    if (!numeric) {
      if (first) {
        first = false;
        continue;  // a header line
      }
      throw std::runtime_error(where + "expected two numbers \"Mach,C_d\", got \"" + line + "\"");
    }
    first = false;
    out.push_back(v);
  }
  if (out.size() < 2) {
    throw std::runtime_error(path.string() +
                             ": a drag curve needs at least two Mach,C_d rows, got " +
                             std::to_string(out.size()));
  }
  return out;
}

}  // namespace

std::pair<std::string, std::string> SplitSetOption(const std::string& set,
                                                   std::string_view option) {
  const std::string opt(option);
  const auto eq = set.find('=');
  if (eq == std::string::npos) {
    throw std::runtime_error(opt + " " + set + ": expected section.key=value");
  }
  std::string key(Trim(std::string_view(set).substr(0, eq)));
  std::string value(Trim(std::string_view(set).substr(eq + 1)));
  if (key.empty()) throw std::runtime_error(opt + " " + set + ": empty key");
  return {key, value};
}

const std::vector<std::string>& AirframeKeys() { return kAirframeKeys; }
const std::vector<std::string>& ScenarioKeys() { return kScenarioKeys; }

Airframe LoadAirframe(const std::filesystem::path& path, const std::vector<std::string>& sets,
                      const std::optional<std::filesystem::path>& motor_override) {
  const std::string text = ReadFile(path, kMaxConfigBytes, "an airframe file");
  const std::string file = path.string();
  toml::table root = ParseFile(path, text);
  Reader r(root, file, kAirframeKeys);
  for (const auto& s : sets) r.ApplySet(s);
  r.RejectUnknown();

  Airframe a;
  a.source = file;
  a.name = r.OptString("name").value_or(path.stem().string());

  a.body.diameter_m = r.Number("body.diameter_m");
  a.body.length_m = r.Number("body.length_m");
  r.Positive("body.diameter_m", a.body.diameter_m);
  r.Positive("body.length_m", a.body.length_m);
  const double length = a.body.length_m;
  const double radius = a.body.diameter_m / 2.0;
  const auto within_body = [&](const std::string& key, double station) {
    if (!(station > 0.0 && station < length)) {
      r.Fail(key, "station " + Num(station) + " m lies outside the body (0, " + Num(length) +
                      ") m from the nose tip");
    }
  };

  a.mass.mass_kg = r.Number("mass.mass_kg");
  a.mass.cg_m = r.Number("mass.cg_m");
  a.mass.inertia_transverse_kgm2 = r.Number("mass.inertia_transverse_kgm2");
  a.mass.inertia_axial_kgm2 = r.Number("mass.inertia_axial_kgm2");
  r.Positive("mass.mass_kg", a.mass.mass_kg);
  within_body("mass.cg_m", a.mass.cg_m);
  r.Positive("mass.inertia_transverse_kgm2", a.mass.inertia_transverse_kgm2);
  r.Positive("mass.inertia_axial_kgm2", a.mass.inertia_axial_kgm2);
  // Triangle inequality of a rigid body's principal moments: I_axial <= I_x + I_y = 2 I_t.
  if (a.mass.inertia_axial_kgm2 > 2.0 * a.mass.inertia_transverse_kgm2) {
    r.Fail("mass.inertia_axial_kgm2",
           "no rigid body has an axial moment above twice the transverse one (" +
               Num(a.mass.inertia_axial_kgm2) + " > 2 * " + Num(a.mass.inertia_transverse_kgm2) +
               ")");
  }

  if (auto shape = r.OptString("nose.shape")) a.nose.shape = ParseNoseShape(r, *shape);
  a.nose.length_m = r.Number("nose.length_m");
  r.Positive("nose.length_m", a.nose.length_m);
  if (a.nose.length_m >= length) {
    r.Fail("nose.length_m", "nose (" + Num(a.nose.length_m) + " m) is not shorter than the body (" +
                                Num(length) + " m)");
  }
  a.nose.shape_parameter = r.NumberOr("nose.shape_parameter", DefaultShapeParameter(a.nose.shape));
  if (a.nose.shape_parameter < 0.0 || a.nose.shape_parameter > 1.0) {
    r.Fail("nose.shape_parameter", "must lie in [0, 1], got " + Num(a.nose.shape_parameter));
  }

  // Transitions (body-diameter changes, boat tails), in station order.
  double profile_end = a.nose.length_m;
  for (const std::string& t : r.Entries("transitions")) {
    TransitionParams tr;
    tr.position_m = r.Number(t + ".position_m");
    tr.length_m = r.Number(t + ".length_m");
    tr.aft_diameter_m = r.Number(t + ".aft_diameter_m");
    r.NonNegative(t + ".length_m", tr.length_m);
    r.Positive(t + ".aft_diameter_m", tr.aft_diameter_m);
    if (tr.position_m < profile_end - 1e-9) {
      r.Fail(t + ".position_m", "station " + Num(tr.position_m) +
                                    " m lies inside the nose or the previous transition (which end "
                                    "at " +
                                    Num(profile_end) + " m)");
    }
    if (tr.position_m + tr.length_m > length + 1e-9) {
      r.Fail(t + ".length_m", "the transition (" + Num(tr.position_m) + " + " + Num(tr.length_m) +
                                  " m) runs past the aft end (" + Num(length) + " m)");
    }
    profile_end = tr.position_m + tr.length_m;
    a.transitions.push_back(tr);
  }

  // Fin sets: [fins] for one, [[fins]] for several.
  const std::vector<std::string> fin_entries = r.Entries("fins");
  if (fin_entries.empty()) r.Fail("fins.count", "missing required key");
  a.fin_sets.clear();
  for (const std::string& f : fin_entries) {
    FinParams fins;
    const auto count = r.OptInteger(f + ".count");
    if (!count) r.Fail(f + ".count", "missing required key");
    if (*count != 0 && (*count < 3 || *count > 8)) {
      r.Fail(f + ".count", "must be 0 (finless) or 3 to 8, got " + std::to_string(*count));
    }
    fins.count = static_cast<int>(*count);
    if (auto shape = r.OptString(f + ".shape")) {
      if (*shape == "trapezoidal") {
        fins.shape = FinShape::kTrapezoidal;
      } else if (*shape == "elliptical") {
        fins.shape = FinShape::kElliptical;
      } else if (*shape == "freeform") {
        fins.shape = FinShape::kFreeform;
      } else {
        r.Fail(f + ".shape",
               "unknown fin shape \"" + *shape + "\" (trapezoidal, elliptical, freeform)");
      }
    }
    if (auto cs = r.OptString(f + ".cross_section")) {
      if (*cs == "square") {
        fins.cross_section = FinCrossSection::kSquare;
      } else if (*cs == "rounded") {
        fins.cross_section = FinCrossSection::kRounded;
      } else if (*cs == "airfoil") {
        fins.cross_section = FinCrossSection::kAirfoil;
      } else {
        r.Fail(f + ".cross_section",
               "unknown cross-section \"" + *cs + "\" (square, rounded, airfoil)");
      }
    }
    fins.thickness_m = r.NumberOr(f + ".thickness_m", fins.thickness_m);
    r.Positive(f + ".thickness_m", fins.thickness_m);
    const bool needed = fins.count > 0;
    // A finless set may keep its (unused) geometry in the file; it is read for type checks.
    const auto get = [&](const std::string& key, double fallback) {
      return needed ? r.Number(key) : r.NumberOr(key, fallback);
    };
    fins.position_m = get(f + ".position_m", fins.position_m);
    if (fins.shape == FinShape::kFreeform) {
      fins.points = r.PointTable(f + ".points", "x, y");
      if (needed && fins.points.empty()) r.Fail(f + ".points", "missing required key");
      fins.span_m = 0.0;
      for (const auto& q : fins.points) fins.span_m = std::max(fins.span_m, q[1]);
      fins.root_chord_m = fins.points.empty() ? 0.0 : fins.points.back()[0];
    } else {
      fins.root_chord_m = get(f + ".root_chord_m", fins.root_chord_m);
      fins.span_m = get(f + ".span_m", fins.span_m);
      if (fins.shape == FinShape::kTrapezoidal) {
        fins.tip_chord_m = get(f + ".tip_chord_m", fins.tip_chord_m);
        fins.sweep_m = get(f + ".sweep_m", fins.sweep_m);
      }
      if (needed) {
        r.Positive(f + ".root_chord_m", fins.root_chord_m);
        r.Positive(f + ".span_m", fins.span_m);
        if (fins.shape == FinShape::kTrapezoidal)
          r.NonNegative(f + ".tip_chord_m", fins.tip_chord_m);
      }
    }
    if (needed) {
      within_body(f + ".position_m", fins.position_m);
      try {
        (void)Planform(fins);
      } catch (const std::runtime_error& e) {
        r.Fail(f + (fins.shape == FinShape::kFreeform ? ".points" : ".span_m"), e.what());
      }
      const double root_end = fins.position_m + fins.root_chord_m;
      if (root_end > length + 1e-9) {
        r.Fail(f + ".position_m", "the fin root (" + Num(fins.position_m) + " + " +
                                      Num(fins.root_chord_m) + " m) runs past the aft end (" +
                                      Num(length) + " m)");
      }
    }
    a.fin_sets.push_back(fins);
  }

  // Rail buttons and launch lugs (drag only).
  for (const std::string& b : r.Entries("rail_buttons")) {
    ProtuberanceParams q;
    q.kind = ProtuberanceParams::Kind::kRailButton;
    const auto count = r.OptInteger(b + ".count").value_or(2);
    if (count < 1 || count > 16)
      r.Fail(b + ".count", "must lie in 1 to 16, got " + std::to_string(count));
    q.count = static_cast<int>(count);
    q.position_m = r.Number(b + ".position_m");
    within_body(b + ".position_m", q.position_m);
    q.separation_m = r.NumberOr(b + ".separation_m", 0.0);
    r.NonNegative(b + ".separation_m", q.separation_m);
    if (q.position_m + (q.count - 1) * q.separation_m > length) {
      r.Fail(b + ".separation_m", "the last button lies past the aft end");
    }
    q.outer_diameter_m = r.Number(b + ".outer_diameter_m");
    r.Positive(b + ".outer_diameter_m", q.outer_diameter_m);
    q.inner_diameter_m = r.NumberOr(b + ".inner_diameter_m", q.outer_diameter_m);
    r.Positive(b + ".inner_diameter_m", q.inner_diameter_m);
    if (q.inner_diameter_m > q.outer_diameter_m) {
      r.Fail(b + ".inner_diameter_m", "the waist is wider than the flange");
    }
    q.height_m = r.Number(b + ".height_m");
    r.Positive(b + ".height_m", q.height_m);
    q.inner_height_m = r.NumberOr(b + ".inner_height_m", 0.0);
    if (q.inner_height_m < 0.0 || q.inner_height_m > q.height_m) {
      r.Fail(b + ".inner_height_m", "must lie in [0, height_m], got " + Num(q.inner_height_m));
    }
    a.protuberances.push_back(q);
  }
  for (const std::string& l : r.Entries("launch_lugs")) {
    ProtuberanceParams q;
    q.kind = ProtuberanceParams::Kind::kLaunchLug;
    const auto count = r.OptInteger(l + ".count").value_or(1);
    if (count < 1 || count > 16)
      r.Fail(l + ".count", "must lie in 1 to 16, got " + std::to_string(count));
    q.count = static_cast<int>(count);
    q.position_m = r.Number(l + ".position_m");
    within_body(l + ".position_m", q.position_m);
    q.length_m = r.Number(l + ".length_m");
    r.Positive(l + ".length_m", q.length_m);
    q.outer_diameter_m = r.Number(l + ".outer_diameter_m");
    r.Positive(l + ".outer_diameter_m", q.outer_diameter_m);
    q.inner_diameter_m = r.Number(l + ".inner_diameter_m");
    r.NonNegative(l + ".inner_diameter_m", q.inner_diameter_m);
    if (q.inner_diameter_m >= q.outer_diameter_m) {
      r.Fail(l + ".inner_diameter_m", "the bore must be narrower than the tube");
    }
    a.protuberances.push_back(q);
  }

  a.aero.reference_area_m2 = r.OptNumber("aero.reference_area_m2");
  if (a.aero.reference_area_m2) r.Positive("aero.reference_area_m2", *a.aero.reference_area_m2);
  a.aero.surface_roughness_m = r.NumberOr("aero.surface_roughness_m", a.aero.surface_roughness_m);
  r.NonNegative("aero.surface_roughness_m", a.aero.surface_roughness_m);

  // C_d: a constant (aero.cd alone), a curve (aero.cd_mach inline or aero.cd_mach_file), or, when
  // the file gives neither, the geometry estimate (drag_estimate.hpp). aero.cd_scale multiplies a
  // curve; aero.cd with a curve rescales it so its first point is aero.cd (the older rule, kept):
  // give at most one of the two.
  if (r.Has("aero.cd_mach") && r.Has("aero.cd_mach_file")) {
    r.Fail("aero.cd_mach_file", "give aero.cd_mach or aero.cd_mach_file, not both");
  }
  if (r.Has("aero.cd") && r.Has("aero.cd_scale")) {
    r.Fail("aero.cd_scale", "give aero.cd (the curve's first point) or aero.cd_scale, not both");
  }
  a.aero.cd_scale = r.NumberOr("aero.cd_scale", 1.0);
  r.Positive("aero.cd_scale", a.aero.cd_scale);
  std::string curve_key = "aero.cd_mach";
  if (auto f = r.OptString("aero.cd_mach_file")) {
    curve_key = "aero.cd_mach_file";
    if (f->empty()) r.Fail(curve_key, "empty path");
    const std::filesystem::path given(*f);
    const auto curve_path = given.is_absolute() ? given : path.parent_path() / given;
    try {
      a.aero.cd_mach = ReadDragCurveCsv(curve_path);
    } catch (const std::runtime_error& e) {
      r.Fail(curve_key, e.what());
    }
    a.aero.cd_source = DragSource::kCurve;
  } else {
    a.aero.cd_mach = r.PointTable("aero.cd_mach", "Mach, C_d");
    if (!a.aero.cd_mach.empty()) a.aero.cd_source = DragSource::kCurve;
  }
  // C_d against Mach: Mach from >= 0 strictly increasing, C_d > 0.
  for (std::size_t i = 0; i < a.aero.cd_mach.size(); ++i) {
    const auto& [mach, cd] = a.aero.cd_mach[i];
    const std::string at = "point " + std::to_string(i + 1) + ": ";
    if (!(mach >= 0.0)) r.Fail(curve_key, at + "Mach must be >= 0, got " + Num(mach));
    if (i > 0 && !(mach > a.aero.cd_mach[i - 1][0])) {
      r.Fail(curve_key, at + "Mach " + Num(mach) + " must be above the previous point's " +
                            Num(a.aero.cd_mach[i - 1][0]));
    }
    if (!(cd > 0.0)) r.Fail(curve_key, at + "C_d must be > 0, got " + Num(cd));
  }
  if (a.aero.cd_mach.empty() && !r.Has("aero.cd")) {
    try {
      a.aero.cd_mach = GeometryDragCurve(a);
    } catch (const std::runtime_error& e) {
      r.Fail("aero.cd", std::string("no aero.cd and the geometry estimate failed: ") + e.what());
    }
    a.aero.cd_source = DragSource::kGeometry;
  }
  for (auto& p : a.aero.cd_mach) p[1] *= a.aero.cd_scale;
  if (r.Has("aero.cd")) {
    a.aero.cd = r.Number("aero.cd");
    if (a.aero.cd_mach.empty()) a.aero.cd_source = DragSource::kConstant;
  } else {
    a.aero.cd = a.aero.cd_mach.front()[1];
  }
  r.Positive("aero.cd", a.aero.cd);
  a.aero.cn_alpha_per_rad = r.OptNumber("aero.cn_alpha_per_rad");
  if (a.aero.cn_alpha_per_rad) r.Positive("aero.cn_alpha_per_rad", *a.aero.cn_alpha_per_rad);
  a.aero.cp_m = r.OptNumber("aero.cp_m");
  if (a.aero.cp_m) within_body("aero.cp_m", *a.aero.cp_m);
  a.aero.pitch_damping = r.NumberOr("aero.pitch_damping", a.aero.pitch_damping);

  // The motor: --motor, else [motor] file relative to this file's directory.
  std::filesystem::path motor_path;
  if (motor_override) {
    motor_path = *motor_override;
    a.motor.file = motor_override->string();
    (void)r.OptString("motor.file");  // still type-checked, though superseded
  } else {
    auto f = r.OptString("motor.file");
    if (!f) r.Fail("motor.file", "missing required key (or give a motor file on the command line)");
    if (f->empty()) r.Fail("motor.file", "empty path");
    a.motor.file = *f;
    const std::filesystem::path given(*f);
    motor_path = given.is_absolute() ? given : path.parent_path() / given;
  }
  std::string motor_bytes;
  try {
    a.motor_data = LoadMotorFile(motor_path, motor_bytes);
  } catch (const std::runtime_error& e) {
    if (motor_override) throw;
    r.Fail("motor.file", e.what());
  }
  const double motor_length = a.motor_data.length_m;
  a.motor.position_m = r.Number("motor.position_m");
  if (!(a.motor.position_m > 0.0 && a.motor.position_m <= length + motor_length)) {
    r.Fail("motor.position_m", "nozzle exit station " + Num(a.motor.position_m) +
                                   " m must lie in (0, body length + motor length = " +
                                   Num(length + motor_length) + "] m");
  }
  if (a.motor.position_m - motor_length < 0.0) {
    r.Fail("motor.position_m", "the motor (" + Num(motor_length) +
                                   " m long) would stick out of "
                                   "the nose: nozzle exit at " +
                                   Num(a.motor.position_m) + " m");
  }
  // With a motor from the command line, the airframe's motor.cg_from_nozzle_m, casing_radius_m
  // and exhaust_velocity_mps describe another motor: the new file's figures replace them (its
  // centre of mass when it gives one, else half its length; half its diameter; impulse over
  // propellant mass). The keys are still type-checked.
  const bool own_motor = !motor_override;
  const double file_cg = a.motor_data.cg_from_nozzle_m.value_or(motor_length / 2.0);
  a.motor.cg_from_nozzle_m = r.NumberOr("motor.cg_from_nozzle_m", file_cg);
  if (!own_motor) a.motor.cg_from_nozzle_m = file_cg;
  if (!(a.motor.cg_from_nozzle_m > 0.0 && a.motor.cg_from_nozzle_m <= motor_length)) {
    r.Fail("motor.cg_from_nozzle_m", "must lie in (0, motor length " + Num(motor_length) +
                                         "] m, got " + Num(a.motor.cg_from_nozzle_m));
  }
  a.motor.casing_radius_m = r.NumberOr("motor.casing_radius_m", a.motor_data.diameter_m / 2.0);
  if (!own_motor) a.motor.casing_radius_m = a.motor_data.diameter_m / 2.0;
  r.Positive("motor.casing_radius_m", a.motor.casing_radius_m);
  if (a.motor.casing_radius_m > radius) {
    r.Fail("motor.casing_radius_m", "casing radius " + Num(a.motor.casing_radius_m) +
                                        " m exceeds the body radius " + Num(radius) + " m");
  }
  a.motor.exhaust_velocity_mps = r.OptNumber("motor.exhaust_velocity_mps");
  if (!own_motor) a.motor.exhaust_velocity_mps.reset();
  if (a.motor.exhaust_velocity_mps) {
    r.Positive("motor.exhaust_velocity_mps", *a.motor.exhaust_velocity_mps);
  }

  a.gimbal.pivot_m = r.Number("gimbal.pivot_m");
  if (!(a.gimbal.pivot_m > a.mass.cg_m && a.gimbal.pivot_m <= length + motor_length)) {
    r.Fail("gimbal.pivot_m", "pivot station " + Num(a.gimbal.pivot_m) +
                                 " m must lie aft of the rocket's centre of mass (" +
                                 Num(a.mass.cg_m) + " m), or the gimbal steers the wrong way");
  }
  a.gimbal.max_angle_deg = r.Number("gimbal.max_angle_deg");
  if (!(a.gimbal.max_angle_deg > 0.0 && a.gimbal.max_angle_deg <= 30.0)) {
    r.Fail("gimbal.max_angle_deg", "must lie in (0, 30] deg, got " + Num(a.gimbal.max_angle_deg));
  }
  a.gimbal.rate_limit_dps = r.NumberOr("gimbal.rate_limit_dps", a.gimbal.rate_limit_dps);
  r.Positive("gimbal.rate_limit_dps", a.gimbal.rate_limit_dps);
  a.gimbal.time_constant_s = r.NumberOr("gimbal.time_constant_s", a.gimbal.time_constant_s);
  r.NonNegative("gimbal.time_constant_s", a.gimbal.time_constant_s);
  a.gimbal.deadband_deg = r.NumberOr("gimbal.deadband_deg", a.gimbal.deadband_deg);
  r.NonNegative("gimbal.deadband_deg", a.gimbal.deadband_deg);
  a.gimbal.resolution_deg = r.NumberOr("gimbal.resolution_deg", a.gimbal.resolution_deg);
  r.NonNegative("gimbal.resolution_deg", a.gimbal.resolution_deg);
  if (a.gimbal.deadband_deg >= a.gimbal.max_angle_deg) {
    r.Fail("gimbal.deadband_deg", "deadband " + Num(a.gimbal.deadband_deg) +
                                      " deg is not below the angle limit " +
                                      Num(a.gimbal.max_angle_deg) + " deg");
  }
  a.gimbal.update_hz = r.NumberOr("gimbal.update_hz", a.gimbal.update_hz);
  r.Positive("gimbal.update_hz", a.gimbal.update_hz);

  a.rail.length_m = r.Number("rail.length_m");
  r.NonNegative("rail.length_m", a.rail.length_m);

  a.recovery.drogue_cds_m2 = r.Number("recovery.drogue_cds_m2");
  r.NonNegative("recovery.drogue_cds_m2", a.recovery.drogue_cds_m2);
  a.recovery.main_cds_m2 = r.Number("recovery.main_cds_m2");
  r.Positive("recovery.main_cds_m2", a.recovery.main_cds_m2);
  a.recovery.main_altitude_m = r.Number("recovery.main_altitude_m");
  r.NonNegative("recovery.main_altitude_m", a.recovery.main_altitude_m);
  a.recovery.inflation_time_s =
      r.NumberOr("recovery.inflation_time_s", a.recovery.inflation_time_s);
  r.NonNegative("recovery.inflation_time_s", a.recovery.inflation_time_s);

  a.site.elevation_m = r.NumberOr("site.elevation_m", a.site.elevation_m);
  a.site.gravity_inverse_square =
      r.OptBool("site.gravity_inverse_square").value_or(a.site.gravity_inverse_square);
  // Dry land on Earth lies between the Dead Sea shore (-430 m) and Everest (8849 m).
  if (a.site.elevation_m < -500.0 || a.site.elevation_m > 9000.0) {
    r.Fail("site.elevation_m", "must lie in [-500, 9000] m, got " + Num(a.site.elevation_m));
  }

  a.tuning.kp = r.Bounds("tuning.kp", a.tuning.kp);
  a.tuning.ki = r.Bounds("tuning.ki", a.tuning.ki);
  a.tuning.kd = r.Bounds("tuning.kd", a.tuning.kd);
  a.tuning.cutoff_hz = r.Bounds("tuning.cutoff_hz", a.tuning.cutoff_hz);
  r.BelowNyquist("tuning.cutoff_hz", a.tuning.cutoff_hz);
  // Least stability margins the tuner must keep at every flight condition (0: not required).
  const std::pair<const char*, double*> margin_keys[] = {
      {"tuning.min_gain_margin_db", &a.margin_limits.gain_margin_db},
      {"tuning.min_phase_margin_deg", &a.margin_limits.phase_margin_deg},
      {"tuning.min_delay_margin_ticks", &a.margin_limits.delay_margin_ticks}};
  for (const auto& [key, value] : margin_keys) {
    *value = r.NumberOr(key, *value);
    r.NonNegative(key, *value);
  }
  if (a.margin_limits.phase_margin_deg >= 180.0) {
    r.Fail("tuning.min_phase_margin_deg",
           "must be below 180 deg, got " + Num(a.margin_limits.phase_margin_deg));
  }

  std::uint64_t h = HashWithSets(text, sets);
  h = Fnv1a64Update(h, std::string_view("\n--motor\n", 9));
  a.content_hash = HexHash(Fnv1a64Update(h, motor_bytes));
  return a;
}

Scenario LoadScenario(const std::filesystem::path& path, const std::vector<std::string>& sets) {
  const std::string text = ReadFile(path, kMaxConfigBytes, "a scenario file");
  const std::string file = path.string();
  toml::table root = ParseFile(path, text);
  Reader r(root, file, kScenarioKeys, "--scenario-set");
  for (const auto& s : sets) r.ApplySet(s);
  r.RejectUnknown();

  Scenario sc;
  sc.source = file;
  sc.name = r.OptString("name").value_or(path.stem().string());
  sc.nominal = r.OptBool("nominal").value_or(false);

  constexpr double kInf = 1e300;  // "no bound" for range checks
  auto& w = sc.wind;
  w.speed_mps = r.ReadSpread("wind.speed_mps");
  r.SpreadWithin("wind.speed_mps", w.speed_mps, 0.0, 100.0, "a wind speed in m/s");
  w.direction_deg = r.ReadSpread("wind.direction_deg");
  w.reference_height_m = r.NumberOr("wind.reference_height_m", w.reference_height_m);
  r.Positive("wind.reference_height_m", w.reference_height_m);
  w.shear_exponent = r.NumberOr("wind.shear_exponent", w.shear_exponent);
  if (w.shear_exponent < 0.0 || w.shear_exponent >= 1.0) {
    r.Fail("wind.shear_exponent",
           "power-law exponent must lie in [0, 1), got " + Num(w.shear_exponent));
  }
  w.turbulence = r.OptBool("wind.turbulence").value_or(false);
  w.turbulence_scale = r.ReadSpread("wind.turbulence_scale");
  r.SpreadWithin("wind.turbulence_scale", w.turbulence_scale, 0.0, kInf, "a non-negative factor");

  auto& t = sc.thrust;
  t.misalignment_deg = r.ReadSpread("thrust.misalignment_deg");
  r.SpreadWithin("thrust.misalignment_deg", t.misalignment_deg, -10.0, 10.0, "degrees");
  t.offset_m = r.ReadSpread("thrust.offset_m");
  r.SpreadWithin("thrust.offset_m", t.offset_m, -0.05, 0.05, "a lateral offset in m");
  t.scale = r.ReadSpread("thrust.scale");
  r.SpreadWithin("thrust.scale", t.scale, -0.5, 0.5, "a relative change of the thrust");
  t.ignition_delay_s = r.ReadSpread("thrust.ignition_delay_s");
  r.SpreadWithin("thrust.ignition_delay_s", t.ignition_delay_s, 0.0, 10.0, "a delay in s");
  if (t.ignition_delay_s.kind == Spread::Kind::kNormal) {
    r.Fail("thrust.ignition_delay_s_sigma", "a delay cannot be negative: give [lo, hi]");
  }

  sc.gimbal.zero_offset_deg = r.ReadSpread("gimbal.zero_offset_deg");
  r.SpreadWithin("gimbal.zero_offset_deg", sc.gimbal.zero_offset_deg, -10.0, 10.0, "degrees");
  sc.imu.mounting_error_deg = r.ReadSpread("imu.mounting_error_deg");
  r.SpreadWithin("imu.mounting_error_deg", sc.imu.mounting_error_deg, -10.0, 10.0, "degrees");

  sc.rail.tilt_deg = r.ReadSpread("rail.tilt_deg");
  r.SpreadWithin("rail.tilt_deg", sc.rail.tilt_deg, 0.0, 30.0, "degrees from vertical");
  sc.rail.tilt_direction_deg = r.ReadSpread("rail.tilt_direction_deg");

  auto& af = sc.airframe;
  const std::string relative = "a relative spread; beyond it masses and areas turn negative";
  af.mass = r.ReadSpread("airframe.mass");
  r.SpreadWithin("airframe.mass", af.mass, -0.5, 0.5, relative);
  af.inertia = r.ReadSpread("airframe.inertia");
  r.SpreadWithin("airframe.inertia", af.inertia, -0.5, 0.5, relative);
  af.cd = r.ReadSpread("airframe.cd");
  r.SpreadWithin("airframe.cd", af.cd, -0.5, 0.5, relative);
  af.cg_m = r.ReadSpread("airframe.cg_m");
  r.SpreadWithin("airframe.cg_m", af.cg_m, -0.5, 0.5, "a centre-of-mass shift in m");

  // Hardware uncertainty (params.hpp GimbalScenario, ImuScenario, FlightComputerScenario,
  // VibrationScenario). Absent spreads draw nothing, absent figures are 0 (off).
  t.burn_time = r.ReadSpread("thrust.burn_time");
  r.SpreadWithin("thrust.burn_time", t.burn_time, -0.5, 0.5, "a relative change of the burn time");
  t.shape_warp = r.ReadSpread("thrust.shape_warp");
  r.SpreadWithin("thrust.shape_warp", t.shape_warp, -kMaxShapeWarp, kMaxShapeWarp,
                 "a warp amplitude; beyond it the warped time runs backwards");
  auto& g = sc.gimbal;
  g.rate_limit = r.ReadSpread("gimbal.rate_limit");
  r.SpreadWithin("gimbal.rate_limit", g.rate_limit, -0.9, 2.0,
                 "a relative change of the airframe's rate_limit_dps");
  g.time_constant = r.ReadSpread("gimbal.time_constant");
  r.SpreadWithin("gimbal.time_constant", g.time_constant, -0.9, 10.0,
                 "a relative change of the airframe's time_constant_s");
  g.deadband_deg = r.ReadSpread("gimbal.deadband_deg");
  r.SpreadWithin("gimbal.deadband_deg", g.deadband_deg, -5.0, 5.0,
                 "degrees added to the airframe's deadband_deg");
  g.backlash_deg = r.ReadSpread("gimbal.backlash_deg");
  r.SpreadWithin("gimbal.backlash_deg", g.backlash_deg, 0.0, 5.0, "degrees of linkage play");
  g.update_hz = r.ReadSpread("gimbal.update_hz");
  r.SpreadWithin("gimbal.update_hz", g.update_hz, 1.0, 1000.0, "a servo frame rate in Hz");
  if (g.update_hz.kind == Spread::Kind::kNormal) {
    r.Fail("gimbal.update_hz_sigma",
           "a frame rate is not a zero-mean offset: give a rate or [lo, hi]");
  }
  g.linkage_gain = r.ReadSpread("gimbal.linkage_gain");
  r.SpreadWithin("gimbal.linkage_gain", g.linkage_gain, -0.5, 0.5,
                 "a relative error of the linkage ratio");
  g.pivot_m = r.ReadSpread("gimbal.pivot_m");
  r.SpreadWithin("gimbal.pivot_m", g.pivot_m, -0.1, 0.1, "a pivot station error in m");
  sc.imu.latency_jitter_s = r.NumberWithin("imu.latency_jitter_s", 0.0, 0.0,
                                           0.5 * ImuModel::kMaxLatencyS, "a per-read jitter in s");
  sc.imu.latency_s = r.ReadSpread("imu.latency_s");
  // Latency and jitter each within half of what the IMU model keeps (ImuModel::kMaxLatencyS).
  r.SpreadWithin("imu.latency_s", sc.imu.latency_s, 0.0, 0.5 * ImuModel::kMaxLatencyS,
                 "a latency in s");
  sc.flight_computer.loop_jitter_s = r.NumberWithin(
      "flight_computer.loop_jitter_s", 0.0, 0.0, 0.005, "a loop start delay in s, within a tick");
  auto& vb = sc.vibration;
  vb.scale = r.ReadSpread("vibration.scale");
  r.SpreadWithin("vibration.scale", vb.scale, 0.0, 100.0, "a non-negative factor");
  vb.frequency_hz = r.ReadSpread("vibration.frequency_hz");
  r.SpreadWithin("vibration.frequency_hz", vb.frequency_hz, 1.0, 5000.0, "a frequency in Hz");
  if (vb.frequency_hz.kind == Spread::Kind::kNormal) {
    r.Fail("vibration.frequency_hz_sigma", "a frequency is not a zero-mean offset: give [lo, hi]");
  }
  vb.accel_tone_mps2 = r.NumberWithin("vibration.accel_tone_mps2", 0.0, 0.0, 1000.0, "m/s^2");
  vb.accel_broadband_mps2 =
      r.NumberWithin("vibration.accel_broadband_mps2", 0.0, 0.0, 1000.0, "m/s^2");
  vb.gyro_tone_dps = r.NumberWithin("vibration.gyro_tone_dps", 0.0, 0.0, 2000.0, "deg/s");
  vb.gyro_broadband_dps = r.NumberWithin("vibration.gyro_broadband_dps", 0.0, 0.0, 2000.0, "deg/s");

  auto& se = sc.sensors;
  se.imu_noise = r.OptBool("sensors.imu_noise").value_or(false);
  se.imu_bias = r.OptBool("sensors.imu_bias").value_or(false);
  se.imu_quantisation = r.OptBool("sensors.imu_quantisation").value_or(false);
  se.imu_latency = r.OptBool("sensors.imu_latency").value_or(false);
  se.fusion_tilt_gain = r.NumberOr("sensors.fusion_tilt_gain", se.fusion_tilt_gain);
  r.NonNegative("sensors.fusion_tilt_gain", se.fusion_tilt_gain);
  se.baro_noise = r.OptBool("sensors.baro_noise").value_or(false);
  se.baro_noise_m = r.NumberOr("sensors.baro_noise_m", se.baro_noise_m);
  r.NonNegative("sensors.baro_noise_m", se.baro_noise_m);
  se.baro_rate_hz = r.NumberOr("sensors.baro_rate_hz", se.baro_rate_hz);
  // Barometers of this class read at up to about 200 Hz; beyond 1 kHz the reading's tick counter
  // (time x rate) would leave the integers it is kept in.
  if (!(se.baro_rate_hz > 0.0 && se.baro_rate_hz <= 1000.0)) {
    r.Fail("sensors.baro_rate_hz", "must lie in (0, 1000] Hz, got " + Num(se.baro_rate_hz));
  }
  se.baro_port_cp = r.NumberOr("sensors.baro_port_cp", 0.0);
  // A pressure coefficient cannot exceed 1 (stagnation); static ports sit well inside [-2, 1].
  if (se.baro_port_cp < -2.0 || se.baro_port_cp > 1.0) {
    r.Fail("sensors.baro_port_cp",
           "a static-port pressure coefficient must lie in [-2, 1], got " + Num(se.baro_port_cp));
  }

  ReadFaults(r, sc.faults);

  if (r.Has("tuning")) {
    TuningBounds b;
    for (const char* k : {"tuning.kp", "tuning.ki", "tuning.kd", "tuning.cutoff_hz"}) {
      if (!r.Has(k)) r.Fail(k, "missing: a scenario's [tuning] table must give all four bounds");
    }
    b.kp = r.Bounds("tuning.kp", b.kp);
    b.ki = r.Bounds("tuning.ki", b.ki);
    b.kd = r.Bounds("tuning.kd", b.kd);
    b.cutoff_hz = r.Bounds("tuning.cutoff_hz", b.cutoff_hz);
    r.BelowNyquist("tuning.cutoff_hz", b.cutoff_hz);
    sc.tuning = b;
  }

  sc.content_hash = HexHash(HashWithSets(text, sets));
  return sc;
}

namespace {

bool IsDataDir(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "airframes" / "default.toml", ec);
}

std::filesystem::path ExecutableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

std::filesystem::path FindDataDir() {
  if (const char* env = std::getenv("TVC_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!IsDataDir(env)) {
      throw std::runtime_error(std::string("TVC_DATA_DIR=") + env +
                               ": not a data directory (no airframes/default.toml in it)");
    }
    return env;
  }
  std::vector<std::filesystem::path> tried;
  if (const auto exe_dir = ExecutableDir(); !exe_dir.empty()) {
    for (const char* rel : {"data", "../share/tvc-tune/data", "../data", "../../data"}) {
      tried.push_back(exe_dir / rel);
    }
  }
#ifdef TVC_SOURCE_DIR
  tried.push_back(std::filesystem::path(TVC_SOURCE_DIR) / "data");
#endif
  for (const auto& dir : tried) {
    if (IsDataDir(dir)) return dir.lexically_normal();
  }
  std::string list;
  for (const auto& dir : tried) {
    list += ' ';
    list += dir.lexically_normal().string();
  }
  throw std::runtime_error("cannot find the data directory (set TVC_DATA_DIR); tried:" + list);
}

std::filesystem::path AirframePathOrDefault(const std::optional<std::filesystem::path>& given) {
  return given ? *given : FindDataDir() / "airframes" / "default.toml";
}

std::filesystem::path ScenarioPathOrDefault(const std::optional<std::filesystem::path>& given) {
  return given ? *given : FindDataDir() / "scenarios" / "default.toml";
}

}  // namespace tvc::tuner
