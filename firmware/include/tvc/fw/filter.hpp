// Second-order Butterworth low-pass as one biquad (the design document's "digital Butterworth
// filter", docs/DESIGN.md).
//
// Design: the analogue prototype H(s) = wc^2 / (s^2 + sqrt(2) wc s + wc^2) through the bilinear
// transform pre-warped at the cutoff, K = tan(pi fc / fs):
//   b0 = K^2 / (1 + sqrt(2) K + K^2), b1 = 2 b0, b2 = b0,
//   a1 = 2 (K^2 - 1) / (1 + sqrt(2) K + K^2), a2 = (1 - sqrt(2) K + K^2) / (1 + sqrt(2) K + K^2),
//   y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2]   (direct form I).
// Pre-warping puts the -3 dB point exactly at fc; the DC gain is exactly 1. As in PX4's
// LowPassFilter2p: an invalid design (fc <= 0, fc >= fs/2, anything not finite) is a pass-through,
// Reset(v) puts the filter in steady state at v, and a non-finite input never propagates (the
// filter holds its last output).
#pragma once

#include <cmath>

#include "tvc/fw/units.hpp"

namespace tvc::fw {

template <typename T>
struct Biquad {
  T b0 = T(1);  // defaults: the pass-through
  T b1 = T(0);
  T b2 = T(0);
  T a1 = T(0);
  T a2 = T(0);
};
using BiquadCoefficients = Biquad<float>;  // what the flight software runs

// The Butterworth design above in the scalar T; the pass-through for an invalid (sample rate,
// cutoff). The flight software designs in float at run time; the header writer prints the double
// design (round-trip exact), so a header's coefficients have a DC gain of 1 to double rounding.
template <typename T>
Biquad<T> DesignButterworth(T sample_hz, T cutoff_hz) {
  const bool valid = std::isfinite(sample_hz) && std::isfinite(cutoff_hz) && sample_hz > T(0) &&
                     cutoff_hz > T(0) && cutoff_hz < T(0.5) * sample_hz;
  if (!valid) return {};
  const T pi = T(units::kPi);
  const T sqrt2 = T(1.41421356237309504880);
  const T k = std::tan(pi * cutoff_hz / sample_hz);
  const T k2 = k * k;
  const T norm = T(1) / (T(1) + sqrt2 * k + k2);
  Biquad<T> c;
  c.b0 = k2 * norm;
  c.b1 = T(2) * c.b0;
  c.b2 = c.b0;
  c.a1 = T(2) * (k2 - T(1)) * norm;
  c.a2 = (T(1) - sqrt2 * k + k2) * norm;
  const bool finite = std::isfinite(c.b0) && std::isfinite(c.a1) && std::isfinite(c.a2);
  return finite ? c : Biquad<T>{};
}

inline BiquadCoefficients DesignButterworthLowPass(float sample_hz, float cutoff_hz) {
  return DesignButterworth<float>(sample_hz, cutoff_hz);
}

class LowPass2 {
 public:
  LowPass2() = default;
  LowPass2(float sample_hz, float cutoff_hz) { Design(sample_hz, cutoff_hz); }

  // Returns false (and becomes a pass-through) for an invalid design. Keeps the filter's state.
  bool Design(float sample_hz, float cutoff_hz);
  void SetCoefficients(const BiquadCoefficients& c) { c_ = c; }
  const BiquadCoefficients& coefficients() const { return c_; }
  bool pass_through() const { return c_.b0 == 1.0f && c_.b1 == 0.0f && c_.b2 == 0.0f; }

  float Update(float x);
  void Reset(float value);
  float output() const { return y1_; }

 private:
  BiquadCoefficients c_;
  float x1_ = 0.0f, x2_ = 0.0f, y1_ = 0.0f, y2_ = 0.0f;
};

}  // namespace tvc::fw
