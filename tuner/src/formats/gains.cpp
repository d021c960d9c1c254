#include "tvc/tuner/formats/gains.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>

#include "tvc/core/vehicle.hpp"
#include "tvc/fw/filter.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/base/revision.hpp"
#include "tvc/tuner/formats/config_files.hpp"

namespace tvc::tuner {

namespace {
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

namespace {

const std::array<double, 2>* Active(const std::array<double, 2>& b) { return &b; }
[[maybe_unused]] const std::array<double, 2>* Active(
    const std::optional<std::array<double, 2>>& b) {
  return b ? &*b : nullptr;
}

}  // namespace

#define TVC_TUNER_FIGURE(member, name, label, unit, scale, lo, hi, what, optional, fallback, \
                         tuning)                                                             \
  HeaderFigure{#member, #name, label,    unit,    &fw::Config::member, scale, fw::lo,        \
               fw::hi,  what,  optional, fallback},
#define TVC_TUNER_TUNED(member, name, label, unit, scale, lo, hi, what, optional, fallback,        \
                        tuning)                                                                    \
  TunedFigure{TVC_TUNER_FIGURE(member, name, label, unit, scale, lo, hi, what, optional, fallback, \
                               tuning) &                                                           \
                  Gains::member,                                                                   \
              "tuning." #tuning, [](const TuningBounds& b) { return Active(b.tuning); }},
const TunedFigure kTunedFigures[] = {TVC_FW_TUNED_FIGURES(TVC_TUNER_TUNED)};
const std::size_t kTunedFigureCount = std::size(kTunedFigures);
const HeaderFigure kLoopFigures[] = {TVC_FW_LOOP_FIGURES(TVC_TUNER_FIGURE)};
const std::size_t kLoopFigureCount = std::size(kLoopFigures);
const HeaderFigure kVehicleFigures[] = {TVC_FW_VEHICLE_FIGURES(TVC_TUNER_FIGURE)};
const std::size_t kVehicleFigureCount = std::size(kVehicleFigures);
#undef TVC_TUNER_TUNED
#undef TVC_TUNER_FIGURE

std::vector<const TunedFigure*> SearchedFigures(const TuningBounds& bounds) {
  std::vector<const TunedFigure*> out;
  for (std::size_t i = 0; i < kTunedFigureCount; ++i)
    if (kTunedFigures[i].bounds(bounds) != nullptr) out.push_back(&kTunedFigures[i]);
  return out;
}

namespace {

// Every figure of the table, the loop's first (the cutoff's bound is read from the rate), then
// the tuned ones, then the vehicle's: the order of the checks.
std::vector<const HeaderFigure*> AllFigures() {
  std::vector<const HeaderFigure*> all;
  for (std::size_t i = 0; i < kLoopFigureCount; ++i) all.push_back(&kLoopFigures[i]);
  for (std::size_t i = 0; i < kTunedFigureCount; ++i) all.push_back(&kTunedFigures[i].figure);
  for (std::size_t i = 0; i < kVehicleFigureCount; ++i) all.push_back(&kVehicleFigures[i]);
  return all;
}

const HeaderFigure& FindFigure(std::string_view name) {
  for (const HeaderFigure* f : AllFigures())
    if (name == f->name) return *f;
  throw std::logic_error("config_table.hpp: no figure " + std::string(name));
}

// `v` within the figure's range, else an error "<where>: must lie in [lo, hi] (what), got v";
// `value_of` gives the figure a bound is a multiple of.
template <class ValueOf>
void CheckFigure(const HeaderFigure& f, double v, const std::string& where,
                 const ValueOf& value_of) {
  const auto end = [&](const fw::FigureBound& b) {
    return b.times == nullptr ? b.value : b.value * value_of(b.times);
  };
  const double lo = end(f.lo);
  const double hi = end(f.hi);
  const bool ok = (f.lo.open ? v > lo : v >= lo) && (f.hi.open ? v < hi : v <= hi);
  if (!ok) {
    throw std::runtime_error(fmt::format("{}: must lie in {}{}, {}{} ({}), got {}", where,
                                         f.lo.open ? "(" : "[", FormatDouble(lo), FormatDouble(hi),
                                         f.hi.open ? ")" : "]", f.what, FormatDouble(v)));
  }
}

// A header's figure, its fallback when optional and left out.
double HeaderValue(const GainsHeader& h, const HeaderFigure& f) {
  return f.optional && !h.HasNumber(f.name) ? f.fallback : h.Number(f.name);
}

}  // namespace

Gains GainsFromHeader(const GainsHeader& h) {
  Gains g;
  for (std::size_t i = 0; i < kTunedFigureCount; ++i)
    g.*kTunedFigures[i].gain = HeaderValue(h, kTunedFigures[i].figure);
  return g;
}

Gains GainsFromConfig(const fw::Config& c) {
  Gains g;
  for (std::size_t i = 0; i < kTunedFigureCount; ++i) {
    const HeaderFigure& f = kTunedFigures[i].figure;
    g.*kTunedFigures[i].gain = static_cast<double>(c.*f.config) / f.scale;
  }
  return g;
}

fw::Config WithGains(const fw::Config& config, const Gains& g, const std::string& source) {
  const auto value_of = [&](const char* name) {
    const HeaderFigure& f = FindFigure(name);
    return static_cast<double>(config.*f.config) / f.scale;
  };
  fw::Config c = config;
  for (std::size_t i = 0; i < kTunedFigureCount; ++i) {
    const HeaderFigure& f = kTunedFigures[i].figure;
    const double v = g.*kTunedFigures[i].gain;
    CheckFigure(f, v, source + ": " + f.name, value_of);
    c.*f.config = F(v * f.scale);
  }
  return c;
}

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
  const auto value_of = [&](const char* name) { return HeaderValue(h, FindFigure(name)); };
  for (const HeaderFigure* f : AllFigures()) {
    const double v = HeaderValue(h, *f);
    CheckFigure(*f, v, h.Where(f->name), value_of);
    c.*f->config = F(v * f->scale);
  }
  const double rate = h.Number("kControlRate_hz");
  const double cutoff = h.Number("kCutoff_hz");
  // The biquad is recorded for the reader; the flight software designs its own from the cutoff,
  // so coefficients that do not match it mean the header was edited inconsistently.
  const fw::BiquadCoefficients bq =
      fw::DesignButterworthLowPass(static_cast<float>(rate), static_cast<float>(cutoff));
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
          h.Where(name), FormatDouble(h.Number(name)), FormatDouble(cutoff), FormatDouble(rate),
          FormatDouble(want)));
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
  // The writer's figures through the reader's checks and narrowing: the one mapping of the
  // figures (the table), so the configuration is the one the flashed firmware would fly. The
  // tuner makes it once per run and scores each candidate through WithGains.
  GainsHeader h = MakeGainsHeader(a, g, {});
  h.source = "airframe " + a.source;
  return ConfigFromHeader(h);
}

namespace {

// The loop's and the vehicle's figures of the table, named as in the header, in its units:
// where each comes from. A figure the table gains and this leaves out stays NaN, which the
// writer refuses (FormatGainsHeader: not finite).
struct AirframeFigures {
#define TVC_TUNER_SOURCE(member, name, label, unit, scale, lo, hi, what, optional, fallback, \
                         tuning)                                                             \
  double name = std::numeric_limits<double>::quiet_NaN();
  TVC_FW_LOOP_FIGURES(TVC_TUNER_SOURCE)
  TVC_FW_VEHICLE_FIGURES(TVC_TUNER_SOURCE)
#undef TVC_TUNER_SOURCE
};

AirframeFigures FiguresFor(const Airframe& a) {
  const Vehicle v = BuildVehicle(a);
  AirframeFigures f;
  f.kControlRate_hz = fw::DefaultConfig().control_rate_hz;  // the flight software's own
  f.kRocketMass_kg = a.mass.mass_kg;
  f.kRocketCg_m = a.mass.cg_m;
  f.kRocketInertiaTransverse_kgm2 = a.mass.inertia_transverse_kgm2;
  f.kCasingMass_kg = v.mass.casing_mass;
  f.kPropellantMass_kg = v.mass.propellant_mass;
  f.kMotorCg_m = v.mass.motor_cg_m;
  f.kMotorLength_m = v.mass.motor_length;
  f.kCasingRadius_m = v.mass.casing_radius;
  f.kPropellantRadius_m = v.mass.propellant_radius;
  f.kPivot_m = a.gimbal.pivot_m;
  f.kCd = a.aero.cd;
  f.kReferenceArea_m2 = v.reference_area;
  f.kExhaustVelocity_mps = v.exhaust_velocity;
  f.kMaxGimbal_deg = a.gimbal.max_angle_deg;
  // The servo PWM rate: the airframe's gimbal.update_hz, the one figure the simulator's gimbal
  // model latches commands at and the firmware drives its servos at.
  f.kServoUpdate_hz = a.gimbal.update_hz;
  f.kSiteElevation_m = a.site.elevation_m;
  f.kMainAltitude_m = a.recovery.main_altitude_m;
  return f;
}

}  // namespace

GainsHeader MakeGainsHeader(const Airframe& a, const Gains& g, const Provenance& p) {
  const AirframeFigures f = FiguresFor(a);
  // The double-precision design, printed round-trip exact (the firmware redesigns in float).
  const fw::Biquad<double> bq = fw::DesignButterworth<double>(f.kControlRate_hz, g.cutoff_hz);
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
  // The table's order: the tuned figures (an optional one only when not at its fallback), the
  // loop's, the biquad, the vehicle's.
  for (std::size_t i = 0; i < kTunedFigureCount; ++i) {
    const TunedFigure& t = kTunedFigures[i];
    if (!t.figure.optional || g.*t.gain != t.figure.fallback) num(t.figure.name, g.*t.gain);
  }
#define TVC_TUNER_WRITE(member, name, label, unit, scale, lo, hi, what, optional, fallback, \
                        tuning)                                                             \
  num(#name, f.name);
  TVC_FW_LOOP_FIGURES(TVC_TUNER_WRITE)
  num("kBiquadB0", bq.b0);
  num("kBiquadB1", bq.b1);
  num("kBiquadB2", bq.b2);
  num("kBiquadA1", bq.a1);
  num("kBiquadA2", bq.a2);
  TVC_FW_VEHICLE_FIGURES(TVC_TUNER_WRITE)
#undef TVC_TUNER_WRITE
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
