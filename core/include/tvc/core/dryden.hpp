// Dryden continuous turbulence, MIL-F-8785C / MIL-HDBK-1797, as a time series along the flight
// path.
//
// Components: u along the mean wind, v across it (horizontal), w vertical (docs/DESIGN.md,
// "Frames": launch frame z up). Spectra in the MIL-F-8785C form, spatial frequency Omega (rad/m):
//   Phi_u = sigma_u^2 (2 L_u / pi) / (1 + (L_u Omega)^2)
//   Phi_v = sigma_v^2 (L_v / pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2   (w likewise)
// whose correlation functions are R_u(xi) = sigma_u^2 exp(-xi / L_u) and
// R_v(xi) = sigma_v^2 (1 - xi / (2 L_v)) exp(-xi / L_v). (MIL-HDBK-1797 writes the same spectra
// with half the transverse scale lengths, 2 L_v = L_u; the numbers below are in the 8785C
// convention.)
//
// Scales and intensities (h in ft, W20 = mean wind speed at 20 ft):
//   low altitude, h <= 1000 ft: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
//     sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4;
//   medium/high altitude, h >= 2000 ft: L_u = L_v = L_w = 1750 ft, isotropic intensity. The
//     standard reads that intensity off an exceedance-probability chart; we continue the
//     low-altitude sigma_w = 0.1 W20 (at 1000 ft the low-altitude model is already isotropic with
//     that value), and the scenario's turbulence scale covers the spread;
//   in between, L and sigma are interpolated linearly in h.
//   Below 10 ft the scales are held at their 10 ft values (L_w = h vanishes at the ground).
//
// Generation: Taylor's frozen field, spatial lag xi = V t with V the airspeed (held at or above
// kMinAdvectionSpeed so the field still moves past a rocket sitting on the pad). The time-domain
// shaping filters are H_u = 1 / (1 + T_u s) and H_v = (1 + sqrt(3) T_v s) / (1 + T_v s)^2, T = L/V.
// The second-order filter is split into partial fractions, sqrt(3) / (1 + T s) + (1 - sqrt(3)) /
// (1 + T s)^2, i.e. a cascade of two equal first-order lags p1 -> p2 with output
// sqrt(3) p1 + (1 - sqrt(3)) p2. Each filter is discretised exactly (transition matrix and the
// integrated noise covariance over the step), with its states kept in units where the output has
// unit variance, so the statistics are exact for any step and stay stationary when V, L or sigma
// change along the flight. The states start from their stationary distribution.
#pragma once

#include <Eigen/Core>

#include "tvc/core/rng.hpp"

namespace tvc {

struct DrydenParams {
  double sigma_u = 0.0;  // m/s
  double sigma_v = 0.0;
  double sigma_w = 0.0;
  double L_u = 1.0;  // m
  double L_v = 1.0;
  double L_w = 1.0;
};

// MIL-F-8785C / MIL-HDBK-1797 scales and intensities at altitude `h_m` above ground for a mean
// wind `w20_mps` at 20 ft (6.096 m).
DrydenParams DrydenScales(double h_m, double w20_mps);

class DrydenTurbulence {
 public:
  static constexpr double kMinAdvectionSpeed = 3.0;  // m/s

  // Draws the stationary starting state from `rng`, which the generator then owns.
  explicit DrydenTurbulence(Rng rng);

  // Advances the three components by `dt` at airspeed `airspeed_mps` with the given scales.
  void Step(double dt, double airspeed_mps, const DrydenParams& p);

  // Current turbulence (u along-wind, v cross-wind, w vertical), m/s.
  Eigen::Vector3d uvw() const { return {sigma_u_ * a_, sigma_v_ * Out(v_), sigma_w_ * Out(w_)}; }

 private:
  struct Pair {  // the cascade p1 -> p2 of the second-order filter, unit-variance units
    double p1 = 0.0;
    double p2 = 0.0;
  };
  struct Factor {  // one step's transition (h, phi = e^-h) and noise Cholesky factor
    double h, phi, l11, l21, l22;
  };
  static double Out(const Pair& s);
  static Factor PairFactor(double h, double phi);
  void StepPair(Pair& s, const Factor& f);

  Rng rng_;
  double a_ = 0.0;  // first-order state (unit variance)
  Pair v_;
  Pair w_;
  double sigma_u_ = 0.0;
  double sigma_v_ = 0.0;
  double sigma_w_ = 0.0;
};

}  // namespace tvc
