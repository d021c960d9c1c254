// The tuned gains and the flight software's configuration to and from the generated header; see
// gains.hpp.
#include "tvc/tuner/formats/gains.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iterator>
#include <optional>
#include <stdexcept>

#include "tvc/fw/filter.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"

namespace tvc::tuner {

namespace {
float F(double v) { return static_cast<float>(v); }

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

const SearchBounds* Active(const SearchBounds& b) { return &b; }
[[maybe_unused]] const SearchBounds* Active(const std::optional<SearchBounds>& b) {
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
    fw::SetHeaderHash(c, h.file_hash.c_str());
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

std::string DefaultGainsHeaderPath() {
  const std::filesystem::path data = FindDataDir();
  return (data.parent_path() / "firmware" / "generated" / "tvc_gains.h").string();
}

std::string ReferenceGainsHeaderPath() {
  const std::filesystem::path data = FindDataDir();
  return (data.parent_path() / "firmware" / "reference" / "tvc_gains.h").string();
}

}  // namespace tvc::tuner
