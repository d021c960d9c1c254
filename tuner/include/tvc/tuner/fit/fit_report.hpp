// What `tvc-tune fit` writes of a fit: the report (`--report`, JSON: every parameter with its
// sigma, prior and identifiability, the correlations, the channels' noise and residuals, the
// window, the apogees) and the residuals (`--residuals`, CSV: one row per observation). Field
// names and units are the output contract (docs/commands/fit.md).
#pragma once

#include <string>

#include "tvc/tuner/fit/fit.hpp"
#include "tvc/tuner/formats/json_writer.hpp"

namespace tvc::tuner {

// The report of `r`, a fit of the log at `log_path` on the airframe at `airframe_path`.
Json FitReportJson(const FitResult& r, const std::string& log_path,
                   const std::string& airframe_path);

// time_s, channel, logged, model, residual (model - logged), sigma: one row per observation.
std::string FitResidualsCsv(const FitResult& r);

}  // namespace tvc::tuner
