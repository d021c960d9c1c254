// Thrust curve tables; see thrust_curve.hpp.
#include "tvc/core/thrust_curve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tvc {

double TrapezoidImpulse(const std::vector<double>& time_s, const std::vector<double>& thrust_n) {
  const std::size_t n = std::min(time_s.size(), thrust_n.size());
  double impulse = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i)
    impulse += 0.5 * (time_s[i + 1] - time_s[i]) * (thrust_n[i] + thrust_n[i + 1]);
  return impulse;
}

ThrustCurve::ThrustCurve(const std::vector<double>& time_s, const std::vector<double>& thrust_n,
                         double scale) {
  if (time_s.size() < 2 || time_s.size() != thrust_n.size()) {
    throw std::runtime_error("thrust curve: needs at least 2 (time, thrust) points");
  }
  if (!(scale >= 0.0) || !std::isfinite(scale)) {
    throw std::runtime_error("thrust curve: thrust scale must be finite and >= 0");
  }
  const std::size_t n = time_s.size();
  time_ = time_s;
  thrust_.resize(n);
  slope_.assign(n, 0.0);
  impulse_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(time_s[i]) || !std::isfinite(thrust_n[i]) || thrust_n[i] < 0.0) {
      throw std::runtime_error("thrust curve: point " + std::to_string(i) + " is invalid");
    }
    if (i > 0 && !(time_s[i] > time_s[i - 1])) {
      throw std::runtime_error("thrust curve: times must be strictly increasing");
    }
    thrust_[i] = scale * thrust_n[i];
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dt = time_[i + 1] - time_[i];
    slope_[i] = (thrust_[i + 1] - thrust_[i]) / dt;
    impulse_[i + 1] = impulse_[i] + 0.5 * dt * (thrust_[i] + thrust_[i + 1]);
  }
}

double ThrustCurve::peak_thrust() const {
  return thrust_.empty() ? 0.0 : *std::max_element(thrust_.begin(), thrust_.end());
}

}  // namespace tvc
