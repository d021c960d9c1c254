#include "tvc/tuner/formats/airframe_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>

#include "tvc/core/airframe_geometry.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_schema.hpp"
#include "tvc/tuner/formats/enum_names.hpp"

namespace tvc::tuner {

namespace {

std::string F(double v) { return FormatDouble(v); }

std::string Pair(const std::array<double, 2>& v) {
  return fmt::format("[{}, {}]", F(v[0]), F(v[1]));
}

std::string Pair(const SearchBounds& b) { return Pair(std::array<double, 2>{b.lo(), b.hi()}); }

std::string Points(const std::vector<std::array<double, 2>>& points) {
  std::string t = "[";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) t += ", ";
    t += Pair(points[i]);
  }
  return t + "]";
}

std::string Quoted(std::string_view name) { return TomlString(std::string(name)); }

// The key inside its table: "diameter_m" of "body.diameter_m".
std::string Leaf(const std::string& key) {
  const auto dot = key.find('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string Section(const std::string& key) {
  const auto dot = key.find('.');
  return dot == std::string::npos ? "" : key.substr(0, dot);
}

// The value of a row the generic reader fills, when a file states it: always for a required key,
// else when it differs from what a file that omits the key gets (`def`, a default owner).
template <class O>
std::optional<std::string> GenericValue(const KeyRow<O>& row, const O& owner, const O& def) {
  // The rows' accessors take a mutable owner; they are only read here.
  O& o = const_cast<O&>(owner);
  O& d = const_cast<O&>(def);
  const bool always = row.Required();
  if (row.number) {
    const double v = row.number(o);
    if (always || v != row.number(d)) return F(v);
  } else if (row.optional_number) {
    if (const std::optional<double>& v = row.optional_number(o)) return F(*v);
  } else if (row.flag) {
    const bool v = row.flag(o);
    if (always || v != row.flag(d)) return v ? "true" : "false";
  } else if (row.bounds) {
    const SearchBounds& v = row.bounds(o);
    if (always || v != row.bounds(d)) return Pair(v);
  } else if (row.spread) {
    throw std::logic_error("airframe writer: " + row.key + " is a drawn spread, not a figure");
  }
  return std::nullopt;
}

[[noreturn]] void NoRule(const std::string& key) {
  throw std::logic_error("airframe writer: no rule writes the hand-read key " + key);
}

// The hand-read keys of the top-level tables (the schema's rows without a member).
std::optional<std::string> TopHandValue(const std::string& key, const Airframe& a) {
  const bool own_motor = !a.motor.file.empty();
  const bool curve = a.aero.cd_source == DragSource::kCurve;
  if (key == "name") return TomlString(a.name);
  if (key == "nose.shape") return Quoted(Name(a.nose.shape));
  if (key == "nose.shape_parameter") {
    if (a.nose.shape_parameter == DefaultShapeParameter(a.nose.shape)) return std::nullopt;
    return F(a.nose.shape_parameter);
  }
  if (key == "aero.cd") {
    if (a.aero.cd_source == DragSource::kGeometry) return std::nullopt;  // estimated again
    return F(a.aero.cd);
  }
  if (key == "aero.cd_mach") return curve ? std::optional(Points(a.aero.cd_mach)) : std::nullopt;
  if (key == "aero.cd_mach_file") return std::nullopt;  // its curve is written inline
  if (key == "aero.cd_mach_power_on") {
    if (!curve || a.aero.cd_mach_power_on.empty()) return std::nullopt;
    return Points(a.aero.cd_mach_power_on);
  }
  if (key == "aero.cd_mach_power_on_file") return std::nullopt;  // written inline too
  if (key == "air_brakes.cd") {
    if (a.air_brakes.cd.empty()) return std::nullopt;
    std::string t = "[";
    for (std::size_t i = 0; i < a.air_brakes.cd.size(); ++i) {
      const auto& r = a.air_brakes.cd[i];
      t += (i > 0 ? ", [" : "[") + F(r[0]) + ", " + F(r[1]) + ", " + F(r[2]) + "]";
    }
    return t + "]";
  }
  if (key == "air_brakes.schedule") {
    if (a.air_brakes.schedule.empty()) return std::nullopt;
    return Points(a.air_brakes.schedule);
  }
  if (key == "aero.cp_m") return a.aero.cp_m ? std::optional(F(*a.aero.cp_m)) : std::nullopt;
  if (key == "motor.file")
    return own_motor ? std::optional(TomlString(a.motor.file)) : std::nullopt;
  if (key == "motor.position_m") return F(a.motor.position_m);
  // The figures that default to the motor file's: without that file they mean nothing (a motor
  // given at run time brings its own).
  if (key == "motor.cg_from_nozzle_m") {
    return own_motor ? std::optional(F(a.motor.cg_from_nozzle_m)) : std::nullopt;
  }
  if (key == "motor.casing_radius_m") {
    return own_motor ? std::optional(F(a.motor.casing_radius_m)) : std::nullopt;
  }
  for (const auto& [name, value] :
       {std::pair{"motor.propellant_mass_kg", a.motor.propellant_mass_kg},
        std::pair{"motor.dry_mass_kg", a.motor.dry_mass_kg},
        std::pair{"motor.length_m", a.motor.length_m},
        std::pair{"motor.burn_time_s", a.motor.burn_time_s}}) {
    if (key != name) continue;
    return own_motor && value ? std::optional(F(*value)) : std::nullopt;
  }
  if (key == "motor.exhaust_velocity_mps") {
    if (!own_motor || !a.motor.exhaust_velocity_mps) return std::nullopt;
    return F(*a.motor.exhaust_velocity_mps);
  }
  if (key == "gimbal.pivot_m") return F(a.gimbal.pivot_m);
  if (key == "tuning.integral_limit") {
    return a.tuning.integral_limit ? std::optional(Pair(*a.tuning.integral_limit)) : std::nullopt;
  }
  using Figure = MarginLimits::Figure;
  for (const auto& [name, figure] :
       {std::pair{"tuning.min_gain_margin_db", Figure::kGainDb},
        std::pair{"tuning.min_phase_margin_deg", Figure::kPhaseDeg},
        std::pair{"tuning.min_delay_margin_ticks", Figure::kDelayTicks}}) {
    if (key != name) continue;
    const double v = a.margin_limits.of(figure);
    return v != MarginLimits{}.of(figure) ? std::optional(F(v)) : std::nullopt;
  }
  NoRule(key);
}

// Generic rows that hold only with the geometry estimate: a curve is written already scaled, and
// the loader refuses cd_added beside a given C_d.
bool OnlyWithEstimate(const std::string& key) {
  return key == "aero.cd_scale" || key == "aero.cd_added";
}

std::optional<std::string> FinHandValue(const std::string& key, const FinParams& f) {
  const bool trapezoidal = f.shape == FinShape::kTrapezoidal;
  const bool freeform = f.shape == FinShape::kFreeform;
  if (key == "fins.count") return std::to_string(f.count);
  if (key == "fins.shape") return Quoted(Name(f.shape));
  if (key == "fins.position_m") return F(f.position_m);
  if (key == "fins.root_chord_m") return freeform ? std::nullopt : std::optional(F(f.root_chord_m));
  if (key == "fins.span_m") return freeform ? std::nullopt : std::optional(F(f.span_m));
  if (key == "fins.tip_chord_m")
    return trapezoidal ? std::optional(F(f.tip_chord_m)) : std::nullopt;
  if (key == "fins.sweep_m") return trapezoidal ? std::optional(F(f.sweep_m)) : std::nullopt;
  if (key == "fins.points") return freeform ? std::optional(Points(f.points)) : std::nullopt;
  if (key == "fins.cross_section") return Quoted(Name(f.cross_section));
  if (key == "fins.misalignment_deg") {
    if (f.misalignment_deg.empty()) return std::nullopt;
    std::string list = "[";
    for (std::size_t i = 0; i < f.misalignment_deg.size(); ++i)
      list += (i ? ", " : "") + F(f.misalignment_deg[i]);
    return list + "]";
  }
  NoRule(key);
}

std::optional<std::string> ProtuberanceHandValue(const std::string& key,
                                                 const ProtuberanceParams& q) {
  const std::string leaf = Leaf(key);
  if (leaf == "count") return std::to_string(q.count);
  if (leaf == "position_m") return F(q.position_m);
  if (leaf == "inner_diameter_m") return F(q.inner_diameter_m);
  if (leaf == "inner_height_m") return F(q.inner_height_m);
  NoRule(key);
}

class Writer {
 public:
  Writer(const Airframe& a, const AirframeComments& c)
      : a_(a), c_(c), schema_(AirframeKeySchema()) {}

  std::string Write() {
    for (const std::string& line : c_.header) out_ += "# " + line + "\n";
    out_ += "name = " + TomlString(a_.name) + "\n\n";
    for (const std::string& section : TopSections()) {
      Top(section);
      if (section == "nose") Repeatables();
    }
    while (out_.size() >= 2 && out_.compare(out_.size() - 2, 2, "\n\n") == 0) out_.pop_back();
    return out_;
  }

 private:
  using Lines = std::vector<std::pair<std::string, std::string>>;

  // The top-level tables in the order the schema first names them.
  std::vector<std::string> TopSections() const {
    std::vector<std::string> order;
    for (const auto& row : schema_.top) {
      const std::string s = Section(row.key);
      if (!s.empty() && std::find(order.begin(), order.end(), s) == order.end()) order.push_back(s);
    }
    if (std::find(order.begin(), order.end(), "tuning") == order.end()) order.push_back("tuning");
    return order;
  }

  void Top(const std::string& section) {
    const Airframe def;
    Lines lines;
    for (const auto& row : schema_.top) {
      if (Section(row.key) != section) continue;
      std::optional<std::string> v;
      if (!row.Generic()) {
        v = TopHandValue(row.key, a_);
      } else if (!OnlyWithEstimate(row.key) || a_.aero.cd_source == DragSource::kGeometry) {
        v = GenericValue(row, a_, def);
      }
      if (v) lines.emplace_back(Leaf(row.key), *v);
    }
    if (section == "tuning") {
      const TuningBounds bounds_def;
      for (const auto& row : schema_.tuning) {
        const auto v =
            row.Generic() ? GenericValue(row, a_.tuning, bounds_def) : TopHandValue(row.key, a_);
        if (v) lines.emplace_back(Leaf(row.key), *v);
      }
    }
    Table("[" + section + "]", section, lines);
  }

  // The tables an airframe repeats, after the nose: the profile, the fins, the protuberances and
  // the stretches with their own finish.
  void Repeatables() {
    const TransitionParams tr_def;
    for (const TransitionParams& tr : a_.transitions) {
      Table("[[transitions]]", "", Rows(schema_.transitions, tr, tr_def, nullptr));
    }
    const FinParams fin_def;
    const bool one = a_.fin_sets.size() == 1;
    for (std::size_t i = 0; i < a_.fin_sets.size(); ++i) {
      const FinParams& f = a_.fin_sets[i];
      const std::string comment = i < c_.fin_sets.size() ? c_.fin_sets[i] : "";
      Lines lines;
      if (f.count == 0) {
        lines.emplace_back("count", "0");  // finless: the planform is unused
      } else {
        lines = Rows(schema_.fins, f, fin_def, FinHandValue);
      }
      Table(one ? "[fins]" : "[[fins]]", "", lines, comment);
    }
    const ProtuberanceParams q_def;
    for (const ProtuberanceParams& q : a_.protuberances) {
      const bool button = q.kind == ProtuberanceParams::Kind::kRailButton;
      Table(button ? "[[rail_buttons]]" : "[[launch_lugs]]", "",
            Rows(button ? schema_.rail_buttons : schema_.launch_lugs, q, q_def,
                 ProtuberanceHandValue));
    }
    const BodySectionParams sec_def;
    for (const BodySectionParams& b : a_.body_sections) {
      Table("[[body_sections]]", "", Rows(schema_.body_sections, b, sec_def, nullptr));
    }
  }

  // A hand-read key's value for one entry of a repeated table; null: the table has none.
  template <class O>
  struct HandRule {
    using type = std::optional<std::string> (*)(const std::string&, const O&);
  };

  template <class O>
  Lines Rows(const std::vector<KeyRow<O>>& rows, const O& o, const O& def,
             typename HandRule<O>::type hand) const {
    Lines lines;
    for (const auto& row : rows) {
      std::optional<std::string> v;
      if (row.Generic()) {
        v = GenericValue(row, o, def);
      } else if (hand) {
        v = hand(row.key, o);
      } else {
        NoRule(row.key);
      }
      if (v) lines.emplace_back(Leaf(row.key), *v);
    }
    return lines;
  }

  // A table with its lines; a top-level table with nothing to state is left out.
  void Table(const std::string& header, const std::string& section, const Lines& lines,
             std::string comment = "") {
    if (lines.empty() && !section.empty()) return;
    if (comment.empty() && !section.empty()) {
      const auto it = c_.sections.find(section);
      if (it != c_.sections.end()) comment = it->second;
    }
    out_ += header;
    if (!comment.empty()) out_ += "   # " + comment;
    out_ += "\n";
    for (const auto& [key, value] : lines) out_ += key + " = " + value + "\n";
    out_ += "\n";
  }

  const Airframe& a_;
  const AirframeComments& c_;
  const AirframeSchema& schema_;
  std::string out_;
};

}  // namespace

std::string TomlString(const std::string& text) {
  std::string t = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      t += '\\';
      t += ch;
    } else if (c < 0x20 || c == 0x7f) {
      t += fmt::format("\\u{:04X}", c);
    } else {
      t += ch;
    }
  }
  return t + "\"";
}

std::string AirframeToml(const Airframe& a, const AirframeComments& comments) {
  return Writer(a, comments).Write();
}

}  // namespace tvc::tuner
