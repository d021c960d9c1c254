// The generated header for gains on an airframe: the gains, the airframe's figures of the table
// (firmware/include/tvc/fw/config_table.hpp's loop and vehicle lists), the biquad, the motor's
// and the drag's curves and the provenance; and the configuration a firmware built with it flies.
//   - MakeGainsHeader writes the header; deterministic.
//   - ConfigForAirframe: the gains with the airframe's vehicle figures, checked and narrowed as
//     ConfigFromHeader (formats/gains.hpp) does the header MakeGainsHeader writes
//     (tests/tuner/test_gains_header.cpp: Config -> header text -> Config is the identity).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"

namespace tvc::tuner {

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
  // The tuning verdict (tune/verdict.hpp): kVerdictValidated, or kVerdictForcedPrefix and the
  // reason the winner was refused (a header written with --force). Empty: none (a header made
  // for a candidate, or by hand); the header then carries no kProvenanceVerdict.
  std::string verdict;
};

// kProvenanceVerdict's values.
inline constexpr const char* kVerdictValidated = "validated";
inline constexpr const char* kVerdictForcedPrefix = "forced: ";

// The header for `gains` on `airframe`: gains, the biquad for the control rate, the estimator's
// vehicle figures, the motor's nominal thrust curve (FirmwareCurveForAirframe) and the provenance.
// Deterministic: the same inputs give the same bytes.
GainsHeader MakeGainsHeader(const Airframe& airframe, const Gains& gains,
                            const Provenance& provenance);

// The configuration a firmware built with MakeGainsHeader(airframe, gains) flies with; throws
// std::runtime_error naming the airframe when a figure is out of range. The tuner makes it once
// per run and scores each candidate through WithGains.
fw::Config ConfigForAirframe(const Airframe& airframe, const Gains& gains);

}  // namespace tvc::tuner
