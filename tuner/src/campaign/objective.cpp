#include "tvc/tuner/campaign/objective.hpp"

#include <cmath>
#include <stdexcept>

#include "tvc/tuner/campaign/montecarlo.hpp"

namespace tvc::tuner {

namespace {
struct Named {
  ObjectiveKind kind;
  std::string_view name;
  std::string_view help;
};
constexpr Named kObjectives[] = {
    {ObjectiveKind::kTiltRms, "tilt_rms",
     "mean over flights of the tilt RMS over the powered ascent (default)"},
    {ObjectiveKind::kTiltMax, "tilt_max",
     "mean over flights of the largest tilt in the powered ascent"},
    {ObjectiveKind::kTiltP95, "tilt_p95",
     "95th percentile over flights of the tilt RMS (the bad days)"},
    {ObjectiveKind::kTiltEffort, "tilt_effort",
     "mean of tilt RMS + 0.05 deg per deg/s of gimbal rate RMS (tilt against servo work)"},
};
}  // namespace

ObjectiveKind ParseObjective(std::string_view name) {
  for (const Named& o : kObjectives)
    if (o.name == name) return o.kind;
  std::string known;
  for (const Named& o : kObjectives)
    known += std::string(known.empty() ? "" : ", ") + std::string(o.name);
  throw std::runtime_error("unknown objective '" + std::string(name) + "' (known: " + known + ")");
}

std::string_view ObjectiveName(ObjectiveKind kind) {
  for (const Named& o : kObjectives)
    if (o.kind == kind) return o.name;
  return "?";
}

std::string ObjectiveHelp() {
  std::string out;
  for (const Named& o : kObjectives)
    out += "  " + std::string(o.name) + std::string(12 - o.name.size(), ' ') + std::string(o.help) +
           "\n";
  out +=
      "  Every objective: a failed flight (loss of control, non-finite state, missed or early\n"
      "  pyro) scores 60 deg; gimbal saturation adds 5 deg x the saturated fraction.\n";
  return out;
}

double FlightScore(const Objective& objective, const FlightMetrics& f) {
  if (f.failed()) return objective.failure_penalty_deg;
  double figure = 0.0;
  switch (objective.kind) {
    case ObjectiveKind::kTiltRms:
    case ObjectiveKind::kTiltP95:
      figure = f.tilt_rms_deg;
      break;
    case ObjectiveKind::kTiltMax:
      figure = f.tilt_max_deg;
      break;
    case ObjectiveKind::kTiltEffort:
      figure = f.tilt_rms_deg + objective.effort_weight * f.gimbal_rate_rms_dps;
      break;
  }
  const double score = figure + objective.saturation_penalty_deg * f.gimbal_saturated_fraction;
  return std::isfinite(score) ? score : objective.failure_penalty_deg;
}

double Score(const Objective& objective, const std::vector<FlightMetrics>& flights) {
  if (flights.empty()) return std::nan("");
  std::vector<double> scores;
  scores.reserve(flights.size());
  for (const FlightMetrics& f : flights) scores.push_back(FlightScore(objective, f));
  if (objective.kind == ObjectiveKind::kTiltP95) return Percentile(std::move(scores), 95.0);
  double sum = 0.0;
  for (double s : scores) sum += s;
  return sum / static_cast<double>(scores.size());
}

}  // namespace tvc::tuner
