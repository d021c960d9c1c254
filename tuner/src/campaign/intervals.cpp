#include "tvc/tuner/campaign/intervals.hpp"

#include <algorithm>

namespace tvc::tuner {

Interval MeanInterval(double mean, double sample_sd, double count) {
  Interval i;
  if (count < 2.0 || !std::isfinite(mean) || !std::isfinite(sample_sd)) return i;
  const double h = kConfidenceZ * sample_sd / std::sqrt(count);
  i.lo = mean - h;
  i.hi = mean + h;
  return i;
}

Interval MeanInterval(const std::vector<double>& values) {
  const double n = static_cast<double>(values.size());
  if (values.size() < 2) return {};
  double sum = 0.0;
  for (double x : values) sum += x;
  const double mean = sum / n;
  double ss = 0.0;
  for (double x : values) ss += (x - mean) * (x - mean);
  return MeanInterval(mean, std::sqrt(ss / (n - 1.0)), n);
}

Interval QuantileInterval(std::vector<double>& values, double p) {
  Interval i;
  const double n = static_cast<double>(values.size());
  const double spread = kConfidenceZ * std::sqrt(n * p * (1.0 - p));
  const double r = std::floor(n * p - spread), s = std::ceil(n * p + spread);
  if (r < 1.0 || s > n) return i;
  // Two selections, O(n) each: the run's check after every batch stays cheap at 10^7 flights.
  const auto lo = values.begin() + static_cast<std::ptrdiff_t>(r - 1.0);
  const auto hi = values.begin() + static_cast<std::ptrdiff_t>(s - 1.0);
  std::nth_element(values.begin(), lo, values.end());
  i.lo = *lo;
  std::nth_element(lo + 1, hi, values.end());
  i.hi = *hi;
  return i;
}

}  // namespace tvc::tuner
