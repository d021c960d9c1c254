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

// f(x) with the derivative df at x's value, for a double or a Jet (the chain rule by hand: one
// libm call on the value instead of a Jet's several).
inline double ApplyScalar(double, double f, double) { return f; }
template <class T, int N>
ceres::Jet<T, N> ApplyScalar(const ceres::Jet<T, N>& x, double f, double df) {
  return ceres::Jet<T, N>(f, df * x.v);
}

// The servo's horn over dt with its set point held: the exact first-order lag (decay =
// exp(-dt / tau)), the change limited to R dt as the servo clips it, smoothly so that the limit has
// a derivative: change (1 + (change / (R dt))^8)^(-1/8), within 1 % of the clip below 0.6 R dt and
// 8 % at it (a tanh's 24 % there would read a slower servo).
template <class T>
void HornStep(T& horn, const T& set, const T& decay, const T& rate, const T& dt) {
  const T change = (set - horn) * (T(1.0) - decay);
  const T x = change / (rate * dt);
  // g(x) = (1 + x^8)^(-1/8), g'(x) = -x^7 (1 + x^8)^(-9/8); far past the knee 1 / |x| (the
  // clip itself, within 1e-6), where x^8 would overflow.
  const double xs = Scalar(x);
  double g, dg;
  if (std::abs(xs) > 4.0) {
    g = 1.0 / std::abs(xs);
    dg = -g / xs;
  } else {
    const double x2 = xs * xs, x4 = x2 * x2, x8 = x4 * x4;
    g = std::pow(1.0 + x8, -0.125);
    dg = -x4 * x2 * xs * g / (1.0 + x8);
  }
  horn += change * ApplyScalar(x, g, dg);
}

// exp(-dt / tau) for the few step lengths a segment has (a substep, and the two parts of one split
// by a latch at a fixed offset in the tick), keyed by the step's data part and the sign with which
// the latch delay enters it (dt = key + sign L).
template <class T>
class DecayCache {
 public:
  DecayCache(const T& tau, const T& latch) : tau_(tau), latch_(latch) {}
  T Get(double key, int sign) {
    for (int i = 0; i < n_; ++i)
      if (key_[i] == key && sign_[i] == sign) return value_[i];
    using std::exp;
    const T dt = Dt(key, sign);
    const T v = exp(-dt / tau_);
    if (n_ < kSize) {
      key_[n_] = key;
      sign_[n_] = sign;
      value_[n_] = v;
      ++n_;
    }
    return v;
  }
  T Dt(double key, int sign) const {
    return sign == 0 ? T(key) : sign > 0 ? T(key) + latch_ : T(key) - latch_;
  }

 private:
  static constexpr int kSize = 8;
  T tau_, latch_;
  double key_[kSize] = {};
  int sign_[kSize] = {};
  T value_[kSize];
  int n_ = 0;
};

// The residuals (gyro - model) / sigma * sqrt(weight) of segment s on axis a.
// g: ln tau, ln R, L, ln s, deadband, wind, backlash; p: d0, b, incidence offset; w0: the rate at
// the segment's first row; m0: the segment's moment.
//
// The chain as the servo driver has it (gimbal_actuator.hpp): row j's command, as the driver
// latches it (rounded to the servo's resolution, clamped: AxisData::latched), takes effect at
// t_j + L and holds until the next (the model's time is the gyro's: L is the IMU's age of the
// row's rates plus the driver's wait for its frame); the servo's deadband moves its set point;
// the horn follows with the lag and the rate limit, exactly between the latches; the linkage's
// backlash lies between horn and nozzle.
template <class T>
void SegmentResiduals(const IdData& d, int a, const Segment& s, const T* g, const T* p, const T& w0,
                      const T& m0, double sigma, const std::vector<double>& weight, T* out) {
  using std::exp;
  const AxisData& ax = d.axis[static_cast<std::size_t>(a)];
  const T tau = exp(g[kLnTau]);
  const T rate = exp(g[kLnRate]);
  const T latch = g[kDelay];
  const T scale = exp(g[kLnScale]);
  const T deadband = g[kPlay];
  const T backlash = g[kBacklash];
  const auto first = static_cast<std::size_t>(s.first);
  const double latch_s = Scalar(latch);
  // The servo from warmup_s before the segment, at rest at the command latched then.
  const double t_first = d.t[first];
  std::size_t k = first;
  while (k > 0 && t_first - d.t[k - 1] <= d.warmup_s) --k;
  // row: the latest row whose command has been latched by time t (t_row + L <= t).
  auto latched_row = [&](double t) -> std::ptrdiff_t {
    const auto it = std::upper_bound(d.t.begin(), d.t.end(), t - latch_s);
    return static_cast<std::ptrdiff_t>(it - d.t.begin()) - 1;
  };
  std::ptrdiff_t row = std::max<std::ptrdiff_t>(0, latched_row(d.t[k]));
  T set(ax.latched[static_cast<std::size_t>(row)]);
  T horn = set, link = set;
  // Advances the chain to time t1 (from t0), taking the latches on the way. A step's length is
  // its data part plus 0, +L (from a boundary to a latch) or -L (from a latch to a boundary);
  // between two latches (a step longer than a tick) it is data alone.
  DecayCache<T> decay(tau, latch);
  auto advance = [&](double t0, double t1) {
    double from = t0;   // the data part of the step's start
    int from_sign = 0;  // 1: the start is the latch at `from` + L
    while (row + 1 < static_cast<std::ptrdiff_t>(d.t.size()) &&
           d.t[static_cast<std::size_t>(row + 1)] + latch_s <= t1) {
      ++row;
      const double at = d.t[static_cast<std::size_t>(row)];  // the latch is at `at` + L
      const double key = at - from;
      const int sign = 1 - from_sign;
      const T dt = decay.Dt(key, sign);
      if (Scalar(dt) > 0.0) {
        HornStep(horn, set, decay.Get(key, sign), rate, dt);
        PlayStep(horn, backlash, link);
      }
      from = at;
      from_sign = 1;
      PlayStep(T(ax.latched[static_cast<std::size_t>(row)]), deadband, set);
    }
    const double key = t1 - from;
    const int sign = -from_sign;
    const T dt = decay.Dt(key, sign);
    if (Scalar(dt) > 0.0) {
      HornStep(horn, set, decay.Get(key, sign), rate, dt);
      PlayStep(horn, backlash, link);
    }
  };
  for (; k < first; ++k) advance(d.t[k], d.t[k + 1]);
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
             ax.wind_coef[k][0] * g[kWindX] + ax.wind_coef[k][1] * g[kWindY]) +
        m0;
    for (int i = 1; i <= steps; ++i) {
      const T before = link;
      advance(t0 + (i - 1) * h, t0 + i * h);
      // The gimbal turns the thrust against the axis's rate (rocket_sim.cpp: the torque of a
      // gimbal angle about body x or y is -T l times it); the nozzle's mean over the step.
      const T nozzle = T(0.5) * (before + link) + p[kZero];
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
