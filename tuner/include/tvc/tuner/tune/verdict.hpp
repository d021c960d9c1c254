// The rule that accepts or refuses a tuning run's winner, and the provenance its header carries.
// The CLI (cli/cmd_tune.cpp) prints the verdict and writes what it allows; the rule is here.
//
// The winner is refused when the run was interrupted (the search, or a stop request during the
// validation flights), when no candidate met the margin limits, when its validation score is not
// finite, and, when the start meets the margins, when it fails more validation flights than the
// start or scores worse on them. A start that misses the margins is no bar: it cannot be the
// answer.
#pragma once

#include <string>

#include "tvc/core/params.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/tune/optimize.hpp"

namespace tvc::tuner {

// What the header names besides the search's figures.
struct TuneInputs {
  std::string airframe_path;  // the header keeps the file name only
  std::string scenario_path;
  std::string start_header;  // the header the start was read from
  std::string start_from;    // where the starting gains came from: start_header, or a summary
};

struct TuneVerdict {
  bool interrupted = false;  // the search stopped on request, or a stop came after it
  std::string refusal;       // why the winner is refused; empty when it is accepted
  Provenance provenance;     // for the header of the winner (MakeGainsHeader)
  bool accepted() const { return refusal.empty(); }
};

// The verdict on `result` (Tune of `options`): `stop_requested` is the stop flag as the search
// left it. The provenance notes name a start not taken from `inputs.start_header` and the
// winner's stability margins against options.margin_limits; its verdict is "validated", or
// "forced: <refusal>" (what a header written with --force records).
TuneVerdict JudgeTuning(const Airframe& airframe, const Scenario& scenario,
                        const TuneOptions& options, const TuneResult& result,
                        const TuneInputs& inputs, bool stop_requested);

}  // namespace tvc::tuner
