// The Butterworth biquad: DC gain, -3 dB at the cutoff, steady-state reset, NaN hold, invalid
// designs. Gains are measured by driving the filter with a sinusoid and correlating the settled
// output over whole periods (an exact amplitude estimate for a linear filter).
#include <gtest/gtest.h>

#include <cmath>

#include "tvc/fw/filter.hpp"
#include "tvc/fw/units.hpp"

namespace tvc::fw {
namespace {

// Steady-state gain at frequency f: run 2000 samples (the poles' radius is under 0.9 for the
// designs below, so the transient has decayed below 0.9^1000 by the second half), then fit
// a sin + b cos over the last 1000 samples, an integer number of periods for the chosen f.
double MeasuredGain(LowPass2& filter, double fs, double f) {
  filter.Reset(0.0f);
  double s = 0.0, c = 0.0, norm = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const double phase = 2.0 * units::kPi * f * n / fs;
    const float y = filter.Update(static_cast<float>(std::sin(phase)));
    if (n >= 1000) {
      s += y * std::sin(phase);
      c += y * std::cos(phase);
      norm += std::sin(phase) * std::sin(phase);
    }
  }
  return std::hypot(s, c) / norm;
}

TEST(LowPass2, DcGainIsOne) {
  LowPass2 filter(100.0f, 15.0f);
  float y = 0.0f;
  for (int i = 0; i < 500; ++i) y = filter.Update(3.5f);
  // b0 + b1 + b2 = 1 + a1 + a2 exactly in real arithmetic; float coefficients round to 6e-8
  // relative, so the settled output is 3.5 to a few float ulps.
  EXPECT_NEAR(y, 3.5f, 3.5f * 1e-5f);
}

TEST(LowPass2, MinusThreeDecibelsAtTheCutoff) {
  // Pre-warping makes |H(fc)| = 1/sqrt(2) exactly; the measurement's own error is float
  // rounding in 1000-term sums, under 1e-4 relative.
  constexpr double kTolerance = 1e-4;
  for (const double fc : {5.0, 10.0, 20.0, 25.0}) {
    LowPass2 filter(100.0f, static_cast<float>(fc));
    EXPECT_NEAR(MeasuredGain(filter, 100.0, fc), 1.0 / std::sqrt(2.0), kTolerance) << fc;
  }
  // Far above the cutoff the second-order roll-off is 40 dB/decade: at 4 fc below 1/16.
  LowPass2 filter(100.0f, 5.0f);
  EXPECT_LT(MeasuredGain(filter, 100.0, 20.0), 1.0 / 16.0);
}

TEST(LowPass2, ResetIsSteadyState) {
  LowPass2 filter(100.0f, 10.0f);
  filter.Reset(-7.25f);
  for (int i = 0; i < 20; ++i) EXPECT_NEAR(filter.Update(-7.25f), -7.25f, 1e-5f);
}

TEST(LowPass2, NanInputHoldsTheLastOutput) {
  LowPass2 filter(100.0f, 10.0f);
  filter.Reset(0.0f);
  float last = 0.0f;
  for (int i = 0; i < 5; ++i) last = filter.Update(1.0f);
  EXPECT_EQ(filter.Update(NAN), last);
  EXPECT_EQ(filter.Update(INFINITY), last);
  const float next = filter.Update(1.0f);
  EXPECT_TRUE(std::isfinite(next));
  EXPECT_GT(next, last);  // carries on rising toward 1 as if the NaN never came
  filter.Reset(NAN);
  EXPECT_EQ(filter.output(), 0.0f);
}

TEST(LowPass2, InvalidDesignIsPassThrough) {
  const float bad[][2] = {{100.0f, 0.0f}, {100.0f, -1.0f}, {100.0f, 50.0f}, {100.0f, 80.0f},
                          {100.0f, NAN},  {NAN, 10.0f},    {0.0f, 10.0f},   {100.0f, INFINITY}};
  for (const auto& d : bad) {
    LowPass2 filter;
    EXPECT_FALSE(filter.Design(d[0], d[1])) << d[0] << " " << d[1];
    EXPECT_TRUE(filter.pass_through());
    EXPECT_EQ(filter.Update(2.5f), 2.5f);
    EXPECT_EQ(filter.Update(-1.0f), -1.0f);
  }
  LowPass2 good;
  EXPECT_TRUE(good.Design(100.0f, 49.0f));
}

TEST(LowPass2, HugeInputDoesNotLeaveTheFilterInfinite) {
  LowPass2 filter(100.0f, 10.0f);
  filter.Reset(0.0f);
  filter.Update(3e38f);
  filter.Update(3e38f);
  const float y = filter.Update(1.0f);
  EXPECT_TRUE(std::isfinite(y));
}

}  // namespace
}  // namespace tvc::fw
