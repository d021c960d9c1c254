// The fit's noise statistics (fit.hpp, "Noise levels"): each channel's noise level from its
// high-frequency content and its resolution, the pad means with their standard errors, and the
// sigmas of the final solve from the residuals.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "problem.hpp"

namespace tvc::tuner::fit_detail {

// Floors of the estimated noise levels: the logs' resolution (1 cm, 0.01 m/s^2, 1 cm/s) over
// sqrt(12), the RMS of a rounding error, so a quantised, noise-free channel gets a finite weight.
constexpr std::array<double, kChannelCount> kSigmaFloor = {0.01 / 3.4641, 0.01 / 3.4641,
                                                           0.01 / 3.4641};

// Noise level of samples y(t) at `idx` from their high-frequency content (see fit.hpp).
double HighFrequencySigma(const std::vector<double>& t, const std::vector<double>& y,
                          const std::vector<int>& idx);

// The rounding error of a quantised channel, resolution / sqrt(12), the resolution taken as the
// smallest non-zero step between consecutive samples at `idx`. A coarse sensor whose noise is
// below its step (an AltOS TeleMetrum's accelerometer: 0.53 m/s^2 steps) repeats values, so the
// high-frequency estimate of its noise comes out near zero; its rounding error is the floor.
double ResolutionSigma(const std::vector<double>& y, const std::vector<int>& idx);

// The pad mean of y over the rows `idx` and its standard error (the sample standard deviation,
// at least `floor`, over the square root of the count); count 0 when idx is empty.
struct PadMean {
  double mean = 0.0;
  double standard_error = 0.0;
  int count = 0;
};
PadMean MeanOfPadRows(const std::vector<double>& y, const std::vector<std::size_t>& idx,
                      double floor);

// Each channel's sigma for the final solve from the residuals at pb.x: the larger of its noise
// level and its residual RMS (model error counted as noise, so the covariance is not
// overconfident), raised for the residuals' lag-one correlation. Outliers are the robust loss's
// business, not the scale's: the residuals are clipped at huber_k times a robust scale (the
// larger of the noise and 1.4826 times their median absolute value) first.
std::array<double, kChannelCount> ChannelSigmas(const Problem& pb,
                                                const std::array<double, kChannelCount>& noise,
                                                double huber_k);

}  // namespace tvc::tuner::fit_detail
