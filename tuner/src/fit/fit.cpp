// FitFlight (fit.hpp): Prepare (prepare.cpp), SolveStages (solve.cpp), Report (report.cpp), on
// the point-mass flight of flight_model.hpp.
#include "tvc/tuner/fit/fit.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "prepare.hpp"
#include "report.hpp"
#include "solve.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/base/fs_util.hpp"

namespace tvc::tuner {

const FitParameter& FitResult::Get(const std::string& name) const {
  for (const FitParameter& p : parameters)
    if (p.name == name) return p;
  throw std::runtime_error("fit: no parameter named " + name);
}

namespace {

// A fit that ran away (over a time gap, on a mislabelled channel) is an error, not a result.
void RefuseRunaway(const FitResult& r) {
  for (const FitParameter& p : r.parameters) {
    if (!p.fitted) continue;
    if (!std::isfinite(p.value) || !std::isfinite(p.sigma))
      throw std::runtime_error("the fit diverged: " + p.name + " = " + FormatDouble(p.value) +
                               " +- " + FormatDouble(p.sigma));
    const bool scale =
        p.name == "cd" || p.name == "exhaust_velocity_mps" || p.name == "thrust_scale";
    if (scale && p.prior > 0.0 && !(p.value > p.prior / 20.0 && p.value < p.prior * 20.0))
      throw std::runtime_error("the fit diverged: " + p.name + " = " + FormatDouble(p.value) +
                               ", beyond a factor 20 from the airframe's " + FormatDouble(p.prior) +
                               " (check the log's time column and units)");
  }
}

}  // namespace

FitResult FitFlight(const Airframe& airframe, const LoggedFlight& log, const FitOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  Vehicle vehicle = BuildVehicle(airframe);
  vehicle.atmosphere = options.atmosphere;
  fit_detail::PreparedFit prepared = fit_detail::Prepare(vehicle, airframe, log, options);
  const fit_detail::Solved solved = fit_detail::SolveStages(prepared, options);
  fit_detail::Report(prepared, solved, vehicle, log, options);
  RefuseRunaway(prepared.res);
  prepared.res.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return std::move(prepared.res);
}

}  // namespace tvc::tuner
