// The fit's report (fit.hpp, "Stages": Report): the residuals per channel, the covariance, the
// parameters with their uncertainty and identifiability, the apogees, gathered in FitResult
// (cli/cmd_fit.cpp prints it and writes the JSON report and the residual CSV).
#pragma once

#include "prepare.hpp"
#include "solve.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/fit/fit.hpp"
#include "tvc/tuner/formats/flight_log.hpp"

namespace tvc::tuner::fit_detail {

// The report: residual summaries, the covariance and the parameters with their uncertainty,
// the apogees of the fitted and the prior model, into prepared.res.
void Report(PreparedFit& prepared, const Solved& solved, const Vehicle& vehicle,
            const LoggedFlight& log, const FitOptions& options);

}  // namespace tvc::tuner::fit_detail
