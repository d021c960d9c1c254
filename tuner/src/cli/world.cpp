#include "tvc/tuner/cli/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "tvc/core/math.hpp"
#include "tvc/core/physics_step.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

World LoadWorld(const WorldArgs& args) {
  World w;
  const std::filesystem::path airframe = AirframePathOrDefault(args.airframe);
  const std::filesystem::path scenario = ScenarioPathOrDefault(args.scenario);
  std::optional<std::filesystem::path> motor;
  if (args.motor) motor = *args.motor;
  w.airframe = LoadAirframe(airframe, args.sets, motor);
  w.scenario = LoadScenario(scenario, args.scenario_sets);
  if (args.nominal) w.scenario.nominal = true;
  w.airframe_path = airframe.string();
  w.scenario_path = scenario.string();
  return w;
}

GainsHeader LoadGainsHeader(const std::optional<std::string>& given, std::string* path) {
  const std::string p = given ? *given : DefaultGainsHeaderPath();
  if (path) *path = p;
  return ReadGainsHeader(p);
}

namespace {

bool IsHexHash(const std::string& s) {
  return s.size() == 16 &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isxdigit(c) != 0; });
}

bool Same(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

bool SameArray(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k)
    if (!Same(a[k], b[k])) return false;
  return true;
}

}  // namespace

std::vector<std::string> HeaderMismatchWarnings(const GainsHeader& header,
                                                const std::string& header_path,
                                                const World& world) {
  std::vector<std::string> warnings;
  auto hash_of = [&](const char* name) -> std::string {
    for (const auto& [k, v] : header.strings)
      if (k == name) return v;
    return {};
  };
  const std::string airframe_hash = hash_of("kProvenanceAirframeHash");
  if (IsHexHash(airframe_hash) && airframe_hash != world.airframe.content_hash) {
    warnings.push_back(fmt::format(
        "{} was tuned for another airframe or motor (hash {}) than the one flown ({}, hash {})",
        header_path, airframe_hash, world.airframe_path, world.airframe.content_hash));
  }
  const std::string scenario_hash = hash_of("kProvenanceScenarioHash");
  if (IsHexHash(scenario_hash) && scenario_hash != world.scenario.content_hash) {
    warnings.push_back(
        fmt::format("{} was tuned on another scenario (hash {}) than the one flown ({}, hash {})",
                    header_path, scenario_hash, world.scenario_path, world.scenario.content_hash));
  }

  // The estimator's figures: what the loaded airframe would give against what the header carries.
  const GainsHeader expected = MakeGainsHeader(world.airframe, GainsFromHeader(header), {});
  static constexpr const char* kMotorFigures[] = {
      "kCasingMass_kg",  "kPropellantMass_kg",  "kMotorCg_m",          "kMotorLength_m",
      "kCasingRadius_m", "kPropellantRadius_m", "kExhaustVelocity_mps"};
  auto is_motor = [](const std::string& name) {
    return std::any_of(std::begin(kMotorFigures), std::end(kMotorFigures),
                       [&](const char* m) { return name == m; });
  };
  std::vector<std::string> airframe_diffs, motor_diffs;
  for (std::size_t i = 0; i < kVehicleFigureCount; ++i) {
    const HeaderFigure& figure = kVehicleFigures[i];
    const std::string name = figure.name;
    // An optional figure a header leaves out is its fallback (config_table.hpp).
    auto value_in = [&](const GainsHeader& g) {
      return figure.optional && !g.HasNumber(name) ? figure.fallback : g.Number(name);
    };
    const double value = value_in(expected);
    std::string text;
    if (!figure.optional && !header.HasNumber(name)) {
      text = fmt::format("{} missing in the header ({:.6g} flown)", name, value);
    } else if (const double h = value_in(header); !Same(h, value)) {
      text = fmt::format("{} {:.6g} in the header, {:.6g} flown", name, h, value);
    } else {
      continue;
    }
    (is_motor(name) ? motor_diffs : airframe_diffs).push_back(std::move(text));
  }
  const auto& t = expected.Array("kThrustCurveTime_s");
  const auto& f = expected.Array("kThrustCurve_n");
  if (!header.HasArray("kThrustCurveTime_s") || !header.HasArray("kThrustCurve_n")) {
    motor_diffs.push_back("no thrust curve in the header");
  } else if (const auto& ht = header.Array("kThrustCurveTime_s"),
             &hf = header.Array("kThrustCurve_n");
             !SameArray(ht, t) || !SameArray(hf, f)) {
    motor_diffs.push_back(fmt::format(
        "thrust curve {:.1f} N s over {:.2f} s in the header, {:.1f} N s over {:.2f} s flown",
        TrapezoidImpulse(ht, hf), ht.empty() ? 0.0 : ht.back(), TrapezoidImpulse(t, f), t.back()));
  }
  if (header.HasArray("kDragCurveMach") && header.HasArray("kDragCurveRatio") &&
      (!SameArray(header.Array("kDragCurveMach"), expected.Array("kDragCurveMach")) ||
       !SameArray(header.Array("kDragCurveRatio"), expected.Array("kDragCurveRatio")))) {
    airframe_diffs.push_back("drag curve (kDragCurveMach, kDragCurveRatio)");
  }
  auto join = [](const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& i : items) out += (out.empty() ? "" : "; ") + i;
    return out;
  };
  const char* consequence =
      "the flight computer's estimator flies with the header's figures, as a firmware flashed "
      "with it would";
  if (!motor_diffs.empty()) {
    warnings.push_back(
        fmt::format("{} was generated for other motor figures than those flown ({}): "
                    "{}; {}",
                    header_path, world.airframe.motor.file, join(motor_diffs), consequence));
  }
  if (!airframe_diffs.empty()) {
    warnings.push_back(
        fmt::format("{} was generated for other airframe figures than those "
                    "flown ({}): {}; {}",
                    header_path, world.airframe_path, join(airframe_diffs), consequence));
  }
  return warnings;
}

void PrintWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::fprintf(stderr, "tvc-tune: warning: %s\n", w.c_str());
}

FlownHeader LoadFlownHeader(const std::optional<std::string>& gains, const World& world,
                            bool control) {
  FlownHeader f;
  f.header = LoadGainsHeader(gains, &f.path);
  f.warnings = HeaderMismatchWarnings(f.header, f.path, world);
  PrintWarnings(f.warnings);
  f.config = ConfigFromHeader(f.header);
  f.config.control_enabled = control;
  return f;
}

fw::Config LoadFlownConfig(const std::optional<std::string>& gains, bool control) {
  fw::Config config = ConfigFromHeader(LoadGainsHeader(gains, nullptr));
  config.control_enabled = control;
  return config;
}

Json FlightReport(std::string_view command, const World& world, const FlownHeader& flown) {
  Json report = Json::object();
  report["command"] = command;
  report["airframe"] = world.airframe_path;
  report["scenario"] = world.scenario_path;
  report["gains_header"] = flown.path;
  report["gains"] = GainsJson(GainsFromConfig(flown.config));
  report["header_warnings"] = flown.warnings;
  report["control"] = flown.config.control_enabled;
  return report;
}

StopAt ParseStop(const std::string& stop) {
  if (stop == "apogee") return StopAt::kApogee;
  if (stop == "landing") return StopAt::kLanding;
  throw std::runtime_error("--stop: expected apogee or landing, got '" + stop + "'");
}

SilOptions MakeSilOptions(const WorldArgs& args, StopAt stop) {
  SilOptions o;
  if (args.step_s != 0.0) {
    if (!IsValidPhysicsStep(args.step_s))
      throw std::runtime_error("--step " + FormatDouble(args.step_s) +
                               ": the physics step must lie in (0, 0.01] s and divide the 0.01 s "
                               "control tick");
    o.step_s = args.step_s;
  }
  o.stop = stop;
  return o;
}

}  // namespace tvc::tuner
