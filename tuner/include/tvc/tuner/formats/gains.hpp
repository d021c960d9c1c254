// The tuned values and the flight software's configuration, and the generated header that
// carries both to the firmware build (docs/FORMATS.md, "Generated header").
//
// Every figure the header carries is an entry of the one table firmware/include/tvc/fw/
// config_table.hpp; the reader, the writer, the checks and the tuned variables below expand it.
// Ways to make a tvc::fw::Config:
//   - ConfigFromHeader: what a firmware built with that header flies with (its gains and the
//     vehicle figures it was generated with). `tvc-tune sim` and `evaluate` use it.
//   - ConfigForAirframe: gains with the vehicle figures of the airframe being tuned, checked
//     and narrowed as ConfigFromHeader does the header MakeGainsHeader(airframe, gains) writes
//     (tests/tuner/test_gains_header.cpp: Config -> header text -> Config is the identity).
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
  const std::array<double, 2>* (*bounds)(const TuningBounds&);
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

// A thrust curve as the firmware carries it: piecewise linear from (0, 0), at most
// fw::kMaxThrustCurvePoints points.
struct FirmwareThrustCurve {
  std::vector<double> time_s;
  std::vector<double> thrust_n;
};

// The curve through (time_s, thrust_n) simplified to at most max_points points: the interior
// point whose removal changes the total impulse least (the area of the triangle it spans with
// its neighbours) is dropped until max_points remain (Visvalingam-Whyatt with the impulse as the
// measure); the first and the last points stay. The survivors are the original points, unless
// the impulse moved by more than 0.1 %: then the thrusts are scaled to restore it exactly. A curve
// not starting at t = 0 gets (0, 0) in front. Throws std::runtime_error on fewer than 2 points,
// times not strictly increasing, a negative or non-finite thrust, or max_points < 2.
FirmwareThrustCurve SimplifyThrustCurve(const std::vector<double>& time_s,
                                        const std::vector<double>& thrust_n, int max_points);
// The airframe's motor curve for the firmware (SimplifyThrustCurve to fw::kMaxThrustCurvePoints).
FirmwareThrustCurve FirmwareCurveForAirframe(const Airframe& airframe);

Gains GainsFromHeader(const GainsHeader& header);
Gains GainsFromConfig(const fw::Config& config);

// ConfigFromHeader reads the thrust curve from kThrustCurveTime_s / kThrustCurve_n (both or
// neither; neither: no curve, the estimator then uses the accelerometer even when clipped) and
// throws std::runtime_error naming the header when they are malformed (different lengths, more
// than fw::kMaxThrustCurvePoints, not starting at (0, 0), times not increasing, thrust < 0).
fw::Config ConfigFromHeader(const GainsHeader& header);
fw::Config ConfigForAirframe(const Airframe& airframe, const Gains& gains);
// `config` with the tuned figures set to `gains` (checked as the header reader checks them,
// against config's own control rate); throws std::runtime_error naming `source`.
fw::Config WithGains(const fw::Config& config, const Gains& gains, const std::string& source);

// Where a header's values came from; printed in it, never a wall-clock time.
struct Provenance {
  std::string airframe;       // file name (no folder: the same inputs give the same bytes anywhere)
  std::string airframe_hash;  // content hash
  std::string scenario;       // file name
  std::string scenario_hash;
  std::string objective;
  uint64_t seed = 0;
  int training_flights = 0;
  int validation_flights = 0;
  double training_score = 0.0;
  double validation_score = 0.0;
  double start_validation_score = 0.0;
  int validation_failures = 0;
  std::vector<std::string> notes;  // further comment lines (the stability margins)
};

// The header for `gains` on `airframe`: gains, the biquad for the control rate, the estimator's
// vehicle figures, the motor's nominal thrust curve (FirmwareCurveForAirframe) and the provenance.
// Deterministic: the same inputs give the same bytes.
GainsHeader MakeGainsHeader(const Airframe& airframe, const Gains& gains,
                            const Provenance& provenance);

// The default header: firmware/generated/tvc_gains.h of the source tree (or beside the data dir):
// the product's data, rewritten by every tuning run.
std::string DefaultGainsHeaderPath();

// The reference header: firmware/reference/tvc_gains.h, the hand-chosen default gains. Tests and
// comparisons use it, so that no result depends on which gains the default header holds.
std::string ReferenceGainsHeaderPath();

}  // namespace tvc::tuner
