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

// The control authority at one flight condition: the gimbal's moment per radian of nozzle, T l,
// against the airframe's per radian of angle of attack, N_alpha d = |K_a| I' (restoring or
// destabilising, the gimbal must hold it either way), and the angle of attack full gimbal holds,
// asin(T l sin(max angle) / N_alpha d) (pi/2 when it holds any).
struct ControlAuthority {
  double control_nm_per_rad = 0.0;  // T l
  double aero_nm_per_rad = 0.0;     // N_alpha d
  double held_rad = 0.0;
};
ControlAuthority AuthorityAt(const FlightCondition& c, double max_gimbal_deg);

// `closest`: the margins of the candidate nearest to meeting the limits. One line per finding,
// the binding limit first.
std::vector<std::string> DiagnoseInfeasible(const MarginReport& closest, const MarginLimits& limits,
                                            const Airframe& airframe);

}  // namespace tvc::tuner
