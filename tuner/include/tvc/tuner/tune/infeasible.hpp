// What to tell a team when no gains meet the margin limits on their airframe: which limit binds,
// at which flight condition and frequency, and the airframe's and actuator's figures that decide
// it (control authority against the aerodynamic moment, the servo's bandwidth and rate against
// the crossover, the loop's dead time).
#pragma once

#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/tuner/campaign/margins.hpp"

namespace tvc::tuner {

// `closest`: the margins of the candidate nearest to meeting the limits. One line per finding,
// the binding limit first.
std::vector<std::string> DiagnoseInfeasible(const MarginReport& closest, const MarginLimits& limits,
                                            const Airframe& airframe);

}  // namespace tvc::tuner
