// FitFlight (fit.hpp): Prepare (prepare.cpp), SolveStages (solve.cpp), Report (report.cpp), on
// the point-mass flight of flight_model.hpp.
#include "tvc/tuner/fit/fit.hpp"

#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

#include "prepare.hpp"
#include "report.hpp"
#include "solve.hpp"
#include "tvc/core/vehicle.hpp"

namespace tvc::tuner {

const FitParameter& FitResult::Get(const std::string& name) const {
  for (const FitParameter& p : parameters)
    if (p.name == name) return p;
  throw std::runtime_error("fit: no parameter named " + name);
}

FitResult FitFlight(const Airframe& airframe, const LoggedFlight& log, const FitOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  const Vehicle vehicle = BuildVehicle(airframe);
  fit_detail::PreparedFit prepared = fit_detail::Prepare(vehicle, airframe, log, options);
  const fit_detail::Solved solved = fit_detail::SolveStages(prepared, options);
  fit_detail::Report(prepared, solved, vehicle, log, options);
  prepared.res.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return std::move(prepared.res);
}

}  // namespace tvc::tuner
