// International Standard Atmosphere (ISA, U.S. Standard Atmosphere 1976), 0 to 32 km geopotential.
//
// Layers (base geopotential altitude H_b, base temperature T_b, lapse rate L):
//   0 km: 288.15 K, -6.5 K/km;  11 km: 216.65 K, 0;  20 km: 216.65 K, +1.0 K/km (to 32 km).
// Pressure: p = p_b (T_b / T)^(g0 M / (R* L)) for L != 0, p = p_b exp(-g0 M (H - H_b) / (R* T_b))
// for L = 0. Geometric altitude h (site elevation + height above the pad) is converted to
// geopotential H = r0 h / (r0 + h). Above 32 km the last layer is continued (the rockets this
// project flies stay far below). Templated on the scalar for automatic differentiation; the
// simulation's hot path reads the density from DensityTable (below), a smooth interpolant of it.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "tvc/fw/units.hpp"

namespace tvc {

template <class T>
struct AtmosphereState {
  T temperature;     // K
  T pressure;        // Pa
  T density;         // kg/m^3
  T speed_of_sound;  // m/s
};

namespace isa {
inline constexpr double kR = 287.05287;            // specific gas constant of dry air, J/(kg K)
inline constexpr double kGamma = 1.4;              // ratio of specific heats
using units::kG0;                                  // m/s^2
inline constexpr double kEarthRadius = 6356766.0;  // m, the 1976 standard's r0

// Gravity's magnitude at geometric altitude h above sea level: g0, or with inverse_square the
// design document's eq. 5.8 (docs/DESIGN.md), g0 (r0 / (r0 + h))^2 (r0 the 1976 standard's Earth
// radius).
template <class T>
T Gravity(const T& altitude_msl, bool inverse_square) {
  if (!inverse_square) return T(kG0);
  const T k = T(kEarthRadius) / (T(kEarthRadius) + altitude_msl);
  return T(kG0) * k * k;
}
inline constexpr double kT0 = 288.15;
inline constexpr double kP0 = 101325.0;
inline constexpr double kL0 = -0.0065;
inline constexpr double kH1 = 11000.0;
inline constexpr double kT1 = 216.65;
inline constexpr double kP1 = 22632.06;  // pressure at 11 km (1976 table)
inline constexpr double kH2 = 20000.0;
inline constexpr double kP2 = 5474.889;  // pressure at 20 km (1976 table)
inline constexpr double kL2 = 0.001;
}  // namespace isa

namespace isa {

// Geopotential altitude of the geometric altitude h.
template <class T>
T Geopotential(const T& h) {
  return kEarthRadius * h / (kEarthRadius + h);
}

// Layer of a geopotential altitude: 0 below 11 km, 1 up to 20 km, 2 above.
template <class T>
int LayerOf(const T& geo) {
  return geo < kH1 ? 0 : (geo < kH2 ? 1 : 2);
}

// Temperature by the formula of `layer` (linear: no power law).
template <class T>
T LayerTemperature(int layer, const T& geo) {
  if (layer == 0) return kT0 + kL0 * geo;
  if (layer == 1) return T(kT1) + 0.0 * geo;
  return kT1 + kL2 * (geo - kH2);
}

// Temperature and pressure at geopotential altitude `geo` by the formulas of `layer`.
template <class T>
void LayerState(int layer, const T& geo, T& temperature, T& pressure) {
  using std::exp;
  using std::pow;
  temperature = LayerTemperature(layer, geo);
  if (layer == 0) {
    pressure = kP0 * pow(temperature / kT0, -kG0 / (kR * kL0));
  } else if (layer == 1) {
    pressure = kP1 * exp(-kG0 * (geo - kH1) / (kR * kT1));
  } else {
    pressure = kP2 * pow(temperature / kT1, -kG0 / (kR * kL2));
  }
}

}  // namespace isa

// Atmosphere at geometric altitude `h` above mean sea level.
template <class T>
AtmosphereState<T> Atmosphere(const T& h) {
  using std::sqrt;
  const T geo = isa::Geopotential(h);
  T temperature;
  T pressure;
  isa::LayerState(isa::LayerOf(geo), geo, temperature, pressure);
  const T density = pressure / (isa::kR * temperature);
  const T speed_of_sound = sqrt(isa::kGamma * isa::kR * temperature);
  return {temperature, pressure, density, speed_of_sound};
}

// Temperature only, and the speed of sound from it; both equal Atmosphere(h)'s bit for bit.
template <class T>
T AirTemperature(const T& h) {
  const T geo = isa::Geopotential(h);
  return isa::LayerTemperature(isa::LayerOf(geo), geo);
}

template <class T>
T SpeedOfSound(const T& h) {
  using std::sqrt;
  return sqrt(isa::kGamma * isa::kR * AirTemperature(h));
}

// Density only (the hot path of the simulation needs nothing else).
template <class T>
T AirDensity(const T& h) {
  return Atmosphere(h).density;
}

// The ISA density for double on the simulation's hot path, without a power law per call: a cubic
// Hermite interpolant over geopotential altitude on a uniform grid (kStep = 50 m from -1 km to
// 32 km; the layer bases 11 and 20 km are nodes, so each interval lies in one layer and the kink
// of the density's slope there is kept). Node values and slopes are the exact ones (slope from
// the hydrostatic equation: d rho / dH = -rho (g0 / (R T) + L / T)), so the interpolant is C1.
// Its error is at most kStep^4 / 384 max |d^4 rho / dH^4|: relative 1.3e-11 from 20 to 32 km
// (rho ~ T^-35.2), 1.0e-11 in the isothermal layer ((kStep g0 / (R T))^4 / 384), 1e-12 below
// 11 km. The grid is uniform, so the interval is found by one multiplication (no search, no
// cursor). Outside the grid (and for NaN) the exact AirDensity is returned.
class DensityTable {
 public:
  static constexpr double kStep = 50.0;     // m, geopotential
  static constexpr double kLow = -1000.0;   // m, geopotential, a node
  static constexpr double kHigh = 32000.0;  // m, geopotential, a node
  static constexpr int kIntervals = static_cast<int>((kHigh - kLow) / kStep);

  // Density at geometric altitude h above mean sea level.
  double operator()(double h) const {
    const double geo = isa::Geopotential(h);
    const double u = (geo - kLow) * (1.0 / kStep);
    if (!(u >= 0.0 && u < static_cast<double>(kIntervals))) return AirDensity(h);
    const int i = static_cast<int>(u);
    const double t = u - static_cast<double>(i);
    const Cubic& c = cubic_[static_cast<std::size_t>(i)];
    return c.a + t * (c.b + t * (c.c + t * c.d));
  }

  // The one table, built on first use (thread-safe) and immutable after.
  static const DensityTable& Standard();

 private:
  DensityTable();
  struct Cubic {
    double a, b, c, d;  // rho = a + b t + c t^2 + d t^3, t in [0, 1) across the interval
  };
  std::array<Cubic, static_cast<std::size_t>(kIntervals)> cubic_{};
};

}  // namespace tvc
