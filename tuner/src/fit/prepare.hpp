// The fit's log preparation (fit.hpp, "Stages": Prepare): the model and the priors, the window
// from ignition to apogee, every channel's samples with its noise level, the integration nodes.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "problem.hpp"
#include "tvc/core/params.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/fit/fit.hpp"
#include "tvc/tuner/formats/flight_log.hpp"

namespace tvc::tuner::fit_detail {

// One logged sample the fit compares with the model.
struct Sample {
  double t;  // of the state it shows (its time stamp less the channel's latency)
  int channel;
  std::size_t row;
};

// The fit prepared from the log and the airframe, before any solve: the problem (model, priors,
// integration nodes), the samples of every channel with their values and noise levels, and the
// report's notes so far.
struct PreparedFit {
  Problem pb;
  std::vector<Sample> samples;                            // by time
  std::array<std::vector<double>, kChannelCount> values;  // per channel, per log row
  std::array<double, kChannelCount> noise{};              // high-frequency noise levels
  bool have_accel = false;                                // axial acceleration samples used
  double t_ign_guess = 0.0;
  FitResult res;

  // The observations of the samples up to t_max, weighted by 1 / sigma per channel.
  void BuildObservations(const std::array<double, kChannelCount>& sigma, double t_max);
};

// Throws std::runtime_error when the log cannot be fitted (too few rows, no ascent).
PreparedFit Prepare(const Vehicle& vehicle, const Airframe& airframe, const LoggedFlight& log,
                    const FitOptions& options);

}  // namespace tvc::tuner::fit_detail
