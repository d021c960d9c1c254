// The motor's thrust curve as the flight computer carries it; see firmware_curve.hpp.
#include "tvc/tuner/formats/firmware_curve.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "tvc/core/thrust_curve.hpp"
#include "tvc/fw/config.hpp"

namespace tvc::tuner {

FirmwareThrustCurve SimplifyThrustCurve(const std::vector<double>& time_s,
                                        const std::vector<double>& thrust_n, int max_points) {
  if (max_points < 2) throw std::runtime_error("thrust curve: max_points must be >= 2");
  if (time_s.size() != thrust_n.size() || time_s.size() < 2) {
    throw std::runtime_error("thrust curve: needs at least 2 (time, thrust) points");
  }
  FirmwareThrustCurve c;
  if (!(time_s[0] <= 0.0)) {
    c.time_s.push_back(0.0);
    c.thrust_n.push_back(0.0);
  }
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i]) || (i > 0 && !(time_s[i] > time_s[i - 1]))) {
      throw std::runtime_error(
          fmt::format("thrust curve: time [{}] = {} is not after the one before", i, time_s[i]));
    }
    if (!(thrust_n[i] >= 0.0) || !std::isfinite(thrust_n[i])) {
      throw std::runtime_error(
          fmt::format("thrust curve: thrust [{}] = {} is not >= 0", i, thrust_n[i]));
    }
    c.time_s.push_back(time_s[i]);
    // The flight computer's curve starts from rest at (0, 0); a file's thrust at t = 0 (a step at
    // ignition, e.g. 15.7 N of a 1.3 kN motor) becomes the ramp to its next point.
    c.thrust_n.push_back(i == 0 && time_s[0] <= 0.0 ? 0.0 : thrust_n[i]);
  }
  const double impulse = TrapezoidImpulse(c.time_s, c.thrust_n);
  auto& t = c.time_s;
  auto& f = c.thrust_n;
  // Removing interior point i changes the impulse by the signed area of the triangle
  // (i-1, i, i+1); drop the smallest |change| first (the lowest index on a tie: deterministic).
  const auto change = [&](std::size_t i) {
    const std::size_t a = i - 1, b = i + 1;
    return 0.5 * ((t[i] - t[a]) * (f[a] + f[i]) + (t[b] - t[i]) * (f[i] + f[b]) -
                  (t[b] - t[a]) * (f[a] + f[b]));
  };
  while (t.size() > static_cast<std::size_t>(max_points)) {
    std::size_t best = 1;
    double best_area = std::fabs(change(1));
    for (std::size_t i = 2; i + 1 < t.size(); ++i) {
      const double area = std::fabs(change(i));
      if (area < best_area) {
        best = i;
        best_area = area;
      }
    }
    t.erase(t.begin() + static_cast<std::ptrdiff_t>(best));
    f.erase(f.begin() + static_cast<std::ptrdiff_t>(best));
  }
  const double simplified = TrapezoidImpulse(t, f);
  if (simplified > 0.0 && std::fabs(simplified - impulse) > 1e-3 * impulse) {
    for (double& v : f) v *= impulse / simplified;
  }
  return c;
}

FirmwareThrustCurve FirmwareCurveForAirframe(const Airframe& a) {
  return SimplifyThrustCurve(a.motor_data.time_s, a.motor_data.thrust_n, fw::kMaxThrustCurvePoints);
}

}  // namespace tvc::tuner
