// Noise and residual statistics shared by the commands that fit models to logs (fit, identify):
// a channel's noise level from its high-frequency content and its resolution, pad means with
// their standard errors, and a residual's sigma raised for its autocorrelation.
#pragma once

#include <cstddef>
#include <vector>

namespace tvc::tuner {

// Noise level of samples y(t) at `idx` from their high-frequency content: each sample against
// the line through its neighbours, the median absolute deviation of those differences (scaled
// for the prediction's own noise) as a normal's sigma.
double HighFrequencySigma(const std::vector<double>& t, const std::vector<double>& y,
                          const std::vector<int>& idx);

// The rounding error of a quantised channel, resolution / sqrt(12), the resolution taken as the
// smallest non-zero step between consecutive samples at `idx`. A coarse sensor whose noise is
// below its step repeats values, so the high-frequency estimate of its noise comes out near zero;
// its rounding error is the floor.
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

// The sigma a weighted least-squares solve should give residuals r (in sample order) so that its
// covariance is not overconfident: the larger of the noise level and their RMS (model error
// counted as noise), raised for their autocorrelation. Outliers are the robust loss's business,
// not the scale's: r is clipped at huber_k times a robust scale (the larger of the noise and
// 1.4826 times the median absolute value) first. Correlated residuals carry less information
// than their count says: with a lag-one autocorrelation rho (clamped to [0, 0.99]) the effective
// count is n (1 - rho) / (1 + rho) (AR(1)), so the sigma is raised by sqrt((1 + rho) / (1 - rho)).
// r empty: the noise level.
double AutocorrelatedSigma(std::vector<double> r, double noise, double huber_k);

// The lag-one autocorrelation of r (clamped to [0, 0.99]; 0 for fewer than 2 samples).
double LagOneCorrelation(const std::vector<double>& r);

}  // namespace tvc::tuner
