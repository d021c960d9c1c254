// The tuner: Kp, Ki, Kd and the Butterworth cutoff that minimise an objective over a Monte Carlo
// set of SIL flights, with NLopt's derivative-free algorithms.
//
// Decision variables: x = ln of each tuned figure of firmware/include/tvc/fw/config_table.hpp
// (Kp, Ki, Kd, cutoff) within the airframe's (or scenario's) [tuning] bounds: the gains span
// decades and act multiplicatively, so log space makes the search well-scaled. Every candidate is
// flown on the same N training flights (common random numbers), so differences between candidates
// are differences of the gains, not of the weather. Default search: COBYLA (margin constraints
// native) from the starting gains, or from the nearest gains that meet the margins when the start
// misses them; --algorithm picks a global stage before it or another local search
// (AlgorithmHelp). The winner and the
// starting gains are then both flown on M fresh validation flights (indices from
// kValidationIndexBase on, disjoint from training).
// The winner is the best feasible point flown: a start that misses the margins is flown and
// reported, but can neither be returned nor bar a feasible winner.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/campaign/objective.hpp"
#include "tvc/tuner/formats/gains.hpp"

namespace tvc::tuner {

struct TuneOptions {
  Objective objective;
  int flights = 48;
  int validation_flights = 200;
  uint64_t seed = 1;
  int max_evals = 200;
  std::string algorithm = "cobyla";
  int threads = 0;  // <= 0: OpenMP's default
  TuningBounds bounds;
  MarginLimits margin_limits;  // constraints at rail exit, max dynamic pressure and burnout
  SilOptions sil;              // stop at apogee by default (set by the caller)
};

// The algorithm names --algorithm accepts, with a line of help each.
std::string AlgorithmHelp();
// Throws std::runtime_error for an unknown name.
void CheckAlgorithm(const std::string& name);
// Throws std::runtime_error naming the bound when a searched range reaches outside its figure's
// own range (config_table.hpp), so that no candidate is a header the reader would refuse; that
// each range is one (0 < lo < hi) holds by type. Tune checks it first.
void CheckBoundsWithinFigures(const TuningBounds& bounds);

struct TraceEntry {
  int evaluation = 0;
  Gains gains;
  double score = 0.0;
  double best = 0.0;
  double shortfall = 0.0;  // the worst margin constraint (<= 0: all met)
};

struct Progress {
  int evaluations = 0;
  int max_evals = 0;
  double best = 0.0;
  double flights_per_s = 0.0;
  double elapsed_s = 0.0;
};

struct TuneResult {
  Gains start;
  Gains best;
  double start_training = 0.0;
  double best_training = 0.0;
  double start_validation = 0.0;
  double best_validation = 0.0;
  Evaluation start_validation_eval;
  Evaluation best_validation_eval;
  std::vector<TraceEntry> trace;
  int evaluations = 0;
  long long flights_flown = 0;
  bool interrupted = false;
  bool validated = false;       // the validation stage ran
  bool best_feasible = false;   // `best` meets the margin limits (else it is the start)
  bool start_feasible = false;  // the start meets them (only then is it a bar for the winner)
  std::vector<std::string> diagnosis;  // when no candidate met them (tune/infeasible.hpp)
  long infeasible_skipped = 0;         // points DIRECT learnt were infeasible without flying them
  MarginReport start_margins;
  MarginReport best_margins;
  std::string stop_reason;
  double seconds = 0.0;
};

// Runs the search. `stop` (nullable) is polled between evaluations: when it becomes true the
// search ends, keeping the best so far (result.interrupted). `progress` (nullable) is called
// after every evaluation. Never throws out of NLopt's callbacks.
TuneResult Tune(const Airframe& airframe, const Scenario& scenario, const Gains& start,
                const TuneOptions& options, const std::atomic<bool>* stop,
                const std::function<void(const Progress&)>& progress);

// Scores a configuration on `set`: the training/validation score used above (a candidate is
// WithGains(ConfigForAirframe(airframe, start), gains)).
double ScoreConfig(const Airframe& airframe, const fw::Config& config, const FlightSet& set,
                   const TuneOptions& options, std::vector<FlightMetrics>* flights = nullptr);

}  // namespace tvc::tuner
