#include "tvc/tuner/config_files.hpp"

#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "tvc/core/sensors.hpp"
#include "tvc/core/vehicle_variation.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/tuner/fs_util.hpp"
#include "tvc/tuner/motor_file.hpp"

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
    "fins.count",
    "fins.root_chord_m",
    "fins.tip_chord_m",
    "fins.span_m",
    "fins.sweep_m",
    "fins.position_m",
    "aero.cd",
    "aero.cd_mach",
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
  return keys;
}

const std::vector<std::string> kScenarioKeys = MakeScenarioKeys();

// Keys whose value is text: a --set value that is not a TOML string is taken verbatim.
const std::set<std::string> kStringKeys = {"name", "nose.shape", "motor.file"};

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

  const toml::node* Find(const std::string& key) const {
    const auto dot = key.rfind('.');
    if (dot == std::string::npos) return root_.get(key);
    const toml::node* section = root_.get(key.substr(0, dot));
    if (section == nullptr || !section->is_table()) return nullptr;
    return section->as_table()->get(key.substr(dot + 1));
  }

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

NoseShape ParseNoseShape(const Reader& r, const std::string& text) {
  if (text == "ogive") return NoseShape::kOgive;
  if (text == "conical") return NoseShape::kConical;
  if (text == "parabolic") return NoseShape::kParabolic;
  if (text == "von_karman") return NoseShape::kVonKarman;
  r.Fail("nose.shape", "unknown shape \"" + text + "\" (ogive, conical, parabolic, von_karman)");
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

  const auto count = r.OptInteger("fins.count");
  if (!count) r.Fail("fins.count", "missing required key");
  if (*count != 0 && (*count < 3 || *count > 8)) {
    r.Fail("fins.count", "must be 0 (finless) or 3 to 8, got " + std::to_string(*count));
  }
  a.fins.count = static_cast<int>(*count);
  if (a.fins.count > 0) {
    a.fins.root_chord_m = r.Number("fins.root_chord_m");
    a.fins.tip_chord_m = r.Number("fins.tip_chord_m");
    a.fins.span_m = r.Number("fins.span_m");
    a.fins.sweep_m = r.Number("fins.sweep_m");
    a.fins.position_m = r.Number("fins.position_m");
    r.Positive("fins.root_chord_m", a.fins.root_chord_m);
    r.NonNegative("fins.tip_chord_m", a.fins.tip_chord_m);
    r.Positive("fins.span_m", a.fins.span_m);
    within_body("fins.position_m", a.fins.position_m);
    if (a.fins.position_m + a.fins.root_chord_m > length + 1e-9) {
      r.Fail("fins.position_m", "the fin root (" + Num(a.fins.position_m) + " + " +
                                    Num(a.fins.root_chord_m) + " m) runs past the aft end (" +
                                    Num(length) + " m)");
    }
  } else {
    // A finless rocket may keep its (unused) fin geometry in the file; read it for type checks.
    a.fins.root_chord_m = r.NumberOr("fins.root_chord_m", a.fins.root_chord_m);
    a.fins.tip_chord_m = r.NumberOr("fins.tip_chord_m", a.fins.tip_chord_m);
    a.fins.span_m = r.NumberOr("fins.span_m", a.fins.span_m);
    a.fins.sweep_m = r.NumberOr("fins.sweep_m", a.fins.sweep_m);
    a.fins.position_m = r.NumberOr("fins.position_m", a.fins.position_m);
  }

  // C_d against Mach: Mach from >= 0 strictly increasing, C_d > 0; aero.cd then scales it (its
  // first point's C_d when the file gives no aero.cd).
  a.aero.cd_mach = r.PointTable("aero.cd_mach", "Mach, C_d");
  for (std::size_t i = 0; i < a.aero.cd_mach.size(); ++i) {
    const auto& [mach, cd] = a.aero.cd_mach[i];
    const std::string at = "point " + std::to_string(i + 1) + ": ";
    if (!(mach >= 0.0)) r.Fail("aero.cd_mach", at + "Mach must be >= 0, got " + Num(mach));
    if (i > 0 && !(mach > a.aero.cd_mach[i - 1][0])) {
      r.Fail("aero.cd_mach", at + "Mach " + Num(mach) + " must be above the previous point's " +
                                 Num(a.aero.cd_mach[i - 1][0]));
    }
    if (!(cd > 0.0)) r.Fail("aero.cd_mach", at + "C_d must be > 0, got " + Num(cd));
  }
  if (a.aero.cd_mach.empty() || r.Has("aero.cd")) {
    a.aero.cd = r.Number("aero.cd");
  } else {
    a.aero.cd = a.aero.cd_mach.front()[1];
  }
  r.Positive("aero.cd", a.aero.cd);
  a.aero.reference_area_m2 = r.OptNumber("aero.reference_area_m2");
  if (a.aero.reference_area_m2) r.Positive("aero.reference_area_m2", *a.aero.reference_area_m2);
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
  a.motor.cg_from_nozzle_m = r.NumberOr("motor.cg_from_nozzle_m", motor_length / 2.0);
  if (!(a.motor.cg_from_nozzle_m > 0.0 && a.motor.cg_from_nozzle_m <= motor_length)) {
    r.Fail("motor.cg_from_nozzle_m", "must lie in (0, motor length " + Num(motor_length) +
                                         "] m, got " + Num(a.motor.cg_from_nozzle_m));
  }
  a.motor.casing_radius_m = r.NumberOr("motor.casing_radius_m", a.motor_data.diameter_m / 2.0);
  r.Positive("motor.casing_radius_m", a.motor.casing_radius_m);
  if (a.motor.casing_radius_m > radius) {
    r.Fail("motor.casing_radius_m", "casing radius " + Num(a.motor.casing_radius_m) +
                                        " m exceeds the body radius " + Num(radius) + " m");
  }
  a.motor.exhaust_velocity_mps = r.OptNumber("motor.exhaust_velocity_mps");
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
  r.Positive("sensors.baro_rate_hz", se.baro_rate_hz);
  se.baro_port_cp = r.NumberOr("sensors.baro_port_cp", 0.0);
  // A pressure coefficient cannot exceed 1 (stagnation); static ports sit well inside [-2, 1].
  if (se.baro_port_cp < -2.0 || se.baro_port_cp > 1.0) {
    r.Fail("sensors.baro_port_cp",
           "a static-port pressure coefficient must lie in [-2, 1], got " + Num(se.baro_port_cp));
  }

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
