// What a tuning run writes besides the header: its report (`tvc-tune --report`, JSON) and the
// trace of every evaluation (`--trace`, CSV, for scripts/plot_tuning.py). Field names and units
// are the output contract (docs/FORMATS.md); the CLI prints the summary and publishes the files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tvc/tuner/formats/json_writer.hpp"
#include "tvc/tuner/tune/optimize.hpp"
#include "tvc/tuner/tune/verdict.hpp"

namespace tvc::tuner {

// The report of a run of `options` that gave `result` and `verdict`; `header_written` is the
// header's path when the run writes it (null in the report otherwise).
Json TuneReportJson(const TuneOptions& options, const TuneResult& result,
                    const TuneVerdict& verdict, const TuneInputs& inputs,
                    const std::optional<std::string>& header_written);

// One row per evaluation: its number, one column per searched figure (config_table.hpp's tuned
// list, as `bounds` searches them), the score, the best so far and the margin shortfall.
std::string TuningTraceCsv(const std::vector<TraceEntry>& trace, const TuningBounds& bounds);

}  // namespace tvc::tuner
