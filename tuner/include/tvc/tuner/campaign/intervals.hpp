// 95 % confidence intervals of Monte Carlo figures: how far a figure of N flights may lie from
// the figure of infinitely many.
//
// A mean: the normal interval mean +- z s / sqrt(n) (s the sample standard deviation; the
// central limit theorem, fair for the hundreds of flights an evaluation flies).
// A quantile q_p: the distribution-free order-statistic interval. The number of flights below
// q_p is binomial (n, p), so with the 1-based ranks r = floor(n p - z sqrt(n p (1 - p))) and
// s = ceil(n p + z sqrt(n p (1 - p))) (the binomial's normal approximation) the sorted values
// x_(r) and x_(s) enclose q_p with probability about 95 %, whatever the figure's distribution.
// Too few flights for those ranks (r < 1 or s > n: a p95 needs about 75) leave the interval
// unbounded (NaN ends). The half width of an interval is half its length (a quantile's interval
// is not symmetric about the estimate).
#pragma once

#include <cmath>
#include <vector>

namespace tvc::tuner {

inline constexpr double kConfidenceLevel = 0.95;
inline constexpr double kConfidenceZ = 1.959963984540054;  // two-sided 95 % normal quantile

struct Interval {
  double lo = std::nan("");
  double hi = std::nan("");
  bool bounded() const { return std::isfinite(lo) && std::isfinite(hi); }
  double half_width() const { return 0.5 * (hi - lo); }
};

// The interval of the mean of `count` values with that mean and sample standard deviation.
Interval MeanInterval(double mean, double sample_sd, double count);
// The interval of the mean of `values` (finite values expected).
Interval MeanInterval(const std::vector<double>& values);
// The order-statistic interval of the p-quantile (0 < p < 1) of `values` (finite values
// expected; reordered in place).
Interval QuantileInterval(std::vector<double>& values, double p);

}  // namespace tvc::tuner
