// A Monte Carlo evaluation folded one flight at a time, in flight-index order: a run of any
// length keeps the statistics, not the flights.
//
// What stays per flight, and why. An exact median and 95th percentile need every value (no
// one-pass method gives an exact quantile in less than linear memory), so each summarised figure
// keeps its finite values (8 B each), a landed flight its landing point (16 B: the dispersion's
// covariance is taken about the final mean, and the share inside each ellipse measures every
// point against the final mean and covariance) and the tilt_p95 objective its flight scores
// (8 B): at most 9 x 8 = 72 B per flight, against about 1.5 kB for a flight's draw and metrics.
// The rest (counts, fault outcomes, the mean objectives' sums) is a fold of fixed size. Values
// are kept in a deque (no doubling copies as the run grows).
//
// Bit for bit: every sum is taken in flight order and every quantile from the same values as
// Evaluate and Score over the whole vector, so a run folded as its flights arrive gives the same
// numbers, whatever the thread count, process count or batch size.
#pragma once

#include <array>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tvc/core/sil.hpp"
#include "tvc/tuner/campaign/intervals.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/campaign/objective.hpp"

namespace tvc::tuner {

// The objectives an evaluation reports, in the report's order (default penalties, Objective).
inline constexpr std::array<ObjectiveKind, 4> kReportedObjectives{
    ObjectiveKind::kTiltRms, ObjectiveKind::kTiltMax, ObjectiveKind::kTiltP95,
    ObjectiveKind::kTiltEffort};

// The statistics of a summarised figure that have a confidence interval (the maximum has none:
// no distribution-free interval bounds a sample maximum).
enum class Statistic { kMean, kMedian, kP95 };

// A figure an interval is asked of: statistic `stat` of summarised figure `figure` (index into
// kSummarisedFigures; kSummarisedFigures.size() is the landing distance from the pad), or an
// objective.
struct FigureRef {
  std::optional<ObjectiveKind> objective;
  size_t figure = 0;
  Statistic stat = Statistic::kMean;
};
// "tilt_rms" | "tilt_max" | "tilt_p95" | "tilt_effort" (the objectives), or KEY.STAT with KEY a
// summarised figure's key or landing_distance_m and STAT mean | median | p95. Throws
// std::runtime_error naming `name` and listing the names.
FigureRef ParseFigure(std::string_view name);
inline constexpr const char* kLandingDistanceKey = "landing_distance_m";

// The intervals of one summarised figure.
struct FigureIntervals {
  Interval mean, median, p95;
};

class EvaluationSummary {
 public:
  // The next flight, in flight-index order.
  void Add(const FlightMetrics& m);
  int flights() const { return flights_; }

  // The same as Evaluate, SummariseFaults and Score over every flight added.
  Evaluation Result() const;
  const FaultStatistics& faults() const { return faults_; }
  double ObjectiveScore(ObjectiveKind kind) const;

  // 95 % intervals (intervals.hpp): of a figure, of summarised figure `figure` (the index of
  // FigureRef), of an objective.
  Interval IntervalOf(const FigureRef& ref) const;
  FigureIntervals Intervals(size_t figure) const;
  Interval ObjectiveInterval(ObjectiveKind kind) const;

 private:
  std::vector<double> Values(size_t figure) const;
  int flights_ = 0;
  Evaluation counts_;  // the counters; the statistics are made by Result()
  std::array<std::deque<double>, kSummarisedFigures.size()> values_;
  std::deque<double> landing_x_, landing_y_;
  std::deque<double> p95_scores_;  // the tilt_p95 objective's flight scores
  // The other objectives: their flight scores' sums (in flight order, as Score) and, for the
  // interval, the scores' running mean and sum of squared deviations (Welford).
  std::array<double, kReportedObjectives.size()> score_sum_{};
  std::array<double, kReportedObjectives.size()> score_mean_{}, score_m2_{};
  FaultStatistics faults_;
};

}  // namespace tvc::tuner
