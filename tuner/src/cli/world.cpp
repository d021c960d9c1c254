#include "tvc/tuner/cli/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "tvc/core/math.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/formats/gains.hpp"

namespace tvc::tuner {

double BearingDeg(double x_east_m, double y_north_m) {
  if (x_east_m == 0.0 && y_north_m == 0.0) return 0.0;
  const double deg = std::atan2(x_east_m, y_north_m) * 180.0 / kPi;
  return deg < 0.0 ? deg + 360.0 : deg;
}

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

// Total impulse of a piecewise-linear curve (trapezoids).
double Impulse(const std::vector<double>& t, const std::vector<double>& f) {
  double sum = 0.0;
  for (size_t k = 1; k < t.size() && k < f.size(); ++k)
    sum += 0.5 * (f[k] + f[k - 1]) * (t[k] - t[k - 1]);
  return sum;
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
    const std::string name = kVehicleFigures[i].name;
    const double value = expected.Number(name);
    std::string text;
    if (!header.HasNumber(name)) {
      text = fmt::format("{} missing in the header ({:.6g} flown)", name, value);
    } else if (const double h = header.Number(name); !Same(h, value)) {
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
        Impulse(ht, hf), ht.empty() ? 0.0 : ht.back(), Impulse(t, f), t.back()));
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

bool IsValidStep(double step_s) {
  if (!std::isfinite(step_s) || !(step_s > 0.0) || step_s > 0.01) return false;
  const double ratio = 0.01 / step_s;
  return ratio <= 1000.0 && std::abs(ratio - std::round(ratio)) <= 1e-9 * ratio;
}

SilOptions MakeSilOptions(const WorldArgs& args, StopAt stop) {
  SilOptions o;
  if (args.step_s != 0.0) {
    if (!IsValidStep(args.step_s))
      throw std::runtime_error("--step " + FormatDouble(args.step_s) +
                               ": the physics step must lie in (0, 0.01] s and divide the 0.01 s "
                               "control tick");
    o.step_s = args.step_s;
  }
  o.stop = stop;
  return o;
}

namespace {

// A point on the ground: East and North of the pad, and its distance and bearing from the pad.
Json GroundPointJson(double x_east_m, double y_north_m) {
  Json p = Json::object();
  p["x_m"] = x_east_m;
  p["y_m"] = y_north_m;
  p["distance_m"] = std::hypot(x_east_m, y_north_m);
  p["bearing_deg"] = BearingDeg(x_east_m, y_north_m);
  return p;
}

}  // namespace

void AddMetricsJson(Json& j, const FlightMetrics& m) {
  j["apogee_m"] = m.apogee_m;
  j["t_apogee_s"] = m.t_apogee_s;
  j["max_speed_mps"] = m.max_speed_mps;
  j["burnout_speed_mps"] = m.burnout_speed_mps;
  j["rail_exit_speed_mps"] = m.rail_exit_speed_mps;
  j["max_mach"] = m.max_mach;
  j["max_dynamic_pressure_pa"] = m.max_dynamic_pressure_pa;
  Json margin = Json::object();
  margin["liftoff"] = m.static_margin_liftoff_cal;
  margin["burnout"] = m.static_margin_burnout_cal;
  j["static_margin_cal"] = std::move(margin);
  j["tilt_rms_deg"] = m.tilt_rms_deg;
  j["tilt_max_deg"] = m.tilt_max_deg;
  j["gimbal_saturated_fraction"] = m.gimbal_saturated_fraction;
  j["gimbal_saturated_time_s"] = m.gimbal_saturated_time_s;
  j["gimbal_rate_rms_dps"] = m.gimbal_rate_rms_dps;
  j["drift_at_apogee_m"] = m.drift_at_apogee_m;
  j["landing_speed_mps"] = m.landed ? Json(m.landing_speed_mps) : Json();
  j["landing"] = m.landed ? GroundPointJson(m.landing_x_m, m.landing_y_m) : Json();
  j["flight_time_s"] = m.flight_time_s;
  j["finite"] = m.finite;
  j["loss_of_control"] = m.loss_of_control;
  j["pyro_fault"] = m.pyro_fault;
  j["no_liftoff"] = m.no_liftoff;
  j["failed"] = m.failed();
  Json events = Json::array();
  for (int i = 0; i < m.event_count; ++i) {
    const FlightEvent& e = m.events[static_cast<size_t>(i)];
    Json ev = Json::object();
    ev["state"] = e.name;
    ev["t_s"] = e.t_s;
    ev["altitude_m"] = e.altitude_m;
    events.push_back(std::move(ev));
  }
  j["events"] = std::move(events);
}

Json StatJson(const Stat& s) {
  Json j = Json::object();
  j["mean"] = s.mean;
  j["median"] = s.median;
  j["p95"] = s.p95;
  j["max"] = s.max;
  return j;
}

Json LandingJson(const LandingDispersion& d) {
  if (d.count == 0) return nullptr;
  Json j = Json::object();
  j["landed"] = d.count;
  j["mean"] = GroundPointJson(d.mean_x_m, d.mean_y_m);
  j["sigma_x_m"] = d.sigma_x_m;
  j["sigma_y_m"] = d.sigma_y_m;
  j["correlation"] = d.correlation;
  Json ellipses = Json::array();
  for (int k = 1; k <= 3; ++k) {
    Json el = Json::object();
    el["sigma"] = k;
    el["semi_major_m"] = k * d.major_sigma_m;
    el["semi_minor_m"] = k * d.minor_sigma_m;
    el["azimuth_deg"] = d.azimuth_deg;
    el["normal_fraction"] = 1.0 - std::exp(-0.5 * k * k);
    el["inside_fraction"] = d.inside_fraction[static_cast<size_t>(k - 1)];
    ellipses.push_back(std::move(el));
  }
  j["ellipses"] = std::move(ellipses);
  j["distance_from_pad_m"] = StatJson(d.distance_m);
  return j;
}

Json EvaluationJson(const Evaluation& e) {
  Json j = Json::object();
  j["flights"] = e.flights;
  j["failures"] = e.failures;
  j["loss_of_control"] = e.loss_of_control;
  j["non_finite"] = e.non_finite;
  j["no_liftoff"] = e.no_liftoff;
  j["pyro_faults"] = e.pyro_faults;
  for (const SummarisedFigure& f : kSummarisedFigures) j[f.key] = StatJson(e.*f.stat);
  j["landing"] = LandingJson(e.landing);
  return j;
}

Json FaultOutcomesJson(const FaultOutcomes& o) {
  Json j = Json::object();
  j["flights"] = o.flights;
  for (const char* which : {"drogue", "main"}) {
    const std::array<int, 5>& a = std::string(which) == "drogue" ? o.drogue : o.main;
    Json d = Json::object();
    for (Deployment k : {Deployment::kOnTime, Deployment::kEarly, Deployment::kLate,
                         Deployment::kMissed, Deployment::kNotJudged})
      d[DeploymentName(k)] = a[static_cast<size_t>(k)];
    j[which] = std::move(d);
  }
  j["loss_of_control"] = o.loss_of_control;
  j["pyro_on_pad"] = o.pyro_on_pad;
  j["non_finite"] = o.non_finite;
  return j;
}

Json FaultStatisticsJson(const FaultStatistics& s) {
  Json kinds = Json::object();
  for (int k = 0; k < kFaultKindCount; ++k) {
    const FaultOutcomes& o = s.kinds[static_cast<size_t>(k)];
    if (o.flights > 0) kinds[FaultName(static_cast<FaultKind>(k))] = FaultOutcomesJson(o);
  }
  Json j = Json::object();
  j["kinds"] = std::move(kinds);
  j["baro_only"] = FaultOutcomesJson(s.baro_only);
  j["imu_only"] = FaultOutcomesJson(s.imu_only);
  j["any_fault"] = FaultOutcomesJson(s.faulted);
  j["no_fault"] = FaultOutcomesJson(s.clean);
  return j;
}

Json GainsJson(const Gains& g) {
  // As the header carries them: an optional figure at its fallback is left out.
  Json j = Json::object();
  for (std::size_t i = 0; i < kTunedFigureCount; ++i) {
    const TunedFigure& t = kTunedFigures[i];
    if (!t.figure.optional || g.*t.gain != t.figure.fallback) j[t.figure.member] = g.*t.gain;
  }
  return j;
}

std::string TruthCsv(const std::vector<TruthRow>& rows) {
  CsvWriter csv({"time_s",
                 "x_m",
                 "y_m",
                 "z_m",
                 "vx_mps",
                 "vy_mps",
                 "vz_mps",
                 "q_w",
                 "q_x",
                 "q_y",
                 "q_z",
                 "wx_radps",
                 "wy_radps",
                 "wz_radps",
                 "mass_kg",
                 "thrust_n",
                 "alpha_deg",
                 "mach",
                 "tilt_deg",
                 "gimbal_cmd_x_rad",
                 "gimbal_cmd_y_rad",
                 "gimbal_x_rad",
                 "gimbal_y_rad",
                 "wind_x_mps",
                 "wind_y_mps",
                 "wind_z_mps",
                 "state"});
  for (const TruthRow& r : rows) {
    csv.AddRow({r.t_s,          r.p_W[0],           r.p_W[1],
                r.p_W[2],       r.v_W[0],           r.v_W[1],
                r.v_W[2],       r.q_WB[0],          r.q_WB[1],
                r.q_WB[2],      r.q_WB[3],          r.w_B[0],
                r.w_B[1],       r.w_B[2],           r.mass_kg,
                r.thrust_n,     r.alpha_deg,        r.mach,
                r.tilt_deg,     r.gimbal_cmd_x_rad, r.gimbal_cmd_y_rad,
                r.gimbal_x_rad, r.gimbal_y_rad,     r.wind_W[0],
                r.wind_W[1],    r.wind_W[2],        static_cast<double>(r.state)});
  }
  return csv.str();
}

std::string FlightsCsv(const FlightSet& set, const std::vector<FlightMetrics>& flights) {
  std::vector<std::string> columns{"flight"};
  for (const SummarisedFigure& f : kSummarisedFigures) columns.emplace_back(f.key);
  for (const char* c : {"failed", "landing_x_m", "landing_y_m", "landing_distance_m",
                        "landing_speed_mps", "faults", "drogue", "main"})
    columns.emplace_back(c);
  CsvWriter csv(std::move(columns));
  const double nan = std::nan("");
  std::vector<double> row;
  for (size_t k = 0; k < flights.size(); ++k) {
    const FlightMetrics& m = flights[k];
    row.assign({static_cast<double>(set.indices[k])});
    for (const SummarisedFigure& f : kSummarisedFigures) row.push_back(m.*f.flight);
    row.insert(row.end(), {m.failed() ? 1.0 : 0.0, m.landed ? m.landing_x_m : nan,
                           m.landed ? m.landing_y_m : nan,
                           m.landed ? std::hypot(m.landing_x_m, m.landing_y_m) : nan,
                           m.landed ? m.landing_speed_mps : nan, static_cast<double>(m.faults),
                           static_cast<double>(m.drogue), static_cast<double>(m.main)});
    csv.AddRow(row);
  }
  return csv.str();
}

}  // namespace tvc::tuner
