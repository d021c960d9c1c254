// The residual statistics shared by fit and identify (tvc/tuner/base/residual_stats.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tvc/core/rng.hpp"
#include "tvc/tuner/base/residual_stats.hpp"

namespace tvc::tuner {
namespace {

// An AR(1) series x_k = rho x_{k-1} + e_k with unit innovations: its RMS is 1 / sqrt(1 - rho^2).
std::vector<double> Ar1(double rho, int n, uint64_t seed) {
  Rng rng(seed, 0);
  std::vector<double> x(static_cast<std::size_t>(n));
  double prev = 0.0;
  for (double& v : x) {
    v = rho * prev + rng.Normal();
    prev = v;
  }
  return x;
}

TEST(ResidualStats, WhiteResidualsKeepTheirRms) {
  const std::vector<double> r = Ar1(0.0, 20000, 1);
  // The lag-one correlation of 20000 white samples: 0 +- 1 / sqrt(20000) = 0.007.
  EXPECT_LT(LagOneCorrelation(r), 0.03);
  EXPECT_NEAR(AutocorrelatedSigma(r, 0.1, 100.0), 1.0, 0.05);
}

TEST(ResidualStats, CorrelatedResidualsAreRaisedByTheAr1Factor) {
  const double rho = 0.5;
  const std::vector<double> r = Ar1(rho, 20000, 2);
  EXPECT_NEAR(LagOneCorrelation(r), rho, 0.03);
  // RMS 1 / sqrt(1 - rho^2) times sqrt((1 + rho) / (1 - rho)).
  const double want = std::sqrt((1.0 + rho) / (1.0 - rho)) / std::sqrt(1.0 - rho * rho);
  EXPECT_NEAR(AutocorrelatedSigma(r, 0.1, 100.0), want, 0.05 * want);
  // Never below the noise level.
  EXPECT_DOUBLE_EQ(AutocorrelatedSigma({}, 0.3, 3.0), 0.3);
}

}  // namespace
}  // namespace tvc::tuner
