// The identification's problem from a log and an airframe (identify.hpp): the window, the
// model's inputs along it, the noise levels and the priors.
#pragma once

#include <array>

#include "problem.hpp"
#include "tvc/core/params.hpp"
#include "tvc/tuner/formats/flight_log.hpp"
#include "tvc/tuner/identify/identify.hpp"

namespace tvc::tuner::identify_detail {

struct Prepared {
  Problem pb;
  std::array<double, kAxes> noise{};     // gyro noise per axis (high-frequency), rad/s
  std::array<double, kAxes> pad_bias{};  // mean over the INITIAL rows
  std::array<double, kAxes> command_rms{};
  IdentifyResult res;  // window, timing, notes so far
};

// Throws std::runtime_error naming the log when it cannot be identified from.
Prepared Prepare(const Airframe& airframe, const LoggedFlight& log, const IdentifyOptions& opt);

}  // namespace tvc::tuner::identify_detail
