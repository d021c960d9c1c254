// LoadAirframe (config_files.hpp): the airframe file read section by section. Each section's schema
// rows with a member are read generically (Reader::ReadRows); what follows them here is what the
// rows cannot say: choices, values derived from other keys and checks across keys.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

#include "config_reader.hpp"
#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/drag_estimate.hpp"
#include "tvc/core/roll_aero.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/config_schema.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner {

namespace {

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

// A path a file gives, relative to that file's directory unless absolute.
std::filesystem::path Beside(const std::filesystem::path& file, const std::string& given) {
  const std::filesystem::path p(given);
  return p.is_absolute() ? p : file.parent_path() / p;
}

// The sections of one airframe file, read in order into `a` (the order is the order of the checks,
// and so which of several errors a file reports first).
class AirframeLoader {
 public:
  AirframeLoader(const Reader& r, const std::filesystem::path& path, Airframe& a)
      : r_(r), path_(path), schema_(AirframeKeySchema()), a_(a) {}

  // The top-level rows, then every section's hand-read keys and checks; returns the motor file's
  // bytes (for the content hash).
  std::string Load(const std::optional<std::filesystem::path>& motor_override) {
    a_.name = r_.OptString("name").value_or(path_.stem().string());
    r_.ReadRows(schema_.top, a_);
    length_ = a_.body.length_m;
    Mass();
    Nose();
    Transitions();
    Fins();
    RailButtons();
    LaunchLugs();
    BodySections();
    Drag();
    Aerodynamics();
    AirBrakesOfFile();
    std::string motor_bytes = Motor(motor_override);
    Gimbal();
    Tuning();
    return motor_bytes;
  }

 private:
  void WithinBody(const std::string& key, double station) const {
    if (!(station > 0.0 && station < length_)) {
      r_.Fail(key, "station " + Num(station) + " m lies outside the body (0, " + Num(length_) +
                       ") m from the nose tip");
    }
  }

  void Mass() {
    WithinBody("mass.cg_m", a_.mass.cg_m);
    // Triangle inequality of a rigid body's principal moments: I_axial <= I_x + I_y = 2 I_t.
    if (a_.mass.inertia_axial_kgm2 > 2.0 * a_.mass.inertia_transverse_kgm2) {
      r_.Fail("mass.inertia_axial_kgm2",
              "no rigid body has an axial moment above twice the transverse one (" +
                  Num(a_.mass.inertia_axial_kgm2) + " > 2 * " +
                  Num(a_.mass.inertia_transverse_kgm2) + ")");
    }
  }

  void Nose() {
    if (auto shape = r_.OptString("nose.shape")) {
      a_.nose.shape = ParseChoice(r_, "nose.shape", *shape, kNoseShapeNames, "shape");
    }
    if (a_.nose.length_m >= length_) {
      r_.Fail("nose.length_m", "nose (" + Num(a_.nose.length_m) +
                                   " m) is not shorter than the body (" + Num(length_) + " m)");
    }
    // The default depends on the shape: not a generic row.
    a_.nose.shape_parameter =
        r_.NumberOr("nose.shape_parameter", DefaultShapeParameter(a_.nose.shape));
    if (a_.nose.shape_parameter < 0.0 || a_.nose.shape_parameter > 1.0) {
      r_.Fail("nose.shape_parameter", "must lie in [0, 1], got " + Num(a_.nose.shape_parameter));
    }
  }

  // Transitions (body-diameter changes, boat tails), in station order, aft of the nose.
  void Transitions() {
    double profile_end = a_.nose.length_m;
    for (const std::string& t : r_.Entries("transitions")) {
      TransitionParams tr;
      r_.ReadRows(schema_.transitions, tr, t);
      if (tr.position_m < profile_end - 1e-9) {
        r_.Fail(t + ".position_m", "station " + Num(tr.position_m) +
                                       " m lies inside the nose or the "
                                       "previous transition (which end at " +
                                       Num(profile_end) + " m)");
      }
      if (tr.position_m + tr.length_m > length_ + 1e-9) {
        r_.Fail(t + ".length_m", "the transition (" + Num(tr.position_m) + " + " +
                                     Num(tr.length_m) + " m) runs past the aft end (" +
                                     Num(length_) + " m)");
      }
      profile_end = tr.position_m + tr.length_m;
      a_.transitions.push_back(tr);
    }
  }

  // Fin sets: [fins] for one, [[fins]] for several.
  void Fins() {
    const std::vector<std::string> entries = r_.Entries("fins");
    if (entries.empty()) r_.Fail("fins.count", "missing required key");
    a_.fin_sets.clear();
    for (const std::string& f : entries) {
      FinParams fins;
      FinChoices(f, fins);
      r_.ReadRows(schema_.fins, fins, f);
      FinGeometry(f, fins);
      a_.fin_sets.push_back(fins);
    }
  }

  // A set's count, shape and cross-section.
  void FinChoices(const std::string& f, FinParams& fins) {
    const auto count = r_.OptInteger(f + ".count");
    if (!count) r_.Fail(f + ".count", "missing required key");
    if (*count < 0 || *count > 8) {
      r_.Fail(f + ".count", "must be 0 (finless) to 8, got " + std::to_string(*count));
    }
    fins.count = static_cast<int>(*count);
    if (auto shape = r_.OptString(f + ".shape")) {
      fins.shape = ParseChoice(r_, f + ".shape", *shape, kFinShapeNames, "fin shape");
    }
    if (auto cs = r_.OptString(f + ".cross_section")) {
      fins.cross_section =
          ParseChoice(r_, f + ".cross_section", *cs, kFinCrossSectionNames, "cross-section");
    }
  }

  // The planform the shape needs (required with fins; a finless set may keep its unused geometry in
  // the file, read for type checks), then the set against the body.
  void FinGeometry(const std::string& f, FinParams& fins) {
    const bool needed = fins.count > 0;
    const auto get = [&](const std::string& key, double fallback) {
      return needed ? r_.Number(key) : r_.NumberOr(key, fallback);
    };
    fins.position_m = get(f + ".position_m", fins.position_m);
    if (fins.shape == FinShape::kFreeform) {
      fins.points = r_.PointTable(f + ".points", "x, y");
      if (needed && fins.points.empty()) r_.Fail(f + ".points", "missing required key");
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
        r_.Positive(f + ".root_chord_m", fins.root_chord_m);
        r_.Positive(f + ".span_m", fins.span_m);
        if (fins.shape == FinShape::kTrapezoidal)
          r_.NonNegative(f + ".tip_chord_m", fins.tip_chord_m);
      }
    }
    // Each fin's own misalignment: at most one per fin, within the cant's bounds.
    const std::string mis = f + ".misalignment_deg";
    fins.misalignment_deg = r_.NumberList(mis);
    if (fins.misalignment_deg.size() > static_cast<std::size_t>(fins.count)) {
      r_.Fail(mis, std::to_string(fins.misalignment_deg.size()) + " values for " +
                       std::to_string(fins.count) + " fins (at most one per fin)");
    }
    const Limits cant{-kMaxFinCantDeg, kMaxFinCantDeg, false, false, "OpenRocket's own limit", ""};
    for (double m : fins.misalignment_deg) r_.Check(mis, m, cant, "deg");
    if (!needed) return;
    WithinBody(f + ".position_m", fins.position_m);
    try {
      (void)Planform(fins);
    } catch (const std::runtime_error& e) {
      r_.Fail(f + (fins.shape == FinShape::kFreeform ? ".points" : ".span_m"), e.what());
    }
    const double root_end = fins.position_m + fins.root_chord_m;
    if (root_end > length_ + 1e-9) {
      r_.Fail(f + ".position_m", "the fin root (" + Num(fins.position_m) + " + " +
                                     Num(fins.root_chord_m) + " m) runs past the aft end (" +
                                     Num(length_) + " m)");
    }
  }

  // The count (`fallback` when omitted, 1 to 16) and first station of a protuberance set.
  ProtuberanceParams Protuberance(const std::string& e, ProtuberanceParams::Kind kind,
                                  std::int64_t fallback) const {
    ProtuberanceParams q;
    q.kind = kind;
    const auto count = r_.OptInteger(e + ".count").value_or(fallback);
    if (count < 1 || count > 16) {
      r_.Fail(e + ".count", "must lie in 1 to 16, got " + std::to_string(count));
    }
    q.count = static_cast<int>(count);
    q.position_m = r_.Number(e + ".position_m");
    WithinBody(e + ".position_m", q.position_m);
    return q;
  }

  // Rail buttons (drag only): inside the body, the waist no wider or taller than the flange.
  void RailButtons() {
    for (const std::string& b : r_.Entries("rail_buttons")) {
      ProtuberanceParams q = Protuberance(b, ProtuberanceParams::Kind::kRailButton, 2);
      r_.ReadRows(schema_.rail_buttons, q, b);
      if (q.position_m + (q.count - 1) * q.separation_m > length_) {
        r_.Fail(b + ".separation_m", "the last button lies past the aft end");
      }
      q.inner_diameter_m = r_.NumberOr(b + ".inner_diameter_m", q.outer_diameter_m);
      r_.Positive(b + ".inner_diameter_m", q.inner_diameter_m);
      if (q.inner_diameter_m > q.outer_diameter_m) {
        r_.Fail(b + ".inner_diameter_m", "the waist is wider than the flange");
      }
      q.inner_height_m = r_.NumberOr(b + ".inner_height_m", 0.0);
      if (q.inner_height_m < 0.0 || q.inner_height_m > q.height_m) {
        r_.Fail(b + ".inner_height_m", "must lie in [0, height_m], got " + Num(q.inner_height_m));
      }
      a_.protuberances.push_back(q);
    }
  }

  // Launch lugs (drag only): the bore narrower than the tube.
  void LaunchLugs() {
    for (const std::string& l : r_.Entries("launch_lugs")) {
      ProtuberanceParams q = Protuberance(l, ProtuberanceParams::Kind::kLaunchLug, 1);
      r_.ReadRows(schema_.launch_lugs, q, l);
      if (q.inner_diameter_m >= q.outer_diameter_m) {
        r_.Fail(l + ".inner_diameter_m", "the bore must be narrower than the tube");
      }
      a_.protuberances.push_back(q);
    }
  }

  // Body stretches with their own finish or a stated C_d, in station order, inside the body.
  void BodySections() {
    double section_end = 0.0;
    for (const std::string& b : r_.Entries("body_sections")) {
      BodySectionParams sec;
      r_.ReadRows(schema_.body_sections, sec, b);
      if (sec.from_m < section_end - 1e-9) {
        r_.Fail(b + ".from_m", "station " + Num(sec.from_m) +
                                   " m lies before the body's tip or inside the previous stretch");
      }
      if (!(sec.to_m > sec.from_m) || sec.to_m > length_ + 1e-9) {
        r_.Fail(b + ".to_m",
                "must lie in (from_m, body length " + Num(length_) + " m], got " + Num(sec.to_m));
      }
      section_end = sec.to_m;
      a_.body_sections.push_back(sec);
    }
  }

  // C_d: a constant (aero.cd alone), a curve (aero.cd_mach inline or aero.cd_mach_file), or, when
  // the file gives neither, the geometry estimate (drag_estimate.hpp). aero.cd_scale multiplies a
  // curve; aero.cd with a curve rescales it so its first point is aero.cd (the older rule, kept):
  // give at most one of the two.
  void Drag() {
    DragKeysExclusive();
    const std::string curve_key = DragCurve();
    DragCurveValid(curve_key, a_.aero.cd_mach);
    PowerOnCurve();
    if (a_.aero.cd_mach.empty() && !r_.Has("aero.cd")) {
      try {
        a_.aero.cd_mach = GeometryDragCurve(a_);
      } catch (const std::runtime_error& e) {
        r_.Fail("aero.cd", std::string("no aero.cd and the geometry estimate failed: ") + e.what());
      }
      a_.aero.cd_source = DragSource::kGeometry;
    }
    for (auto& p : a_.aero.cd_mach) p[1] *= a_.aero.cd_scale;
    for (auto& p : a_.aero.cd_mach_power_on) p[1] *= a_.aero.cd_scale;
    if (r_.Has("aero.cd")) {
      a_.aero.cd = r_.Number("aero.cd");
      if (a_.aero.cd_mach.empty()) a_.aero.cd_source = DragSource::kConstant;
    } else {
      a_.aero.cd = a_.aero.cd_mach.front()[1];
    }
    r_.Positive("aero.cd", a_.aero.cd);
  }

  // The C_d keys that exclude each other.
  void DragKeysExclusive() {
    if (r_.Has("aero.cd_mach") && r_.Has("aero.cd_mach_file")) {
      r_.Fail("aero.cd_mach_file", "give aero.cd_mach or aero.cd_mach_file, not both");
    }
    if (r_.Has("aero.cd_added") &&
        (r_.Has("aero.cd") || r_.Has("aero.cd_mach") || r_.Has("aero.cd_mach_file"))) {
      r_.Fail("aero.cd_added", "adds to the geometry estimate: not with aero.cd or a curve");
    }
    if (r_.Has("aero.cd") && r_.Has("aero.cd_scale")) {
      r_.Fail("aero.cd_scale", "give aero.cd (the curve's first point) or aero.cd_scale, not both");
    }
  }

  // A given C_d(Mach) curve, inline or from its CSV file; returns the key that gave it.
  std::string DragCurve() {
    if (auto f = r_.OptString("aero.cd_mach_file")) {
      const std::string key = "aero.cd_mach_file";
      if (f->empty()) r_.Fail(key, "empty path");
      try {
        a_.aero.cd_mach = ReadDragCurveCsv(Beside(path_, *f));
      } catch (const std::runtime_error& e) {
        r_.Fail(key, e.what());
      }
      a_.aero.cd_source = DragSource::kCurve;
      return key;
    }
    a_.aero.cd_mach = r_.PointTable("aero.cd_mach", "Mach, C_d");
    if (!a_.aero.cd_mach.empty()) a_.aero.cd_source = DragSource::kCurve;
    return "aero.cd_mach";
  }

  // The power-on curve (aero.cd_mach_power_on or its _file), flown while the motor burns: beside
  // a given power-off curve only (its first C_d is the reference of both).
  void PowerOnCurve() {
    const bool inline_curve = r_.Has("aero.cd_mach_power_on");
    const bool file_curve = r_.Has("aero.cd_mach_power_on_file");
    if (inline_curve && file_curve) {
      r_.Fail("aero.cd_mach_power_on_file",
              "give aero.cd_mach_power_on or aero.cd_mach_power_on_file, not both");
    }
    std::string key = "aero.cd_mach_power_on";
    if (auto f = r_.OptString("aero.cd_mach_power_on_file")) {
      key = "aero.cd_mach_power_on_file";
      if (f->empty()) r_.Fail(key, "empty path");
      try {
        a_.aero.cd_mach_power_on = ReadDragCurveCsv(Beside(path_, *f));
      } catch (const std::runtime_error& e) {
        r_.Fail(key, e.what());
      }
    } else {
      a_.aero.cd_mach_power_on = r_.PointTable("aero.cd_mach_power_on", "Mach, C_d");
    }
    if (a_.aero.cd_mach_power_on.empty()) return;
    if (a_.aero.cd_mach.empty()) {
      r_.Fail(key, "needs the power-off curve beside it (aero.cd_mach or aero.cd_mach_file)");
    }
    DragCurveValid(key, a_.aero.cd_mach_power_on);
  }

  // C_d against Mach: Mach from >= 0 strictly increasing, C_d > 0.
  void DragCurveValid(const std::string& key, const std::vector<std::array<double, 2>>& curve) {
    for (std::size_t i = 0; i < curve.size(); ++i) {
      const auto& [mach, cd] = curve[i];
      const std::string at = "point " + std::to_string(i + 1) + ": ";
      if (!(mach >= 0.0)) r_.Fail(key, at + "Mach must be >= 0, got " + Num(mach));
      if (i > 0 && !(mach > curve[i - 1][0])) {
        r_.Fail(key, at + "Mach " + Num(mach) + " must be above the previous point's " +
                         Num(curve[i - 1][0]));
      }
      if (!(cd > 0.0)) r_.Fail(key, at + "C_d must be > 0, got " + Num(cd));
    }
  }

  // The centre of pressure, when given, lies inside the body.
  void Aerodynamics() {
    a_.aero.cp_m = r_.OptNumber("aero.cp_m");
    if (a_.aero.cp_m) WithinBody("aero.cp_m", *a_.aero.cp_m);
  }

  // Passive air brakes: a full (deployment, Mach, C_d) grid and a deployment schedule, both or
  // neither; reference_area_m2 and override_rocket_drag are read with the schema's rows.
  void AirBrakesOfFile() {
    const bool grid = r_.Has("air_brakes.cd");
    const bool schedule = r_.Has("air_brakes.schedule");
    if (!grid && !schedule) {
      for (const char* k : {"air_brakes.reference_area_m2", "air_brakes.override_rocket_drag"}) {
        if (r_.Has(k)) r_.Fail(k, "needs air_brakes.cd and air_brakes.schedule");
      }
      return;
    }
    if (!grid) r_.Fail("air_brakes.schedule", "needs air_brakes.cd (the brakes' C_d grid)");
    if (!schedule) r_.Fail("air_brakes.cd", "needs air_brakes.schedule (when they deploy)");
    AirBrakesParams& b = a_.air_brakes;
    const std::string cd_key = "air_brakes.cd";
    const toml::node* n = r_.Find(cd_key);
    const auto* rows = n->as_array();
    if (rows == nullptr) r_.Fail(cd_key, "expected an array of [deployment, Mach, C_d] rows");
    for (std::size_t i = 0; i < rows->size(); ++i) {
      const std::string at = "row " + std::to_string(i + 1) + ": ";
      const auto* row = rows->get(i)->as_array();
      if (row == nullptr || row->size() != 3)
        r_.Fail(cd_key, at + "expected [deployment, Mach, C_d]");
      std::array<double, 3> v{};
      for (std::size_t k = 0; k < 3; ++k) {
        const toml::node& e = *row->get(k);
        if (const auto* iv = e.as_integer()) {
          v[k] = static_cast<double>(iv->get());
        } else if (const auto* fv = e.as_floating_point()) {
          v[k] = fv->get();
        } else {
          r_.Fail(cd_key, at + "expected numbers [deployment, Mach, C_d]");
        }
        if (!std::isfinite(v[k])) r_.Fail(cd_key, at + "expected finite numbers");
      }
      if (v[0] < 0.0 || v[0] > 1.0) r_.Fail(cd_key, at + "deployment must be in [0, 1]");
      if (v[1] < 0.0) r_.Fail(cd_key, at + "Mach must be >= 0");
      if (!(v[2] > 0.0)) r_.Fail(cd_key, at + "C_d must be positive");
      b.cd.push_back(v);
    }
    std::vector<double> levels;
    std::vector<double> machs;
    for (const auto& v : b.cd) {
      levels.push_back(v[0]);
      machs.push_back(v[1]);
    }
    for (auto* axis : {&levels, &machs}) {
      std::sort(axis->begin(), axis->end());
      axis->erase(std::unique(axis->begin(), axis->end()), axis->end());
    }
    if (levels.size() < 2 || machs.size() < 2) {
      r_.Fail(cd_key, "needs at least two deployment levels and two Mach numbers");
    }
    std::set<std::pair<double, double>> seen;
    for (const auto& v : b.cd) {
      if (!seen.insert({v[0], v[1]}).second) {
        r_.Fail(cd_key,
                "repeats deployment " + FormatDouble(v[0]) + ", Mach " + FormatDouble(v[1]));
      }
    }
    if (seen.size() != levels.size() * machs.size()) {
      r_.Fail(cd_key, "not a full grid: " + std::to_string(levels.size()) +
                          " deployment levels x " + std::to_string(machs.size()) +
                          " Mach numbers need " + std::to_string(levels.size() * machs.size()) +
                          " rows, got " + std::to_string(seen.size()));
    }
    const std::string s_key = "air_brakes.schedule";
    b.schedule = r_.PointTable(s_key, "time_s, deployment");
    for (std::size_t i = 0; i < b.schedule.size(); ++i) {
      const std::string at = "point " + std::to_string(i + 1) + ": ";
      const auto& p = b.schedule[i];
      if (p[1] < 0.0 || p[1] > 1.0) r_.Fail(s_key, at + "deployment must be in [0, 1]");
      if (i == 0) continue;
      if (p[0] < b.schedule[i - 1][0]) r_.Fail(s_key, at + "times must not decrease");
      if (i >= 2 && p[0] == b.schedule[i - 2][0]) {
        r_.Fail(s_key, at + "a time may be given at most twice (a step)");
      }
    }
  }

  // The motor: --motor, else [motor] file relative to this file's directory; returns the motor
  // file's bytes.
  std::string Motor(const std::optional<std::filesystem::path>& motor_override) {
    std::filesystem::path motor_path;
    if (motor_override) {
      motor_path = *motor_override;
      a_.motor.file = motor_override->string();
      (void)r_.OptString("motor.file");  // still type-checked, though superseded
    } else {
      auto f = r_.OptString("motor.file");
      if (!f) {
        r_.Fail("motor.file", "missing required key (or give a motor file on the command line)");
      }
      if (f->empty()) r_.Fail("motor.file", "empty path");
      a_.motor.file = *f;
      motor_path = Beside(path_, *f);
    }
    std::string motor_bytes;
    try {
      a_.motor_data = LoadMotorFile(motor_path, motor_bytes);
    } catch (const std::runtime_error& e) {
      if (motor_override) throw;
      r_.Fail("motor.file", e.what());
    }
    ThrustCsvFiguresOfFile(motor_path, motor_override.has_value());
    MotorPosition();
    MotorFigures(!motor_override);
    return motor_bytes;
  }

  // A thrust-curve CSV motor states no masses: the airframe gives them (motor.propellant_mass_kg,
  // dry_mass_kg, length_m, casing_radius_m, burn_time_s). With a motor file that states its own
  // (.eng, .rse) the keys are refused; with a --motor of that kind they are type-checked and left.
  void ThrustCsvFiguresOfFile(const std::filesystem::path& motor_path, bool overridden) {
    static const char* const kKeys[] = {"motor.propellant_mass_kg", "motor.dry_mass_kg",
                                        "motor.length_m", "motor.burn_time_s"};
    MotorMountParams& m = a_.motor;
    m.propellant_mass_kg = r_.OptNumber("motor.propellant_mass_kg");
    m.dry_mass_kg = r_.OptNumber("motor.dry_mass_kg");
    m.length_m = r_.OptNumber("motor.length_m");
    m.burn_time_s = r_.OptNumber("motor.burn_time_s");
    if (!IsThrustCsv(motor_path)) {
      for (const char* key : kKeys) {
        if (r_.Has(key) && !overridden) {
          r_.Fail(key, "only with a thrust-curve CSV motor (" + m.file +
                           " states the motor's masses itself)");
        }
      }
      m.propellant_mass_kg.reset();
      m.dry_mass_kg.reset();
      m.length_m.reset();
      m.burn_time_s.reset();
      return;
    }
    const auto need = [&](const char* key, const std::optional<double>& v) {
      if (!v) {
        r_.Fail(key, "missing: " + m.file + " is a thrust-curve CSV, which states no masses");
      }
      return *v;
    };
    ThrustCsvFigures f;
    f.propellant_mass_kg = need("motor.propellant_mass_kg", m.propellant_mass_kg);
    r_.Positive("motor.propellant_mass_kg", f.propellant_mass_kg);
    f.dry_mass_kg = m.dry_mass_kg.value_or(0.0);
    if (!(f.dry_mass_kg >= 0.0)) r_.Fail("motor.dry_mass_kg", "must be >= 0");
    f.length_m = need("motor.length_m", m.length_m);
    r_.Positive("motor.length_m", f.length_m);
    const std::optional<double> radius = r_.OptNumber("motor.casing_radius_m");
    f.diameter_m = 2.0 * need("motor.casing_radius_m", radius);
    r_.Positive("motor.casing_radius_m", f.diameter_m);
    f.burn_time_s = m.burn_time_s;
    if (f.burn_time_s) {
      const double last = a_.motor_data.time_s.back();
      if (!(*f.burn_time_s > 0.0 && *f.burn_time_s <= last)) {
        r_.Fail("motor.burn_time_s", "must lie in (0, the curve's last time " + Num(last) +
                                         " s], got " + Num(*f.burn_time_s));
      }
    }
    try {
      a_.motor_data = ThrustCsvMotor(std::move(a_.motor_data), f);
    } catch (const std::runtime_error& e) {
      r_.Fail("motor.file", e.what());
    }
  }

  // The nozzle exit: aft of the nose tip by at least the motor's length, at most a motor length
  // past the aft end.
  void MotorPosition() {
    const double motor_length = a_.motor_data.length_m;
    a_.motor.position_m = r_.Number("motor.position_m");
    if (!(a_.motor.position_m > 0.0 && a_.motor.position_m <= length_ + motor_length)) {
      r_.Fail("motor.position_m", "nozzle exit station " + Num(a_.motor.position_m) +
                                      " m must lie in (0, body length + motor length = " +
                                      Num(length_ + motor_length) + "] m");
    }
    if (a_.motor.position_m - motor_length < 0.0) {
      r_.Fail("motor.position_m", "the motor (" + Num(motor_length) +
                                      " m long) would stick out of the nose: nozzle exit at " +
                                      Num(a_.motor.position_m) + " m");
    }
  }

  // With a motor from the command line, the airframe's motor.cg_from_nozzle_m, casing_radius_m and
  // exhaust_velocity_mps describe another motor: the new file's figures replace them (its centre of
  // mass when it gives one, else half its length; half its diameter; impulse over propellant mass).
  // The keys are still type-checked.
  void MotorFigures(bool own_motor) {
    const double motor_length = a_.motor_data.length_m;
    const double file_cg = a_.motor_data.cg_from_nozzle_m.value_or(motor_length / 2.0);
    a_.motor.cg_from_nozzle_m = r_.NumberOr("motor.cg_from_nozzle_m", file_cg);
    if (!own_motor) a_.motor.cg_from_nozzle_m = file_cg;
    if (!(a_.motor.cg_from_nozzle_m > 0.0 && a_.motor.cg_from_nozzle_m <= motor_length)) {
      r_.Fail("motor.cg_from_nozzle_m", "must lie in (0, motor length " + Num(motor_length) +
                                            "] m, got " + Num(a_.motor.cg_from_nozzle_m));
    }
    const double radius = a_.body.diameter_m / 2.0;
    a_.motor.casing_radius_m = r_.NumberOr("motor.casing_radius_m", a_.motor_data.diameter_m / 2.0);
    if (!own_motor) a_.motor.casing_radius_m = a_.motor_data.diameter_m / 2.0;
    r_.Positive("motor.casing_radius_m", a_.motor.casing_radius_m);
    if (a_.motor.casing_radius_m > radius) {
      r_.Fail("motor.casing_radius_m", "casing radius " + Num(a_.motor.casing_radius_m) +
                                           " m exceeds the body radius " + Num(radius) + " m");
    }
    a_.motor.exhaust_velocity_mps = r_.OptNumber("motor.exhaust_velocity_mps");
    if (!own_motor) a_.motor.exhaust_velocity_mps.reset();
    if (a_.motor.exhaust_velocity_mps) {
      r_.Positive("motor.exhaust_velocity_mps", *a_.motor.exhaust_velocity_mps);
    }
  }

  // The pivot aft of the centre of mass (or the gimbal steers the wrong way), the deadband below
  // the angle limit. Rail, recovery and site are schema rows only.
  void Gimbal() {
    const double motor_length = a_.motor_data.length_m;
    a_.gimbal.pivot_m = r_.Number("gimbal.pivot_m");
    if (!(a_.gimbal.pivot_m > a_.mass.cg_m && a_.gimbal.pivot_m <= length_ + motor_length)) {
      r_.Fail("gimbal.pivot_m", "pivot station " + Num(a_.gimbal.pivot_m) +
                                    " m must lie aft of the rocket's centre of mass (" +
                                    Num(a_.mass.cg_m) + " m), or the gimbal steers the wrong way");
    }
    if (a_.gimbal.deadband_deg >= a_.gimbal.max_angle_deg) {
      r_.Fail("gimbal.deadband_deg", "deadband " + Num(a_.gimbal.deadband_deg) +
                                         " deg is not below the angle limit " +
                                         Num(a_.gimbal.max_angle_deg) + " deg");
    }
  }

  // The least margins (MarginLimits's rules, checked here to name the key).
  void MarginLimitsOfFile() {
    using Figure = MarginLimits::Figure;
    const MarginLimits def;
    const auto read = [&](const char* key, Figure f) {
      const double v = r_.NumberOr(key, def.of(f));
      const std::string why = MarginLimits::Problem(f, v);
      if (!why.empty()) r_.Fail(key, why);
      return v;
    };
    const double gm = read("tuning.min_gain_margin_db", Figure::kGainDb);
    const double pm = read("tuning.min_phase_margin_deg", Figure::kPhaseDeg);
    const double dm = read("tuning.min_delay_margin_ticks", Figure::kDelayTicks);
    a_.margin_limits = MarginLimits(gm, pm, dm);
  }

  // The tuner's bounds; the integral limit is searched only when bounded.
  void Tuning() {
    r_.ReadRows(schema_.tuning, a_.tuning);
    r_.BelowNyquist("tuning.cutoff_hz", a_.tuning.cutoff_hz);
    a_.tuning.integral_limit = r_.OptBounds("tuning.integral_limit");
    MarginLimitsOfFile();
  }

  const Reader& r_;
  const std::filesystem::path& path_;
  const AirframeSchema& schema_;
  Airframe& a_;
  double length_ = 0.0;
};

}  // namespace

Airframe LoadAirframe(const std::filesystem::path& path, const std::vector<std::string>& sets,
                      const std::optional<std::filesystem::path>& motor_override) {
  const std::string text = ReadFile(path, kMaxConfigBytes, "an airframe file");
  const std::string file = path.string();
  toml::table root = ParseFile(path, text);
  Reader r(root, file, AirframeKeys());
  for (const auto& s : sets) r.ApplySet(s);
  r.RejectUnknown();

  Airframe a;
  a.source = file;
  const std::string motor_bytes = AirframeLoader(r, path, a).Load(motor_override);

  std::uint64_t h = HashWithSets(text, sets);
  h = Fnv1a64Update(h, std::string_view("\n--motor\n", 9));
  a.content_hash = HexHash(Fnv1a64Update(h, motor_bytes));
  return a;
}

}  // namespace tvc::tuner
