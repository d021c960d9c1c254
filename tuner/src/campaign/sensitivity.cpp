#include "tvc/tuner/campaign/sensitivity.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>

#include "tvc/core/math.hpp"
#include "tvc/core/rng.hpp"

namespace tvc::tuner {

namespace {

constexpr double kDeg = 180.0 / kPi;

// S from the (x, y) pairs of the flights listed in `rows` (repeats allowed: a resample).
double IndexOfRows(const std::vector<double>& x, const std::vector<double>& y,
                   std::vector<size_t> rows) {
  const size_t n = rows.size();
  const int bins = SensitivityBins(n);
  // Sorted by x; ties by flight so that the bins are a function of the data alone.
  std::sort(rows.begin(), rows.end(),
            [&](size_t a, size_t b) { return x[a] < x[b] || (x[a] == x[b] && a < b); });
  double total = 0.0;
  for (size_t r : rows) total += y[r];
  const double mean = total / static_cast<double>(n);
  double ss_total = 0.0, ss_between = 0.0;
  for (int b = 0; b < bins; ++b) {
    const size_t lo = n * static_cast<size_t>(b) / static_cast<size_t>(bins);
    const size_t hi = n * static_cast<size_t>(b + 1) / static_cast<size_t>(bins);
    double sum = 0.0;
    for (size_t k = lo; k < hi; ++k) sum += y[rows[k]];
    const double bin_mean = sum / static_cast<double>(hi - lo);
    ss_between += static_cast<double>(hi - lo) * (bin_mean - mean) * (bin_mean - mean);
  }
  for (size_t r : rows) ss_total += (y[r] - mean) * (y[r] - mean);
  if (!(ss_total > 0.0)) return 0.0;
  const double ss_within = ss_total - ss_between;
  const double noise = static_cast<double>(bins - 1) * ss_within / static_cast<double>(n - bins);
  return (ss_between - noise) / ss_total;
}

}  // namespace

const std::vector<DrawnInput>& DrawnInputs() {
  static const std::vector<DrawnInput> inputs{
      {"thrust_scale", "", [](const Disturbances& d) { return d.vehicle.thrust_scale; }},
      {"burn_time_scale", "", [](const Disturbances& d) { return d.vehicle.burn_time_scale; }},
      {"thrust_shape_warp", "", [](const Disturbances& d) { return d.vehicle.shape_warp; }},
      {"ignition_delay", "s", [](const Disturbances& d) { return d.vehicle.ignition_delay_s; }},
      {"misalignment", "deg",
       [](const Disturbances& d) { return d.vehicle.misalignment_rad * kDeg; }},
      {"thrust_offset", "mm",
       [](const Disturbances& d) { return d.vehicle.thrust_offset_m * 1e3; }},
      {"mass_scale", "", [](const Disturbances& d) { return d.vehicle.mass_scale; }},
      {"inertia_scale", "", [](const Disturbances& d) { return d.vehicle.inertia_scale; }},
      {"cd_scale", "", [](const Disturbances& d) { return d.vehicle.cd_scale; }},
      {"cg_shift", "mm", [](const Disturbances& d) { return d.vehicle.cg_shift_m * 1e3; }},
      {"pivot_shift", "mm", [](const Disturbances& d) { return d.vehicle.pivot_shift_m * 1e3; }},
      {"rail_tilt", "deg", [](const Disturbances& d) { return d.vehicle.rail_tilt_rad * kDeg; }},
      {"gimbal_zero_x", "deg",
       [](const Disturbances& d) { return d.gimbal_zero_offset_rad[0] * kDeg; }},
      {"gimbal_zero_y", "deg",
       [](const Disturbances& d) { return d.gimbal_zero_offset_rad[1] * kDeg; }},
      {"imu_mounting_x", "deg",
       [](const Disturbances& d) { return d.imu_mounting_rotvec_rad[0] * kDeg; }},
      {"imu_mounting_y", "deg",
       [](const Disturbances& d) { return d.imu_mounting_rotvec_rad[1] * kDeg; }},
      {"imu_mounting_z", "deg",
       [](const Disturbances& d) { return d.imu_mounting_rotvec_rad[2] * kDeg; }},
      {"wind_speed", "m/s", [](const Disturbances& d) { return d.wind.speed_mps; }},
      {"wind_from", "deg", [](const Disturbances& d) { return d.wind.from_direction_rad * kDeg; }},
      {"turbulence_scale", "", [](const Disturbances& d) { return d.wind.turbulence_scale; }},
      {"servo_rate_scale", "", [](const Disturbances& d) { return d.gimbal.rate_limit_scale; }},
      {"servo_lag_scale", "", [](const Disturbances& d) { return d.gimbal.time_constant_scale; }},
      {"servo_extra_deadband", "deg",
       [](const Disturbances& d) { return d.gimbal.extra_deadband_deg; }},
      {"servo_backlash", "deg", [](const Disturbances& d) { return d.gimbal.backlash_deg; }},
      {"servo_frame_rate", "Hz", [](const Disturbances& d) { return d.gimbal.update_hz; }},
      {"servo_frame_phase", "", [](const Disturbances& d) { return d.gimbal.update_phase; }},
      {"linkage_gain_x", "", [](const Disturbances& d) { return d.gimbal.linkage_gain[0]; }},
      {"linkage_gain_y", "", [](const Disturbances& d) { return d.gimbal.linkage_gain[1]; }},
      {"imu_latency", "ms", [](const Disturbances& d) { return d.imu_timing.latency_s * 1e3; }},
      {"vibration_scale", "", [](const Disturbances& d) { return d.vibration.scale; }},
      {"vibration_tone", "Hz", [](const Disturbances& d) { return d.vibration.frequency_hz; }},
  };
  return inputs;
}

int SensitivityBins(size_t n) {
  return std::clamp(static_cast<int>(std::sqrt(static_cast<double>(n)) / 2.0), 2, 50);
}

double FirstOrderIndex(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2 * static_cast<size_t>(SensitivityBins(x.size())))
    throw std::invalid_argument("FirstOrderIndex: too few flights, or x and y of other lengths");
  std::vector<size_t> rows(x.size());
  std::iota(rows.begin(), rows.end(), size_t{0});
  return IndexOfRows(x, y, std::move(rows));
}

std::vector<InputIndex> RankInputs(const std::vector<std::vector<double>>& inputs,
                                   const std::vector<double>& y,
                                   const SensitivityOptions& options) {
  const size_t n = y.size();
  std::vector<InputIndex> all(inputs.size());
  std::vector<char> spread(inputs.size(), 0);
  // Inputs on threads; resample r is drawn from (seed, r) for every input, so the inputs are
  // compared on the same resamples and the result does not depend on the thread count.
#pragma omp parallel for schedule(dynamic, 1) \
    num_threads(options.threads > 0 ? options.threads : omp_get_max_threads())
  for (size_t i = 0; i < inputs.size(); ++i) {
    const std::vector<double>& x = inputs[i];
    if (std::adjacent_find(x.begin(), x.end(), std::not_equal_to<>()) == x.end()) continue;
    spread[i] = 1;
    InputIndex& s = all[i];
    s.input = i;
    s.index = FirstOrderIndex(x, y);
    double sum = 0.0, sum2 = 0.0;
    std::vector<size_t> rows(n);
    for (int r = 0; r < options.resamples; ++r) {
      Rng rng(options.seed, static_cast<uint64_t>(r));
      for (size_t& row : rows)
        row = std::min(n - 1, static_cast<size_t>(rng.Uniform() * static_cast<double>(n)));
      const double v = IndexOfRows(x, y, rows);
      sum += v;
      sum2 += v * v;
    }
    const double count = static_cast<double>(options.resamples);
    s.sigma =
        count > 1.0 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / count) / (count - 1.0))) : 0.0;
  }
  std::vector<InputIndex> out;
  for (size_t i = 0; i < inputs.size(); ++i)
    if (spread[i]) out.push_back(all[i]);
  std::stable_sort(out.begin(), out.end(),
                   [](const InputIndex& a, const InputIndex& b) { return a.index > b.index; });
  return out;
}

}  // namespace tvc::tuner
