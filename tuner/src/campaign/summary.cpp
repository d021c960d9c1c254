#include "tvc/tuner/campaign/summary.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace tvc::tuner {

namespace {

size_t ObjectiveSlot(ObjectiveKind kind) {
  for (size_t k = 0; k < kReportedObjectives.size(); ++k)
    if (kReportedObjectives[k] == kind) return k;
  throw std::logic_error("EvaluationSummary: an objective it does not keep");
}

std::string FigureNames() {
  std::string names;
  for (ObjectiveKind k : kReportedObjectives) names += std::string(ObjectiveName(k)) + ", ";
  names += "or KEY.mean, KEY.median, KEY.p95 with KEY one of ";
  for (const SummarisedFigure& f : kSummarisedFigures) names += std::string(f.key) + ", ";
  return names + kLandingDistanceKey;
}

}  // namespace

FigureRef ParseFigure(std::string_view name) {
  FigureRef ref;
  for (ObjectiveKind k : kReportedObjectives) {
    if (name == ObjectiveName(k)) {
      ref.objective = k;
      return ref;
    }
  }
  const size_t dot = name.rfind('.');
  const std::string_view key = name.substr(0, dot);
  const std::string_view stat = dot == std::string_view::npos ? "" : name.substr(dot + 1);
  bool known_key = key == kLandingDistanceKey;
  ref.figure = kSummarisedFigures.size();
  for (size_t i = 0; i < kSummarisedFigures.size() && !known_key; ++i) {
    if (key == kSummarisedFigures[i].key) {
      known_key = true;
      ref.figure = i;
    }
  }
  const bool known_stat = stat == "mean" || stat == "median" || stat == "p95";
  if (dot == std::string_view::npos || !known_key || !known_stat)
    throw std::runtime_error("unknown figure '" + std::string(name) + "' (" + FigureNames() + ")");
  ref.stat =
      stat == "mean" ? Statistic::kMean : (stat == "median" ? Statistic::kMedian : Statistic::kP95);
  return ref;
}

void EvaluationSummary::Add(const FlightMetrics& m) {
  ++flights_;
  if (m.failed()) ++counts_.failures;
  if (m.loss_of_control) ++counts_.loss_of_control;
  if (m.pyro_fault) ++counts_.pyro_faults;
  if (m.no_liftoff) ++counts_.no_liftoff;
  if (!m.finite) {
    ++counts_.non_finite;
  } else {
    for (size_t i = 0; i < kSummarisedFigures.size(); ++i) {
      const double x = m.*kSummarisedFigures[i].flight;
      if (std::isfinite(x)) values_[i].push_back(x);
    }
  }
  if (LandedForDispersion(m)) {
    landing_x_.push_back(m.landing_x_m);
    landing_y_.push_back(m.landing_y_m);
  }
  for (size_t k = 0; k < kReportedObjectives.size(); ++k) {
    Objective o;
    o.kind = kReportedObjectives[k];
    const double score = FlightScore(o, m);
    if (o.kind == ObjectiveKind::kTiltP95) p95_scores_.push_back(score);
    score_sum_[k] += score;
    const double delta = score - score_mean_[k];
    score_mean_[k] += delta / static_cast<double>(flights_);
    score_m2_[k] += delta * (score - score_mean_[k]);
  }
  faults_.Add(m);
}

std::vector<double> EvaluationSummary::Values(size_t figure) const {
  if (figure < kSummarisedFigures.size())
    return std::vector<double>(values_[figure].begin(), values_[figure].end());
  std::vector<double> distance(landing_x_.size());
  for (size_t k = 0; k < distance.size(); ++k)
    distance[k] = std::hypot(landing_x_[k], landing_y_[k]);
  return distance;
}

Evaluation EvaluationSummary::Result() const {
  Evaluation e = counts_;
  e.flights = flights_;
  for (size_t i = 0; i < kSummarisedFigures.size(); ++i)
    e.*kSummarisedFigures[i].stat = Summarise(Values(i));
  e.landing = Landings(std::vector<double>(landing_x_.begin(), landing_x_.end()),
                       std::vector<double>(landing_y_.begin(), landing_y_.end()));
  return e;
}

double EvaluationSummary::ObjectiveScore(ObjectiveKind kind) const {
  if (flights_ == 0) return std::nan("");
  if (kind == ObjectiveKind::kTiltP95)
    return Percentile(std::vector<double>(p95_scores_.begin(), p95_scores_.end()), 95.0);
  return score_sum_[ObjectiveSlot(kind)] / static_cast<double>(flights_);
}

Interval EvaluationSummary::ObjectiveInterval(ObjectiveKind kind) const {
  if (kind == ObjectiveKind::kTiltP95) {
    std::vector<double> scores(p95_scores_.begin(), p95_scores_.end());
    return QuantileInterval(scores, 0.95);
  }
  const size_t k = ObjectiveSlot(kind);
  const double n = static_cast<double>(flights_);
  return MeanInterval(score_mean_[k], n > 1.0 ? std::sqrt(score_m2_[k] / (n - 1.0)) : 0.0, n);
}

Interval EvaluationSummary::IntervalOf(const FigureRef& ref) const {
  if (ref.objective) return ObjectiveInterval(*ref.objective);
  std::vector<double> v = Values(ref.figure);
  switch (ref.stat) {
    case Statistic::kMean:
      return MeanInterval(v);
    case Statistic::kMedian:
      return QuantileInterval(v, 0.5);
    case Statistic::kP95:
      break;
  }
  return QuantileInterval(v, 0.95);
}

FigureIntervals EvaluationSummary::Intervals(size_t figure) const {
  std::vector<double> v = Values(figure);
  FigureIntervals i;
  i.mean = MeanInterval(v);
  i.median = QuantileInterval(v, 0.5);
  i.p95 = QuantileInterval(v, 0.95);
  return i;
}

}  // namespace tvc::tuner
