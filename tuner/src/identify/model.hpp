// The plant of the loop per transverse axis (identify.hpp), templated for Ceres's Jets: one
// segment's predicted gyro rates, driven by the logged commands.
#pragma once

#include <ceres/jet.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "problem.hpp"

namespace tvc::tuner::identify_detail {

// The residuals' low-pass: a 9-row Hann window (half power near a tenth of the row rate: 10 Hz
// at 100 Hz), centred (no phase).
inline constexpr std::array<double, 9> kLowPass = {0.0,    0.1464, 0.5,    0.8536, 1.0,
                                                   0.8536, 0.5,    0.1464, 0.0};

inline double Scalar(double x) { return x; }
template <class T, int N>
double Scalar(const ceres::Jet<T, N>& x) {
  return x.a;
}

// The command of axis `a` at time q (linear between the rows, held before the first and after
// the last); the interval is found on q's value, its weight keeps q's derivatives.
template <class T>
T CommandAt(const IdData& d, const AxisData& ax, const T& q) {
  const double qs = Scalar(q);
  if (qs <= d.t.front()) return T(ax.command.front());
  if (qs >= d.t.back()) return T(ax.command.back());
  const auto it = std::upper_bound(d.t.begin(), d.t.end(), qs);
  const auto i = static_cast<std::size_t>(it - d.t.begin()) - 1;
  const T w = (q - d.t[i]) / (d.t[i + 1] - d.t[i]);
  return T(ax.command[i]) + w * (ax.command[i + 1] - ax.command[i]);
}

// One servo step of length h toward u: the exact first-order lag, its change limited to R h
// (smoothly: R h tanh(change / (R h)), so that the rate limit has a derivative).
// alpha = 1 - exp(-h / tau).
template <class T>
void ServoStep(T& servo, const T& u, const T& alpha, const T& rate, double h) {
  using std::tanh;
  const T change = (u - servo) * alpha;
  const T limit = rate * h;
  servo += limit * tanh(change / limit);
}

// A play element of total width `width` (the servo's deadband and the linkage's backlash): the
// output follows the input only once the input leaves [out - width / 2, out + width / 2].
template <class T>
void PlayStep(const T& in, const T& width, T& out) {
  const T half = T(0.5) * width;
  if (in > out + half) {
    out = in - half;
  } else if (in < out - half) {
    out = in + half;
  }
}

// The residuals (gyro - model) / sigma * sqrt(weight) of segment s on axis a.
// g: ln tau, ln R, D, ln s, play, wind; p: d0, b, incidence offset; w0: the rate at the segment's
// first row.
template <class T>
void SegmentResiduals(const IdData& d, int a, const Segment& s, const T* g, const T* p, const T& w0,
                      double sigma, const std::vector<double>& weight, T* out) {
  using std::exp;
  const AxisData& ax = d.axis[static_cast<std::size_t>(a)];
  const T tau = exp(g[kLnTau]);
  const T rate = exp(g[kLnRate]);
  const T delay = g[kDelay];
  const T scale = exp(g[kLnScale]);
  const T play = g[kPlay];
  const auto first = static_cast<std::size_t>(s.first);
  // The servo from warmup_s before the segment (at rest at its command then).
  const double t_first = d.t[first];
  std::size_t k = first;
  while (k > 0 && t_first - d.t[k - 1] <= d.warmup_s) --k;
  T set = CommandAt(d, ax, T(d.t[k]) - delay);
  T servo = set;
  // One step [t - h, t]: the command at its middle, the servo's lag exact over it.
  double cached_h = -1.0;
  T alpha(0.0);
  auto step = [&](double t, double h) {
    if (h != cached_h) {
      alpha = T(1.0) - exp(-T(h) / tau);
      cached_h = h;
    }
    PlayStep(CommandAt(d, ax, T(t - 0.5 * h) - delay), play, set);
    ServoStep(servo, set, alpha, rate, h);
  };
  auto advance_servo = [&](double t0, double t1) {
    const int steps = std::max(1, static_cast<int>(std::ceil((t1 - t0) / d.substep_s - 1e-9)));
    const double h = (t1 - t0) / steps;
    for (int j = 1; j <= steps; ++j) step(t0 + j * h, h);
  };
  for (; k < first; ++k) advance_servo(d.t[k], d.t[k + 1]);
  T w = w0;
  const int n = s.last - s.first + 1;
  std::vector<T> e(static_cast<std::size_t>(n));
  e[0] = ax.gyro[first] - (w + p[kBias]);
  for (k = first; k < static_cast<std::size_t>(s.last); ++k) {
    const double t0 = d.t[k], t1 = d.t[k + 1];
    const int steps = std::max(1, static_cast<int>(std::ceil((t1 - t0) / d.substep_s - 1e-9)));
    const double h = (t1 - t0) / steps;
    const T drive =
        T(d.stiffness[k]) *
        (ax.incidence[k] + p[kIncidence] + (p[kBias] - ax.pad_bias) * (d.t[k] - d.t.front()) +
         ax.wind_coef[k][0] * g[kWindX] + ax.wind_coef[k][1] * g[kWindY]);
    for (int j = 1; j <= steps; ++j) {
      const T before = servo;
      step(t0 + j * h, h);
      // The gimbal turns the thrust against the axis's rate (rocket_sim.cpp: the torque of a
      // gimbal angle about body x or y is -T l times it); the nozzle's mean over the step.
      const T nozzle = T(0.5) * (before + servo) + p[kZero];
      const T w_mid = w;
      w += (-scale * d.control[k] * nozzle + drive + T(d.damping[k]) * w_mid) * h;
    }
    e[k + 1 - first] = ax.gyro[k + 1] - (w + p[kBias]);
  }
  // The residuals low-passed (the kLowPass window, renormalised at the segment's ends): the
  // vibration's tone aliased into the gyro's rows, and the part of it the controller turned into
  // commands, left out of the comparison.
  constexpr int half = static_cast<int>(kLowPass.size() / 2);
  for (int i = 0; i < n; ++i) {
    T sum(0.0);
    double norm = 0.0;
    for (int j = -half; j <= half; ++j) {
      if (i + j < 0 || i + j >= n) continue;
      const double c = kLowPass[static_cast<std::size_t>(j + half)];
      sum += c * e[static_cast<std::size_t>(i + j)];
      norm += c;
    }
    out[i] = sum * (std::sqrt(weight[first + static_cast<std::size_t>(i)]) / (norm * sigma));
  }
}

}  // namespace tvc::tuner::identify_detail
