// What the tuner may search and what it must keep: the bounds of the decision variables and the
// least stability margins. Both are types that can only hold valid values: a constructor refuses
// anything else (std::invalid_argument), so code that holds one never checks it again. The file
// reader applies the same rules first (each type's Problem), to name the file, line and key.
#pragma once

#include <optional>
#include <string>

namespace tvc {

// The range one tuned figure is searched over: finite, 0 < lo < hi (the search runs in log space).
class SearchBounds {
 public:
  SearchBounds(double lo, double hi);
  // What keeps [lo, hi] from being a search range, in words; "" when it is one.
  static std::string Problem(double lo, double hi);

  double lo() const { return lo_; }
  double hi() const { return hi_; }
  friend bool operator==(const SearchBounds& a, const SearchBounds& b) {
    return a.lo_ == b.lo_ && a.hi_ == b.hi_;
  }
  friend bool operator!=(const SearchBounds& a, const SearchBounds& b) { return !(a == b); }

 private:
  double lo_;
  double hi_;
};

// Bounds of the tuner's decision variables.
struct TuningBounds {
  SearchBounds kp{1.0, 1000.0};
  SearchBounds ki{0.1, 2000.0};
  SearchBounds kd{0.5, 80.0};
  SearchBounds cutoff_hz{2.0, 45.0};
  std::optional<SearchBounds> integral_limit;  // rad/s^2; not searched unless given
};

// The least stability margins the tuner accepts at every flight condition (the [tuning] table's
// min_gain_margin_db, min_phase_margin_deg, min_delay_margin_ticks; 0 turns one off). Each is a
// finite number >= 0, the phase margin below 180 deg (no loop has more).
class MarginLimits {
 public:
  enum class Figure { kGainDb, kPhaseDeg, kDelayTicks };
  static constexpr double kPhaseAbove = 180.0;  // the phase margin's open upper end

  MarginLimits() = default;
  MarginLimits(double gain_margin_db, double phase_margin_deg, double delay_margin_ticks);
  // What keeps `value` from being a limit of `figure`, in words; "" when it is one.
  static std::string Problem(Figure figure, double value);

  double gain_margin_db() const { return gain_margin_db_; }
  double phase_margin_deg() const { return phase_margin_deg_; }
  double delay_margin_ticks() const { return delay_margin_ticks_; }  // control ticks
  double of(Figure figure) const;

 private:
  double gain_margin_db_ = 6.0;
  double phase_margin_deg_ = 40.0;
  double delay_margin_ticks_ = 2.0;
};

}  // namespace tvc
