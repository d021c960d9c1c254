#include "tvc/tuner/formats/gains.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "tvc/core/vehicle.hpp"
#include "tvc/fw/filter.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/base/revision.hpp"

namespace tvc::tuner {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
float F(double v) { return static_cast<float>(v); }

double TrapezoidImpulse(const std::vector<double>& t, const std::vector<double>& f) {
  double impulse = 0.0;
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    impulse += 0.5 * (t[i + 1] - t[i]) * (f[i] + f[i + 1]);
  return impulse;
}

// Checks a firmware curve and copies it into the Config; `wt` and `wf` ("<file>:<line>: <key>")
// name the two arrays in messages.
void SetThrustCurve(fw::Config& c, const std::vector<double>& t, const std::vector<double>& f,
                    const std::string& wt, const std::string& wf) {
  const auto fail = [](const std::string& where, const std::string& what) {
    throw std::runtime_error(where + ": thrust curve: " + what);
  };
  if (t.size() != f.size()) {
    fail(wt, fmt::format("{} times but {} thrusts", t.size(), f.size()));
  }
  if (t.size() < 2 || t.size() > static_cast<std::size_t>(fw::kMaxThrustCurvePoints)) {
    fail(wt, fmt::format("{} points, expected 2 to {}", t.size(), fw::kMaxThrustCurvePoints));
  }
  if (t[0] != 0.0 || f[0] != 0.0) fail(wt, "must start at (0, 0)");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0 && !(t[i] > t[i - 1]))
      fail(wt, fmt::format("time [{}] = {} not after the one before", i, t[i]));
    if (!(t[i] <= 1000.0)) fail(wt, fmt::format("time [{}] = {} beyond 1000 s", i, t[i]));
    if (!(f[i] >= 0.0 && f[i] <= 1e6))
      fail(wf, fmt::format("thrust [{}] = {} must lie in [0, 1e6] N", i, f[i]));
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    c.thrust_curve_time_s[i] = F(t[i]);
    c.thrust_curve_n[i] = F(f[i]);
  }
  c.thrust_curve_count = static_cast<uint32_t>(t.size());
}

// The same for the drag curve: 1 to kMaxDragCurvePoints points, Mach from >= 0 increasing,
// ratios > 0.
void SetDragCurve(fw::Config& c, const std::vector<double>& mach, const std::vector<double>& ratio,
                  const std::string& wm, const std::string& wr) {
  const auto fail = [](const std::string& where, const std::string& what) {
    throw std::runtime_error(where + ": drag curve: " + what);
  };
  if (mach.size() != ratio.size()) {
    fail(wm, fmt::format("{} Mach numbers but {} ratios", mach.size(), ratio.size()));
  }
  if (mach.empty() || mach.size() > static_cast<std::size_t>(fw::kMaxDragCurvePoints)) {
    fail(wm, fmt::format("{} points, expected 1 to {}", mach.size(), fw::kMaxDragCurvePoints));
  }
  for (std::size_t i = 0; i < mach.size(); ++i) {
    if (!(mach[i] >= 0.0 && mach[i] <= 100.0) || (i > 0 && !(mach[i] > mach[i - 1])))
      fail(wm, fmt::format("Mach [{}] = {} not in [0, 100] and above the one before", i, mach[i]));
    if (!(ratio[i] > 0.0 && ratio[i] <= 100.0))
      fail(wr, fmt::format("ratio [{}] = {} must lie in (0, 100]", i, ratio[i]));
    c.drag_curve_mach[i] = F(mach[i]);
    c.drag_curve_ratio[i] = F(ratio[i]);
  }
  c.drag_curve_count = static_cast<uint32_t>(mach.size());
}

}  // namespace

FirmwareThrustCurve SimplifyThrustCurve(const std::vector<double>& time_s,
                                        const std::vector<double>& thrust_n, int max_points) {
  if (max_points < 2) throw std::runtime_error("thrust curve: max_points must be >= 2");
  if (time_s.size() != thrust_n.size() || time_s.size() < 2) {
    throw std::runtime_error("thrust curve: needs at least 2 (time, thrust) points");
  }
  FirmwareThrustCurve c;
  if (!(time_s[0] <= 0.0)) {
    c.time_s.push_back(0.0);
    c.thrust_n.push_back(0.0);
  }
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i]) || (i > 0 && !(time_s[i] > time_s[i - 1]))) {
      throw std::runtime_error(
          fmt::format("thrust curve: time [{}] = {} is not after the one before", i, time_s[i]));
    }
    if (!(thrust_n[i] >= 0.0) || !std::isfinite(thrust_n[i])) {
      throw std::runtime_error(
          fmt::format("thrust curve: thrust [{}] = {} is not >= 0", i, thrust_n[i]));
    }
    c.time_s.push_back(time_s[i]);
    // The flight computer's curve starts from rest at (0, 0); a file's thrust at t = 0 (a step at
    // ignition, e.g. 15.7 N of a 1.3 kN motor) becomes the ramp to its next point.
    c.thrust_n.push_back(i == 0 && time_s[0] <= 0.0 ? 0.0 : thrust_n[i]);
  }
  const double impulse = TrapezoidImpulse(c.time_s, c.thrust_n);
  auto& t = c.time_s;
  auto& f = c.thrust_n;
  // Removing interior point i changes the impulse by the signed area of the triangle
  // (i-1, i, i+1); drop the smallest |change| first (the lowest index on a tie: deterministic).
  const auto change = [&](std::size_t i) {
    const std::size_t a = i - 1, b = i + 1;
    return 0.5 * ((t[i] - t[a]) * (f[a] + f[i]) + (t[b] - t[i]) * (f[i] + f[b]) -
                  (t[b] - t[a]) * (f[a] + f[b]));
  };
  while (t.size() > static_cast<std::size_t>(max_points)) {
    std::size_t best = 1;
    double best_area = std::fabs(change(1));
    for (std::size_t i = 2; i + 1 < t.size(); ++i) {
      const double area = std::fabs(change(i));
      if (area < best_area) {
        best = i;
        best_area = area;
      }
    }
    t.erase(t.begin() + static_cast<std::ptrdiff_t>(best));
    f.erase(f.begin() + static_cast<std::ptrdiff_t>(best));
  }
  const double simplified = TrapezoidImpulse(t, f);
  if (simplified > 0.0 && std::fabs(simplified - impulse) > 1e-3 * impulse) {
    for (double& v : f) v *= impulse / simplified;
  }
  return c;
}

FirmwareThrustCurve FirmwareCurveForAirframe(const Airframe& a) {
  return SimplifyThrustCurve(a.motor_data.time_s, a.motor_data.thrust_n, fw::kMaxThrustCurvePoints);
}

Gains GainsFromHeader(const GainsHeader& h) {
  return {h.Number("kKp_per_s2"), h.Number("kKi_per_s3"), h.Number("kKd_per_s"),
          h.Number("kCutoff_hz")};
}

Gains GainsFromConfig(const fw::Config& c) {
  return {c.kp_per_s2, c.ki_per_s3, c.kd_per_s, c.cutoff_hz};
}

static void SetGains(fw::Config& c, const Gains& g) {
  c.kp_per_s2 = F(g.kp_per_s2);
  c.ki_per_s3 = F(g.ki_per_s3);
  c.kd_per_s = F(g.kd_per_s);
  c.cutoff_hz = F(g.cutoff_hz);
}

namespace {

// A header figure within [lo, hi] (open ends where `open_lo` / `open_hi`), else an error naming
// the file, line and key; `what` says what the figure is.
double Figure(const GainsHeader& h, const char* name, double lo, double hi, bool open_lo,
              bool open_hi, const char* what) {
  const double v = h.Number(name);
  const bool ok = (open_lo ? v > lo : v >= lo) && (open_hi ? v < hi : v <= hi);
  if (!ok) {
    throw std::runtime_error(fmt::format("{}: must lie in {}{}, {}{} ({}), got {}", h.Where(name),
                                         open_lo ? "(" : "[", FormatDouble(lo), FormatDouble(hi),
                                         open_hi ? ")" : "]", what, FormatDouble(v)));
  }
  return v;
}

}  // namespace

fw::Config ConfigFromHeader(const GainsHeader& h) {
  // Every figure is checked as strictly as the airframe file it came from (a header can be
  // edited by hand): signs, physical ranges, the filter below the Nyquist frequency. The ranges
  // also keep every value well inside the float range the firmware narrows it to.
  fw::Config c = fw::DefaultConfig();
  {
    // The provenance line the firmware prints at boot and writes at the top of each log.
    const auto text = [&](const char* name) {
      for (const auto& [n, v] : h.strings)
        if (n == name) return v;
      return std::string("unknown");
    };
    const std::string line = fmt::format(
        "tool={}; revision={}; airframe={}; scenario={}; objective={}", text("kProvenanceTool"),
        text("kProvenanceRevision"), text("kProvenanceAirframeHash"),
        text("kProvenanceScenarioHash"), text("kProvenanceObjective"));
    fw::SetProvenance(c, line.c_str());
  }
  const double rate = Figure(h, "kControlRate_hz", 10.0, 1000.0, false, false,
                             "the flight computer's loop rate in Hz");
  Gains g;
  g.kp_per_s2 = Figure(h, "kKp_per_s2", 0.0, 1e6, false, false, "1/s^2");
  g.ki_per_s3 = Figure(h, "kKi_per_s3", 0.0, 1e6, false, false, "1/s^3");
  g.kd_per_s = Figure(h, "kKd_per_s", 0.0, 1e4, false, false, "1/s");
  g.cutoff_hz = Figure(h, "kCutoff_hz", 0.0, rate / 2.0, true, true,
                       "Hz, below the Nyquist frequency, half the control rate");
  SetGains(c, g);
  c.control_rate_hz = F(rate);
  c.rocket_mass_kg = F(Figure(h, "kRocketMass_kg", 0.0, 1e4, true, false, "kg"));
  c.rocket_cg_m = F(Figure(h, "kRocketCg_m", 0.0, 100.0, true, false, "m from the nose tip"));
  c.rocket_inertia_transverse_kgm2 =
      F(Figure(h, "kRocketInertiaTransverse_kgm2", 0.0, 1e6, true, false, "kg m^2"));
  c.casing_mass_kg = F(Figure(h, "kCasingMass_kg", 0.0, 1e3, false, false, "kg"));
  c.propellant_mass_kg = F(Figure(h, "kPropellantMass_kg", 0.0, 1e3, false, false, "kg"));
  c.motor_cg_m = F(Figure(h, "kMotorCg_m", 0.0, 100.0, true, false, "m from the nose tip"));
  c.motor_length_m = F(Figure(h, "kMotorLength_m", 0.0, 10.0, true, false, "m"));
  const double casing_radius = Figure(h, "kCasingRadius_m", 0.0, 1.0, true, false, "m");
  c.casing_radius_m = F(casing_radius);
  c.propellant_radius_m = F(Figure(h, "kPropellantRadius_m", 0.0, casing_radius, true, false,
                                   "m, at most the casing radius"));
  const double cg = h.Number("kRocketCg_m");
  c.pivot_m = F(Figure(h, "kPivot_m", cg, 100.0, true, false,
                       "m from the nose tip, aft of the rocket's centre of mass kRocketCg_m, or "
                       "the gimbal steers the wrong way"));
  c.cd = F(Figure(h, "kCd", 0.0, 10.0, true, false, "a drag coefficient"));
  c.reference_area_m2 = F(Figure(h, "kReferenceArea_m2", 0.0, 10.0, true, false, "m^2"));
  c.exhaust_velocity_mps = F(Figure(h, "kExhaustVelocity_mps", 0.0, 1e4, true, false, "m/s"));
  c.max_gimbal_rad =
      F(Figure(h, "kMaxGimbal_deg", 0.0, 30.0, true, false, "deg, as an airframe's") * kDeg);
  c.servo_update_hz = F(Figure(h, "kServoUpdate_hz", 0.0, 1000.0, true, false,
                               "Hz, the servo PWM frame rate (gimbal.update_hz)"));
  c.site_elevation_m =
      F(Figure(h, "kSiteElevation_m", -500.0, 9000.0, false, false, "m, dry land on Earth"));
  c.main_altitude_m = F(Figure(h, "kMainAltitude_m", 0.0, 1e4, false, false, "m above the pad"));
  // The biquad is recorded for the reader; the flight software designs its own from the cutoff,
  // so coefficients that do not match it mean the header was edited inconsistently.
  const fw::BiquadCoefficients bq =
      fw::DesignButterworthLowPass(static_cast<float>(rate), static_cast<float>(g.cutoff_hz));
  const std::pair<const char*, double> coeffs[] = {{"kBiquadB0", bq.b0},
                                                   {"kBiquadB1", bq.b1},
                                                   {"kBiquadB2", bq.b2},
                                                   {"kBiquadA1", bq.a1},
                                                   {"kBiquadA2", bq.a2}};
  for (const auto& [name, want] : coeffs) {
    if (h.HasNumber(name) && !(std::fabs(h.Number(name) - want) <= 1e-5)) {
      throw std::runtime_error(fmt::format(
          "{}: {} does not match the Butterworth low-pass for kCutoff_hz {} at kControlRate_hz "
          "{} ({})",
          h.Where(name), FormatDouble(h.Number(name)), FormatDouble(g.cutoff_hz),
          FormatDouble(rate), FormatDouble(want)));
    }
  }
  const bool has_time = h.HasArray("kThrustCurveTime_s");
  if (has_time != h.HasArray("kThrustCurve_n")) {
    throw std::runtime_error((h.source.empty() ? std::string("gains header") : h.source) +
                             ": kThrustCurveTime_s and kThrustCurve_n come together");
  }
  if (has_time) {
    SetThrustCurve(c, h.Array("kThrustCurveTime_s"), h.Array("kThrustCurve_n"),
                   h.Where("kThrustCurveTime_s"), h.Where("kThrustCurve_n"));
  } else {
    c.thrust_curve_count = 0;
  }
  const bool has_mach = h.HasArray("kDragCurveMach");
  if (has_mach != h.HasArray("kDragCurveRatio")) {
    throw std::runtime_error((h.source.empty() ? std::string("gains header") : h.source) +
                             ": kDragCurveMach and kDragCurveRatio come together");
  }
  c.drag_curve_count = 0;
  if (has_mach) {
    SetDragCurve(c, h.Array("kDragCurveMach"), h.Array("kDragCurveRatio"),
                 h.Where("kDragCurveMach"), h.Where("kDragCurveRatio"));
  }
  return c;
}

fw::Config ConfigForAirframe(const Airframe& a, const Gains& g) {
  // Through the header the winner will be written as, so the configuration a candidate is scored
  // with is by construction the one the flashed firmware flies: one mapping of the figures.
  GainsHeader h = MakeGainsHeader(a, g, {});
  h.source = "airframe " + a.source;
  return ConfigFromHeader(h);
}

GainsHeader MakeGainsHeader(const Airframe& a, const Gains& g, const Provenance& p) {
  const Vehicle v = BuildVehicle(a);
  const fw::Config base = fw::DefaultConfig();
  const double rate = base.control_rate_hz;
  // The double-precision design, printed round-trip exact (the firmware redesigns in float).
  const fw::Biquad<double> bq = fw::DesignButterworth<double>(rate, g.cutoff_hz);
  GainsHeader h;
  h.comment_lines = {
      fmt::format("tool: tvc-tune {}, source revision {}", ToolVersion(), SourceRevision()),
      fmt::format("airframe: {} (hash {})", p.airframe, p.airframe_hash),
      fmt::format("scenario: {} (hash {})", p.scenario, p.scenario_hash),
      fmt::format("objective: {}, seed {}, {} training flights, {} validation flights", p.objective,
                  p.seed, p.training_flights, p.validation_flights),
      fmt::format("training score {:.4f} deg; validation score {:.4f} deg ({} failures); starting "
                  "gains' validation score {:.4f} deg",
                  p.training_score, p.validation_score, p.validation_failures,
                  p.start_validation_score),
      "Kp, Ki, Kd act on the tilt error (rad) and give a desired angular acceleration (rad/s^2);",
      "the biquad is the 2nd-order Butterworth low-pass at the cutoff for the control rate.",
  };
  for (const std::string& note : p.notes) h.comment_lines.push_back(note);
  auto num = [&](const char* name, double value) { h.numbers.emplace_back(name, value); };
  num("kKp_per_s2", g.kp_per_s2);
  num("kKi_per_s3", g.ki_per_s3);
  num("kKd_per_s", g.kd_per_s);
  num("kCutoff_hz", g.cutoff_hz);
  num("kControlRate_hz", rate);
  num("kBiquadB0", bq.b0);
  num("kBiquadB1", bq.b1);
  num("kBiquadB2", bq.b2);
  num("kBiquadA1", bq.a1);
  num("kBiquadA2", bq.a2);
  num("kRocketMass_kg", a.mass.mass_kg);
  num("kRocketCg_m", a.mass.cg_m);
  num("kRocketInertiaTransverse_kgm2", a.mass.inertia_transverse_kgm2);
  num("kCasingMass_kg", v.mass.casing_mass);
  num("kPropellantMass_kg", v.mass.propellant_mass);
  num("kMotorCg_m", v.mass.motor_cg_m);
  num("kMotorLength_m", v.mass.motor_length);
  num("kCasingRadius_m", v.mass.casing_radius);
  num("kPropellantRadius_m", v.mass.propellant_radius);
  num("kPivot_m", a.gimbal.pivot_m);
  num("kCd", a.aero.cd);
  num("kReferenceArea_m2", v.reference_area);
  num("kExhaustVelocity_mps", v.exhaust_velocity);
  num("kMaxGimbal_deg", a.gimbal.max_angle_deg);
  // The servo PWM rate: the airframe's gimbal.update_hz, the one figure the simulator's gimbal
  // model latches commands at and the firmware drives its servos at.
  num("kServoUpdate_hz", a.gimbal.update_hz);
  num("kSiteElevation_m", a.site.elevation_m);
  num("kMainAltitude_m", a.recovery.main_altitude_m);
  const FirmwareThrustCurve curve = FirmwareCurveForAirframe(a);
  h.arrays.emplace_back("kThrustCurveTime_s", curve.time_s);
  h.arrays.emplace_back("kThrustCurve_n", curve.thrust_n);
  // The drag curve as multipliers of kCd; one point (0, 1) when C_d is constant.
  std::vector<double> mach = {0.0};
  std::vector<double> ratio = {1.0};
  if (!a.aero.cd_mach.empty()) {
    if (a.aero.cd_mach.size() > static_cast<std::size_t>(fw::kMaxDragCurvePoints)) {
      throw std::runtime_error(
          fmt::format("{}: aero.cd_mach: {} points; the flight computer holds "
                      "at most {}",
                      a.source, a.aero.cd_mach.size(), fw::kMaxDragCurvePoints));
    }
    mach.clear();
    ratio.clear();
    for (const auto& [m, cd] : a.aero.cd_mach) {
      mach.push_back(m);
      ratio.push_back(cd / a.aero.cd_mach.front()[1]);
    }
  }
  h.arrays.emplace_back("kDragCurveMach", mach);
  h.arrays.emplace_back("kDragCurveRatio", ratio);
  auto str = [&](const char* name, std::string value) {
    h.strings.emplace_back(name, std::move(value));
  };
  str("kProvenanceTool", fmt::format("tvc-tune {}", ToolVersion()));
  str("kProvenanceRevision", SourceRevision());
  str("kProvenanceAirframeHash", p.airframe_hash);
  str("kProvenanceScenarioHash", p.scenario_hash);
  str("kProvenanceObjective", p.objective);
  num("kProvenanceSeed", static_cast<double>(p.seed));
  num("kProvenanceFlights", p.training_flights);
  num("kProvenanceTrainingScore", p.training_score);
  num("kProvenanceValidationScore", p.validation_score);
  return h;
}

std::string DefaultGainsHeaderPath() {
  const std::filesystem::path data = FindDataDir();
  return (data.parent_path() / "firmware" / "generated" / "tvc_gains.h").string();
}

std::string ReferenceGainsHeaderPath() {
  const std::filesystem::path data = FindDataDir();
  return (data.parent_path() / "firmware" / "reference" / "tvc_gains.h").string();
}

}  // namespace tvc::tuner
