// Tests of the Dryden turbulence generator against the MIL-F-8785C scales and spectra.
//
// The statistics check: at fixed height and airspeed, the sampled variance of u, v, w must be
// within 10 % of sigma^2, and the correlation length read off the sampled autocorrelation within
// 10 % of L. The correlation functions are R_u = sigma^2 exp(-xi/L_u) (1/e at xi = L_u) and
// R_v = sigma^2 (1 - xi/(2 L_v)) exp(-xi/L_v) (1/(2e) at xi = L_v), so L is the lag where the
// normalised autocorrelation crosses those values.
//
// Sizing: for a record N_L correlation lengths long, the sample variance of such a process has a
// relative standard error of about sqrt(2 / N_L), and the sample autocorrelation near lag L one of
// about sqrt(0.6 / N_L) (Bartlett's formula for an exponential correlation); dividing by the slope
// of rho there (1/(e L) for u, 1/(e L) for v and w) gives a relative lag error of about
// e sqrt(0.6 / N_L). With N_L >= 16000 for every component these are 1.1 % and 1.7 %: 10 % is
// more than 5 standard errors, while a wrong filter (a factor sqrt(2) in the noise, T = 2 L / V)
// misses by far more. Ten or more samples per correlation length keep the linear interpolation
// between lags well under 0.1 % in the lag. About 1.1 million filter steps: well under a second.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tvc/core/dryden.hpp"
#include "tvc/core/math.hpp"

namespace tvc {
namespace {

TEST(DrydenScales, LowAltitudeFormulas) {
  const double h_ft = 164.0;
  const double w20 = 8.0;
  const DrydenParams p = DrydenScales(h_ft * kFoot, w20);
  const double base = 0.177 + 0.000823 * h_ft;
  EXPECT_NEAR(p.L_w, h_ft * kFoot, 1e-9);
  EXPECT_NEAR(p.L_u, h_ft / std::pow(base, 1.2) * kFoot, 1e-9);
  EXPECT_DOUBLE_EQ(p.L_v, p.L_u);
  EXPECT_NEAR(p.sigma_w, 0.1 * w20, 1e-12);
  EXPECT_NEAR(p.sigma_u, 0.1 * w20 / std::pow(base, 0.4), 1e-12);
  EXPECT_DOUBLE_EQ(p.sigma_v, p.sigma_u);
}

TEST(DrydenScales, ContinuousAcrossTheAltitudeBands) {
  // At 1000 ft the low-altitude model is isotropic with L = 1000 ft (0.177 + 0.823 = 1), and the
  // blend reaches the medium/high-altitude 1750 ft at 2000 ft.
  const double w20 = 6.0;
  const DrydenParams at1000 = DrydenScales(1000.0 * kFoot, w20);
  EXPECT_NEAR(at1000.L_u, 1000.0 * kFoot, 1e-6);
  EXPECT_NEAR(at1000.L_w, 1000.0 * kFoot, 1e-6);
  EXPECT_NEAR(at1000.sigma_u, at1000.sigma_w, 1e-12);
  const DrydenParams below = DrydenScales(999.999 * kFoot, w20);
  const DrydenParams above = DrydenScales(1000.001 * kFoot, w20);
  EXPECT_NEAR(below.L_u, above.L_u, 1e-3);
  EXPECT_NEAR(DrydenScales(1500.0 * kFoot, w20).L_v, 1375.0 * kFoot, 1e-6);
  EXPECT_NEAR(DrydenScales(1999.999 * kFoot, w20).L_w, 1750.0 * kFoot, 1e-3);
  const DrydenParams high = DrydenScales(5000.0 * kFoot, w20);
  EXPECT_NEAR(high.L_u, 1750.0 * kFoot, 1e-9);
  EXPECT_NEAR(high.L_w, 1750.0 * kFoot, 1e-9);
  EXPECT_NEAR(high.sigma_v, 0.1 * w20, 1e-12);
}

TEST(DrydenScales, HeldNearTheGroundAndSafeOnNaN) {
  const DrydenParams ground = DrydenScales(0.0, 5.0);
  const DrydenParams ten_ft = DrydenScales(10.0 * kFoot, 5.0);
  EXPECT_DOUBLE_EQ(ground.L_w, ten_ft.L_w);
  EXPECT_GT(ground.L_w, 0.0);
  const DrydenParams nan = DrydenScales(std::nan(""), 5.0);
  EXPECT_TRUE(std::isfinite(nan.L_u) && std::isfinite(nan.sigma_u));
}

struct Record {
  std::vector<double> u, v, w;
};

Record Generate(double dt, double V, const DrydenParams& p, int n, uint64_t seed) {
  DrydenTurbulence turb(Rng(seed, 0));
  Record r;
  r.u.reserve(n);
  r.v.reserve(n);
  r.w.reserve(n);
  for (int i = 0; i < n; ++i) {
    turb.Step(dt, V, p);
    const Eigen::Vector3d x = turb.uvw();
    r.u.push_back(x.x());
    r.v.push_back(x.y());
    r.w.push_back(x.z());
  }
  return r;
}

double Variance(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size());
}

// Lag (in samples, linearly interpolated) where the normalised autocorrelation drops to `target`,
// searched by bisection over [0, max_lag] (both correlation functions fall monotonically there).
double CrossingLag(const std::vector<double>& x, double target, int max_lag) {
  const size_t n = x.size();
  double m = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(n);
  std::vector<double> d(n);
  for (size_t i = 0; i < n; ++i) d[i] = x[i] - m;
  auto cov = [&](int k) {
    double s = 0.0;
    for (size_t i = 0; i + k < n; ++i) s += d[i] * d[i + k];
    return s;
  };
  const double c0 = cov(0);
  int lo = 0;  // rho(lo) > target
  int hi = max_lag;
  if (cov(hi) / c0 > target) return -1.0;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (cov(mid) / c0 > target ? lo : hi) = mid;
  }
  const double r_lo = cov(lo) / c0;
  const double r_hi = cov(hi) / c0;
  return lo + (r_lo - target) / (r_lo - r_hi);
}

void CheckStatistics(double h_m, double V, double step_m, int n) {
  const double w20 = 10.0;
  const DrydenParams p = DrydenScales(h_m, w20);
  const double dt = step_m / V;
  const Record r = Generate(dt, V, p, n, 31);
  constexpr double kTol = 0.10;
  EXPECT_NEAR(Variance(r.u) / (p.sigma_u * p.sigma_u), 1.0, kTol);
  EXPECT_NEAR(Variance(r.v) / (p.sigma_v * p.sigma_v), 1.0, kTol);
  EXPECT_NEAR(Variance(r.w) / (p.sigma_w * p.sigma_w), 1.0, kTol);
  const double e = std::exp(1.0);
  auto lag_m = [&](const std::vector<double>& x, double L, double target) {
    return step_m * CrossingLag(x, target, static_cast<int>(2.0 * L / step_m) + 2);
  };
  EXPECT_NEAR(lag_m(r.u, p.L_u, 1.0 / e) / p.L_u, 1.0, kTol);
  EXPECT_NEAR(lag_m(r.v, p.L_v, 0.5 / e) / p.L_v, 1.0, kTol);
  EXPECT_NEAR(lag_m(r.w, p.L_w, 0.5 / e) / p.L_w, 1.0, kTol);
}

TEST(DrydenTurbulence, LowAltitudeVarianceAndCorrelationLength) {
  // h = 50 m: L_w = 50 m, L_u = L_v = 202 m. Steps of 5 m give 10 (w) and 40 (u, v) samples per
  // L; 650000 steps are 16000 L_u and 65000 L_w. The v filter runs in its small-step branch
  // (h = 0.025), the w filter in its closed-form branch (h = 0.1).
  CheckStatistics(50.0, 40.0, 5.0, 650000);
}

TEST(DrydenTurbulence, HighAltitudeVarianceAndCorrelationLength) {
  // h = 800 m (2625 ft): L = 1750 ft = 533 m for all three. Steps of 40 m: 13 samples per L,
  // 220000 steps are 16500 L.
  CheckStatistics(800.0, 60.0, 40.0, 220000);
}

TEST(DrydenTurbulence, DeterministicAndStartsStationary) {
  const DrydenParams p = DrydenScales(100.0, 5.0);
  const Record a = Generate(0.01, 30.0, p, 100, 5);
  const Record b = Generate(0.01, 30.0, p, 100, 5);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.w, b.w);
  // Across many independent generators, the first sample already has the stationary variance
  // (standard error sqrt(2 / M) of the variance estimate for M generators; 5 of them).
  const int m = 4000;
  std::vector<double> first_u(m);
  std::vector<double> first_v(m);
  for (int i = 0; i < m; ++i) {
    DrydenTurbulence t(Rng(99, static_cast<uint64_t>(i)));
    t.Step(1e-3, 30.0, p);
    first_u[i] = t.uvw().x();
    first_v[i] = t.uvw().y();
  }
  const double tol = 5.0 * std::sqrt(2.0 / m);
  EXPECT_NEAR(Variance(first_u) / (p.sigma_u * p.sigma_u), 1.0, tol);
  EXPECT_NEAR(Variance(first_v) / (p.sigma_v * p.sigma_v), 1.0, tol);
}

TEST(DrydenTurbulence, NonPositiveStepOrNaNAirspeedKeepsFiniteState) {
  const DrydenParams p = DrydenScales(100.0, 5.0);
  DrydenTurbulence t(Rng(1, 1));
  t.Step(0.01, 30.0, p);
  const Eigen::Vector3d before = t.uvw();
  t.Step(0.0, 30.0, p);
  EXPECT_EQ(t.uvw(), before);
  t.Step(0.01, std::nan(""), p);
  EXPECT_TRUE(t.uvw().allFinite());
}

}  // namespace
}  // namespace tvc
