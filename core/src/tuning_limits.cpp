#include "tvc/core/tuning_limits.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tvc {

namespace {

std::string Text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

SearchBounds::SearchBounds(double lo, double hi) : lo_(lo), hi_(hi) {
  const std::string why = Problem(lo, hi);
  if (!why.empty()) throw std::invalid_argument(why);
}

std::string SearchBounds::Problem(double lo, double hi) {
  if (!(std::isfinite(lo) && std::isfinite(hi))) {
    return "bounds must be finite, got [" + Text(lo) + ", " + Text(hi) + "]";
  }
  if (!(lo > 0.0)) return "lower bound must be > 0 (searched in log space), got " + Text(lo);
  if (!(lo < hi)) return "bounds out of order: lo " + Text(lo) + " must be < hi " + Text(hi);
  return "";
}

MarginLimits::MarginLimits(double gain_margin_db, double phase_margin_deg,
                           double delay_margin_ticks)
    : gain_margin_db_(gain_margin_db),
      phase_margin_deg_(phase_margin_deg),
      delay_margin_ticks_(delay_margin_ticks) {
  for (const Figure f : {Figure::kGainDb, Figure::kPhaseDeg, Figure::kDelayTicks}) {
    const std::string why = Problem(f, of(f));
    if (!why.empty()) throw std::invalid_argument(why);
  }
}

std::string MarginLimits::Problem(Figure figure, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    return "must be >= 0 (a finite number), got " + Text(value);
  }
  if (figure == Figure::kPhaseDeg && !(value < kPhaseAbove)) {
    return "must be below 180 deg, got " + Text(value);
  }
  return "";
}

double MarginLimits::of(Figure figure) const {
  switch (figure) {
    case Figure::kGainDb:
      return gain_margin_db_;
    case Figure::kPhaseDeg:
      return phase_margin_deg_;
    case Figure::kDelayTicks:
      return delay_margin_ticks_;
  }
  return gain_margin_db_;
}

}  // namespace tvc
