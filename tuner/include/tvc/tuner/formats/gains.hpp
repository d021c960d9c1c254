// The tuned values and the flight software's configuration, to and from the generated header
// that carries both to the firmware build (docs/FORMATS.md, "Generated header").
//
// Every figure the header carries is an entry of the one table firmware/include/tvc/fw/
// config_table.hpp; the reader, the writer, the checks and the tuned variables below expand it.
// Ways to make a tvc::fw::Config:
//   - ConfigFromHeader: what a firmware built with that header flies with (its gains and the
//     vehicle figures it was generated with). `tvc-tune sim` and `evaluate` use it.
//   - ConfigForAirframe (formats/airframe_header.hpp): gains with the vehicle figures of the
//     airframe being tuned, through the header MakeGainsHeader writes for it.
//   - WithGains: a Config with its tuned figures replaced: the tuner's candidates.
// Everything else (thresholds, delays, rates) is the firmware's DefaultConfig().
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/fw/config_table.hpp"
#include "tvc/tuner/formats/gains_header.hpp"

namespace tvc::tuner {

// The decision variables of the tuner: the table's tuned figures, in the header's unit and in
// double (the header prints them round-trip exact), an optional one at its fallback.
struct Gains {
#define TVC_TUNER_GAIN(member, name, label, unit, scale, lo, hi, what, optional, fallback, tuning) \
  double member = fallback;
  TVC_FW_TUNED_FIGURES(TVC_TUNER_GAIN)
#undef TVC_TUNER_GAIN
};

// A figure of the table, for code that walks it at run time.
struct HeaderFigure {
  const char* member;  // the fw::Config member's name (also the JSON and CSV column name)
  const char* name;    // the header constant
  const char* label;
  const char* unit;
  float fw::Config::*config;
  double scale;  // Config value = header value * scale
  fw::FigureBound lo, hi;
  const char* what;
  bool optional;
  double fallback;
};
// A tuned figure: its Gains member and its [tuning] bounds (nullptr when the bounds leave the
// figure out of the search).
struct TunedFigure {
  HeaderFigure figure;
  double Gains::*gain;
  const char* tuning_key;  // "tuning.kp"
  const SearchBounds* (*bounds)(const TuningBounds&);
};
extern const TunedFigure kTunedFigures[];
extern const std::size_t kTunedFigureCount;
// The loop's and the vehicle's figures (config_table.hpp's lists in order).
extern const HeaderFigure kLoopFigures[];
extern const std::size_t kLoopFigureCount;
extern const HeaderFigure kVehicleFigures[];
extern const std::size_t kVehicleFigureCount;

// The tuned figures the bounds search (a required one always; an optional one when bounded).
std::vector<const TunedFigure*> SearchedFigures(const TuningBounds& bounds);

Gains GainsFromHeader(const GainsHeader& header);
Gains GainsFromConfig(const fw::Config& config);

// ConfigFromHeader reads the thrust curve from kThrustCurveTime_s / kThrustCurve_n (both or
// neither; neither: no curve, the estimator then uses the accelerometer even when clipped) and
// throws std::runtime_error naming the header when they are malformed (different lengths, more
// than fw::kMaxThrustCurvePoints, not starting at (0, 0), times not increasing, thrust < 0).
fw::Config ConfigFromHeader(const GainsHeader& header);
// `config` with the tuned figures set to `gains` (checked as the header reader checks them,
// against config's own control rate); throws std::runtime_error naming `source`.
fw::Config WithGains(const fw::Config& config, const Gains& gains, const std::string& source);

// The default header: firmware/generated/tvc_gains.h of the source tree (or beside the data dir):
// the product's data, rewritten by every tuning run.
std::string DefaultGainsHeaderPath();

// The reference header: firmware/reference/tvc_gains.h, the hand-chosen default gains. Tests and
// comparisons use it, so that no result depends on which gains the default header holds.
std::string ReferenceGainsHeaderPath();

}  // namespace tvc::tuner
