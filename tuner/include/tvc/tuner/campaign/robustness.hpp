// The robustness sweep: two configurations flown on the same Monte Carlo flights under one plant
// change at a time (servo rate and lag, servo refresh, loop latency, inertia, thrust, vibration,
// roll), each applied on top of the scenario's own draws (servo rate x0.5 halves every flight's
// drawn rate; "latency" is a pure delay added to the loop, SilOptions::margin.extra_delay_s).
// tvc-tune robustness prints and writes the rows; tvc-tune preflight judges them.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"

namespace tvc::tuner {

// One plant change: applied to a copy of the airframe, the flights' draws and the SIL options.
struct PlantChange {
  std::string group;  // what is changed
  std::string label;  // by how much
  bool roll = false;  // a roll disturbance (roll torque, fin misalignment, a held roll rate)
  std::function<void(Airframe&, FlightSet&, SilOptions&)> apply;
};

// The sweep's rows, in the order they are printed; the first is "none" (the nominal hardware).
std::vector<PlantChange> PlantChanges();

// A row is worse for A when its mean tilt RMS exceeds B's by more than this, or it fails more
// flights than B.
inline constexpr double kRobustnessTolerancePercent = 3.0;

struct RobustnessRow {
  std::string group, label;
  bool roll = false;
  Evaluation a, b;
  // 100 (A's mean tilt RMS / B's - 1).
  double difference_percent() const;
  bool worse() const;
};

// Every change of PlantChanges() flown with `a` and with `b` on `base_set` (the same flights).
std::vector<RobustnessRow> FlyRobustness(const Airframe& airframe, const fw::Config& a,
                                         const fw::Config& b, const FlightSet& base_set,
                                         const SilOptions& base_options, int threads);

// Whether the scenario draws any roll disturbance (fin misalignment, motor roll torque, a held
// roll rate): a tuning on it has flown roll.
bool ScenarioDrawsRoll(const Scenario& scenario);

}  // namespace tvc::tuner
