// The motor's thrust curve as the flight computer carries it; see firmware_curve.hpp.
#include "tvc/tuner/formats/firmware_curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <queue>
#include <stdexcept>
#include <utility>
#include <vector>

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
  // Removing interior point i changes the impulse by the signed area of the triangle it makes
  // with its neighbours; each round drops the point of the smallest |change| (the lowest index
  // on a tie: deterministic). A heap of (|change|, index) with stale entries skipped makes that
  // O(n log n) for a curve of any length (a motor file may hold 10^5 points); the points and the
  // arithmetic are those of the plain scan over the remaining points.
  const std::size_t n = t.size();
  std::vector<std::size_t> prev(n), next(n);
  for (std::size_t i = 0; i < n; ++i) {
    prev[i] = i - 1;  // unused at i = 0
    next[i] = i + 1;
  }
  const auto change = [&](std::size_t i) {
    const std::size_t a = prev[i], b = next[i];
    return std::fabs(0.5 * ((t[i] - t[a]) * (f[a] + f[i]) + (t[b] - t[i]) * (f[i] + f[b]) -
                            (t[b] - t[a]) * (f[a] + f[b])));
  };
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  std::vector<double> area(n, 0.0);
  std::vector<char> kept(n, 1);
  for (std::size_t i = 1; i + 1 < n; ++i) heap.emplace(area[i] = change(i), i);
  for (std::size_t left = n; left > static_cast<std::size_t>(max_points);) {
    const auto [a, i] = heap.top();
    heap.pop();
    if (!kept[i] || a != area[i]) continue;  // removed, or its neighbours changed since
    kept[i] = 0;
    --left;
    const std::size_t p = prev[i], q = next[i];
    next[p] = q;
    prev[q] = p;
    if (p > 0) heap.emplace(area[p] = change(p), p);
    if (q + 1 < n) heap.emplace(area[q] = change(q), q);
  }
  std::size_t out = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!kept[i]) continue;
    t[out] = t[i];
    f[out] = f[i];
    ++out;
  }
  t.resize(out);
  f.resize(out);
  const double simplified = TrapezoidImpulse(t, f);
  if (simplified > 0.0 && std::fabs(simplified - impulse) > 1e-3 * impulse) {
    for (double& v : f) v *= impulse / simplified;
  }
  return c;
}

FirmwareDragCurve SimplifyDragCurve(const std::vector<std::array<double, 2>>& cd_mach,
                                    int max_points) {
  if (max_points < 2) throw std::runtime_error("drag curve: max_points must be >= 2");
  if (cd_mach.empty()) throw std::runtime_error("drag curve: needs at least one point");
  const std::size_t n = cd_mach.size();
  std::vector<char> kept(n, 0);
  kept.front() = kept.back() = 1;
  std::size_t count = n == 1 ? 1 : 2;
  // The C_d at point i of the curve through the kept points (i between kept a and b).
  const auto interpolated = [&](std::size_t a, std::size_t b, std::size_t i) {
    const double w = (cd_mach[i][0] - cd_mach[a][0]) / (cd_mach[b][0] - cd_mach[a][0]);
    return cd_mach[a][1] + w * (cd_mach[b][1] - cd_mach[a][1]);
  };
  // Every given point's distance from the curve through the kept ones, and the farthest.
  const auto farthest = [&](double* error) {
    std::size_t best = n;
    *error = 0.0;
    for (std::size_t a = 0, b = 1; b < n; ++b) {
      if (!kept[b]) continue;
      for (std::size_t i = a + 1; i < b; ++i) {
        const double e = std::fabs(cd_mach[i][1] - interpolated(a, b, i));
        if (e > *error) {
          *error = e;
          best = i;
        }
      }
      a = b;
    }
    return best;
  };
  double error = 0.0;
  if (n <= static_cast<std::size_t>(max_points)) {
    std::fill(kept.begin(), kept.end(), 1);
    count = n;
  } else {
    for (std::size_t i = farthest(&error); i < n && count < static_cast<std::size_t>(max_points);
         i = farthest(&error)) {
      kept[i] = 1;
      ++count;
    }
    (void)farthest(&error);
  }
  FirmwareDragCurve c;
  c.given_points = n;
  c.max_cd_error = error;
  for (std::size_t i = 0; i < n; ++i) {
    if (!kept[i]) continue;
    c.mach.push_back(cd_mach[i][0]);
    c.ratio.push_back(cd_mach[i][1] / cd_mach.front()[1]);
  }
  return c;
}

FirmwareThrustCurve FirmwareCurveForAirframe(const Airframe& a) {
  return SimplifyThrustCurve(a.motor_data.time_s, a.motor_data.thrust_n, fw::kMaxThrustCurvePoints);
}

}  // namespace tvc::tuner
