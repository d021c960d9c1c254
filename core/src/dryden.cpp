#include "tvc/core/dryden.hpp"

#include <algorithm>
#include <cmath>

#include "tvc/core/math.hpp"

namespace tvc {
namespace {

constexpr double kLowTopFt = 1000.0;
constexpr double kHighBottomFt = 2000.0;
constexpr double kHighScaleFt = 1750.0;
constexpr double kMinHeightFt = 10.0;
constexpr double kSqrt3 = 1.7320508075688772;

// Small-step noise covariance of the second-order filter, Q = integral_0^h e^(-2s) [[1, s], [s,
// s^2]] ds, by its series I_n = h^(n+1) sum_k c_k / (n + k + 1), c_k = (-2h)^k / k!, where the
// closed forms lose digits to cancellation. For h < kSeriesBelow, (2h)^10 / 10! < 3e-17: 10 terms
// suffice.
constexpr double kSeriesBelow = 0.05;
struct Covariance {
  double q11, q12, q22;
};
Covariance SeriesCovariance(double h) {
  double c = 1.0;
  double s0 = 0.0;
  double s1 = 0.0;
  double s2 = 0.0;
  constexpr double kInv[13] = {1.0,        1.0,        1.0 / 2.0, 1.0 / 3.0, 1.0 / 4.0,
                               1.0 / 5.0,  1.0 / 6.0,  1.0 / 7.0, 1.0 / 8.0, 1.0 / 9.0,
                               1.0 / 10.0, 1.0 / 11.0, 1.0 / 12.0};
  for (int k = 0; k < 10; ++k) {
    s0 += c * kInv[k + 1];
    s1 += c * kInv[k + 2];
    s2 += c * kInv[k + 3];
    c *= -2.0 * h * kInv[k + 1];
  }
  return {h * s0, h * h * s1, h * h * h * s2};
}

}  // namespace

DrydenParams DrydenScales(double h_m, double w20_mps) {
  const double h_raw_ft = h_m / kFoot;
  const double h_ft = h_raw_ft > kMinHeightFt ? h_raw_ft : kMinHeightFt;  // NaN -> floor
  const double sigma_w = 0.1 * std::max(w20_mps, 0.0);
  DrydenParams p;
  if (h_ft >= kHighBottomFt) {
    p.sigma_u = p.sigma_v = p.sigma_w = sigma_w;
    p.L_u = p.L_v = p.L_w = kHighScaleFt * kFoot;
    return p;
  }
  const double hl_ft = std::min(h_ft, kLowTopFt);
  const double base = 0.177 + 0.000823 * hl_ft;
  const double base_02 =
      std::pow(base, 0.2);  // base^1.2 = base * base^0.2, base^0.4 = (base^0.2)^2
  const double L_uv_ft = hl_ft / (base * base_02);
  const double sigma_uv = sigma_w / (base_02 * base_02);
  p.sigma_u = p.sigma_v = sigma_uv;
  p.sigma_w = sigma_w;
  p.L_u = p.L_v = L_uv_ft * kFoot;
  p.L_w = hl_ft * kFoot;
  if (h_ft > kLowTopFt) {
    // At 1000 ft the low-altitude model gives L = 1000 ft and isotropic sigma; blend to 1750 ft.
    const double f = (h_ft - kLowTopFt) / (kHighBottomFt - kLowTopFt);
    const double L = (1000.0 + f * (kHighScaleFt - 1000.0)) * kFoot;
    p.L_u = p.L_v = p.L_w = L;
  }
  return p;
}

DrydenTurbulence::DrydenTurbulence(Rng rng) : rng_(rng) {
  // Stationary covariance of (p1, p2) is [[1/2, 1/4], [1/4, 1/4]]; its Cholesky factor is
  // [[1/sqrt(2), 0], [1/sqrt(8), 1/sqrt(8)]].
  constexpr double kL11 = 0.70710678118654752;
  constexpr double kL21 = 0.35355339059327376;
  constexpr double kL22 = 0.35355339059327376;
  a_ = rng_.Normal();
  for (Pair* s : {&v_, &w_}) {
    const double n1 = rng_.Normal();
    const double n2 = rng_.Normal();
    s->p1 = kL11 * n1;
    s->p2 = kL21 * n1 + kL22 * n2;
  }
}

double DrydenTurbulence::Out(const Pair& s) { return kSqrt3 * s.p1 + (1.0 - kSqrt3) * s.p2; }

// One exact step of the cascade p1' = (n - p1)/T, p2' = (p1 - p2)/T over h = dt/T (phi = e^-h),
// with the white noise n scaled so that the stationary output has unit variance. Transition
// e^-h [[1, 0], [h, 1]]; noise covariance Q = integral_0^h e^(-2s) [[1, s], [s, s^2]] ds, applied
// through its Cholesky factor (a function of h alone: shared by v and w when their h agree, as
// they do above 1000 ft where L_v = L_w).
DrydenTurbulence::Factor DrydenTurbulence::PairFactor(double h, double phi) {
  Covariance q{};
  if (h < kSeriesBelow) {
    q = SeriesCovariance(h);
  } else {
    const double phi2 = phi * phi;
    q.q11 = 0.5 * (1.0 - phi2);
    q.q12 = 0.25 * (1.0 - phi2 * (2.0 * h + 1.0));
    q.q22 = 0.25 * (1.0 - phi2 * (2.0 * h * h + 2.0 * h + 1.0));
  }
  Factor f;
  f.h = h;
  f.phi = phi;
  f.l11 = std::sqrt(q.q11);
  f.l21 = q.q12 / f.l11;
  f.l22 = std::sqrt(std::max(q.q22 - f.l21 * f.l21, 0.0));
  return f;
}

void DrydenTurbulence::StepPair(Pair& s, const Factor& f) {
  const double n1 = rng_.Normal();
  const double n2 = rng_.Normal();
  const double p1 = f.phi * s.p1 + f.l11 * n1;
  const double p2 = f.phi * (f.h * s.p1 + s.p2) + f.l21 * n1 + f.l22 * n2;
  s.p1 = p1;
  s.p2 = p2;
}

void DrydenTurbulence::Step(double dt, double airspeed_mps, const DrydenParams& p) {
  sigma_u_ = p.sigma_u;
  sigma_v_ = p.sigma_v;
  sigma_w_ = p.sigma_w;
  if (!(dt > 0.0)) return;
  // Written so that a NaN airspeed falls back to the minimum instead of poisoning the states.
  const double V = airspeed_mps > kMinAdvectionSpeed ? airspeed_mps : kMinAdvectionSpeed;
  const double xi = V * dt;
  // First-order (Ornstein-Uhlenbeck) step, exact: a' = phi a + sqrt(1 - phi^2) n. (1 - phi^2 loses
  // only relative 1e-16 / (2 h) to cancellation: harmless for a noise amplitude.)
  const double hu = xi / p.L_u;
  const double phi_u = std::exp(-hu);
  a_ = phi_u * a_ + std::sqrt(1.0 - phi_u * phi_u) * rng_.Normal();
  const double hv = xi / p.L_v;
  const double phi_v = p.L_v == p.L_u ? phi_u : std::exp(-hv);  // L_v = L_u in both bands
  const Factor fv = PairFactor(hv, phi_v);
  StepPair(v_, fv);
  const double hw = xi / p.L_w;
  // phi is e^-h in every case, so equal h give equal factors.
  StepPair(w_, hw == hv ? fv : PairFactor(hw, p.L_w == p.L_v ? phi_v : std::exp(-hw)));
}

}  // namespace tvc
