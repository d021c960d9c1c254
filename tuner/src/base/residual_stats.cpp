// Noise and residual statistics; see residual_stats.hpp.
#include "tvc/tuner/base/residual_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace tvc::tuner {

double HighFrequencySigma(const std::vector<double>& t, const std::vector<double>& y,
                          const std::vector<int>& idx) {
  std::vector<double> e;
  for (std::size_t i = 1; i + 1 < idx.size(); ++i) {
    const auto a = static_cast<std::size_t>(idx[i - 1]);
    const auto b = static_cast<std::size_t>(idx[i]);
    const auto c = static_cast<std::size_t>(idx[i + 1]);
    const double w = (t[b] - t[a]) / (t[c] - t[a]);
    const double pred = (1.0 - w) * y[a] + w * y[c];
    e.push_back(std::abs(y[b] - pred) / std::sqrt(1.0 + (1.0 - w) * (1.0 - w) + w * w));
  }
  if (e.empty()) return 0.0;
  const auto mid = e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2);
  std::nth_element(e.begin(), mid, e.end());
  return 1.4826 * *mid;  // median absolute deviation of a normal -> its sigma
}

double ResolutionSigma(const std::vector<double>& y, const std::vector<int>& idx) {
  double step = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < idx.size(); ++i) {
    const double d =
        std::abs(y[static_cast<std::size_t>(idx[i])] - y[static_cast<std::size_t>(idx[i - 1])]);
    if (d > 0.0) step = std::min(step, d);
  }
  return std::isfinite(step) ? step / std::sqrt(12.0) : 0.0;
}

PadMean MeanOfPadRows(const std::vector<double>& y, const std::vector<std::size_t>& idx,
                      double floor) {
  PadMean m;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (const std::size_t i : idx) {
    sum += y[i];
    sum_sq += y[i] * y[i];
    ++m.count;
  }
  if (m.count < 2) return m;
  m.mean = sum / m.count;
  const double var = std::max(0.0, sum_sq / m.count - m.mean * m.mean) * m.count / (m.count - 1);
  m.standard_error = std::max(std::sqrt(var), floor) / std::sqrt(m.count);
  return m;
}

double LagOneCorrelation(const std::vector<double>& r) {
  double sq = 0.0;
  double lag1 = 0.0;
  for (std::size_t j = 0; j < r.size(); ++j) {
    sq += r[j] * r[j];
    if (j > 0) lag1 += r[j] * r[j - 1];
  }
  return sq > 0.0 ? std::clamp(lag1 / sq, 0.0, 0.99) : 0.0;
}

double AutocorrelatedSigma(std::vector<double> r, double noise, double huber_k) {
  if (r.empty()) return noise;
  std::vector<double> abs_r(r.size());
  std::transform(r.begin(), r.end(), abs_r.begin(), [](double x) { return std::abs(x); });
  const auto mid = abs_r.begin() + static_cast<std::ptrdiff_t>(abs_r.size() / 2);
  std::nth_element(abs_r.begin(), mid, abs_r.end());
  const double cut = huber_k * std::max(noise, 1.4826 * *mid);
  double sq = 0.0;
  for (double& x : r) {
    x = std::clamp(x, -cut, cut);
    sq += x * x;
  }
  const double rho = LagOneCorrelation(r);
  return std::max(noise, std::sqrt(sq / static_cast<double>(r.size()))) *
         std::sqrt((1.0 + rho) / (1.0 - rho));
}

}  // namespace tvc::tuner
