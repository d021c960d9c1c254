// Tuning objectives: one number (degrees-equivalent, lower is better) for a set of flights.
//
// Each objective first scores every flight, then combines the flights:
//   tilt_rms     mean over flights of the per-flight tilt RMS over the powered ascent
//   tilt_max     mean over flights of the per-flight maximum tilt over the powered ascent
//   tilt_p95     95th percentile over flights of the per-flight tilt RMS (the bad days)
//   tilt_effort  mean over flights of tilt RMS + effort_weight * gimbal rate RMS (deg per deg/s):
//                trades tilt against servo work and wear
// Penalties, the same for every objective: a flight spending a fraction f of its powered ascent
// with the gimbal saturated adds saturation_penalty_deg * f; a failed flight (loss of control,
// non-finite state, a missed or early pyro) scores failure_penalty_deg instead of its figures.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tvc/core/sil.hpp"

namespace tvc::tuner {

enum class ObjectiveKind { kTiltRms, kTiltMax, kTiltP95, kTiltEffort };

struct Objective {
  ObjectiveKind kind = ObjectiveKind::kTiltRms;
  double failure_penalty_deg = 60.0;
  double saturation_penalty_deg = 5.0;
  double effort_weight = 0.05;  // deg of tilt RMS per deg/s of gimbal rate RMS (tilt_effort)
};

// Parses an objective name; throws std::runtime_error listing the known names.
ObjectiveKind ParseObjective(std::string_view name);
std::string_view ObjectiveName(ObjectiveKind kind);
// One line per objective, for --help and docs/commands/tune.md.
std::string ObjectiveHelp();

// Score of one flight under the objective (before combining).
double FlightScore(const Objective& objective, const FlightMetrics& flight);
// The objective's value over a set of flights.
double Score(const Objective& objective, const std::vector<FlightMetrics>& flights);

}  // namespace tvc::tuner
