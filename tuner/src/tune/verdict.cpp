// The verdict on a tuning run's winner and its provenance; see verdict.hpp.
#include "tvc/tuner/tune/verdict.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/campaign/objective.hpp"

namespace tvc::tuner {

namespace {

std::string Refusal(const TuneResult& r, bool interrupted) {
  if (interrupted) return "the run was interrupted";
  if (!r.best_feasible) return "no candidate met the margin limits (see tvc-tune margins)";
  if (!std::isfinite(r.best_validation)) return "the winner's validation score is not finite";
  if (r.start_feasible && r.best_validation_eval.failures > r.start_validation_eval.failures) {
    return fmt::format("the winner failed {} validation flights, the starting gains {}",
                       r.best_validation_eval.failures, r.start_validation_eval.failures);
  }
  if (r.start_feasible && r.best_validation > r.start_validation) {
    return fmt::format(
        "the winner's validation score {:.4f} is worse than the starting gains' {:.4f}",
        r.best_validation, r.start_validation);
  }
  return std::string();
}

}  // namespace

TuneVerdict JudgeTuning(const Airframe& airframe, const Scenario& scenario,
                        const TuneOptions& options, const TuneResult& result,
                        const TuneInputs& inputs, bool stop_requested) {
  TuneVerdict v;
  v.interrupted = result.interrupted || stop_requested;
  v.refusal = Refusal(result, v.interrupted);

  Provenance& p = v.provenance;
  p.airframe = std::filesystem::path(inputs.airframe_path).filename().string();
  p.airframe_hash = airframe.content_hash;
  p.scenario = std::filesystem::path(inputs.scenario_path).filename().string();
  p.scenario_hash = scenario.content_hash;
  p.objective = std::string(ObjectiveName(options.objective.kind));
  p.seed = options.seed;
  p.training_flights = options.flights;
  p.validation_flights = options.validation_flights;
  p.training_score = result.best_training;
  p.validation_score = result.best_validation;
  p.start_validation_score = result.start_validation;
  p.validation_failures = result.best_validation_eval.failures;
  // Written into the header: a refused winner reaches a header only with --force.
  p.verdict = v.refusal.empty() ? kVerdictValidated : kVerdictForcedPrefix + v.refusal;
  const MarginLimits& lim = options.margin_limits;
  if (inputs.start_from != inputs.start_header)
    p.notes.push_back("start: gains " + inputs.start_from);
  p.notes.push_back(
      fmt::format("stability margins of these gains (nominal flight; limits GM >= {:g} dB both "
                  "ways, PM >= {:g} "
                  "deg, DM >= {:g} ticks: {}):",
                  lim.gain_margin_db(), lim.phase_margin_deg(), lim.delay_margin_ticks(),
                  result.best_margins.meets(lim) ? "met" : "NOT met"));
  for (const std::string& line : MarginLines(result.best_margins)) p.notes.push_back("  " + line);
  return v;
}

}  // namespace tvc::tuner
