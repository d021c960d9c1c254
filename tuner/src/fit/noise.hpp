// The fit's noise statistics (fit.hpp, "Noise levels"): each channel's noise level from its
// high-frequency content and its resolution, the pad means with their standard errors, and the
// sigmas of the final solve from the residuals.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "problem.hpp"
#include "tvc/tuner/base/residual_stats.hpp"

namespace tvc::tuner::fit_detail {

// Floors of the estimated noise levels: the logs' resolution (1 cm, 0.01 m/s^2, 1 cm/s) over
// sqrt(12), the RMS of a rounding error, so a quantised, noise-free channel gets a finite weight.
constexpr std::array<double, kChannelCount> kSigmaFloor = {0.01 / 3.4641, 0.01 / 3.4641,
                                                           0.01 / 3.4641};

// The shared statistics (base/residual_stats.hpp).
using tvc::tuner::HighFrequencySigma;
using tvc::tuner::MeanOfPadRows;
using tvc::tuner::PadMean;
using tvc::tuner::ResolutionSigma;

// Each channel's sigma for the final solve from the residuals at pb.x: the larger of its noise
// level and its residual RMS (model error counted as noise, so the covariance is not
// overconfident), raised for the residuals' lag-one correlation. Outliers are the robust loss's
// business, not the scale's: the residuals are clipped at huber_k times a robust scale (the
// larger of the noise and 1.4826 times their median absolute value) first.
std::array<double, kChannelCount> ChannelSigmas(const Problem& pb,
                                                const std::array<double, kChannelCount>& noise,
                                                double huber_k);

}  // namespace tvc::tuner::fit_detail
