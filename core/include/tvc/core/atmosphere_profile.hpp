// A launch day's atmosphere: temperature, pressure, density, speed of sound and the steady wind as
// functions of height, from a table of levels (a sounding, a hand measurement, or a reanalysis
// column that the tuner's formats read from a weather file). When a scenario has one, it replaces
// the ISA (atmosphere.hpp) and the power-law mean wind (wind.hpp) for that flight; the Dryden
// turbulence and the scenario's drawn wind still apply on top (wind.hpp).
//
// Heights: each level's height is geometric, either above the pad (a hand profile) or above mean
// sea level (a weather file's column; Datum::kSeaLevel). A flight asks for the atmosphere at its
// height above the pad z; Offset(site elevation) gives what is added to z to reach the table's
// datum (the site elevation for a sea-level table, 0 for a pad table).
//
// Interpolation between levels: monotone piecewise-cubic Hermite (Fritsch-Carlson, the weighted
// harmonic mean of the neighbouring secants at an interior level, 0 where they differ in sign, the
// secant at the ends) of the temperature, of the logarithm of the pressure (log-pressure: ln p is
// nearly linear in height, p itself is not) and of the wind's east and north components (a turn
// of the wind between levels passes through the shorter way, never through a calm it does not
// have). The interpolant goes through every level, is C1 (the integrator sees no kink in the
// density between levels), and overshoots no level: between two levels each quantity lies between
// their values. Linear data are reproduced exactly. Density p / (R T) and speed of sound
// sqrt(gamma R T) follow from the interpolated T and p (dry air, isa::kR, isa::kGamma).
// Beyond the table: temperature and wind are held at the end level's; ln p continues along the
// end level's slope (hydrostatic at that level's lapse), so p stays positive and continuous.
//
// Templated on the scalar (ceres::Jet in the fit): the interval is chosen on the comparison with
// the level heights, the cubic is evaluated in T.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "tvc/core/atmosphere.hpp"

namespace tvc {

struct AtmosphereLevel {
  double height_m = 0.0;        // geometric, above the table's datum
  double temperature_k = 0.0;   // > 0
  double pressure_pa = 0.0;     // > 0, falling with height
  double wind_east_mps = 0.0;   // velocity of the air, launch frame x (East)
  double wind_north_mps = 0.0;  // launch frame y (North)
};

class AtmosphereProfile {
 public:
  enum class Datum { kPad, kSeaLevel };

  // Throws std::runtime_error, its message starting with `what` (the file and key the levels
  // came from), for fewer than two levels, a non-finite value, heights not strictly ascending, a
  // temperature or pressure <= 0, a pressure that does not fall with height, or (a pad table) a
  // first level above the pad (height > 0).
  AtmosphereProfile(std::vector<AtmosphereLevel> levels, Datum datum, const std::string& what);

  // The plain table form: rows of (height above the pad m, temperature K, pressure Pa, wind speed
  // m/s, direction the wind blows FROM in degrees clockwise from North). A row of another length
  // or a negative speed throws as above, naming the row (from 1).
  static AtmosphereProfile FromRows(const std::vector<std::vector<double>>& rows,
                                    const std::string& what);

  Datum datum() const { return datum_; }
  const std::vector<AtmosphereLevel>& levels() const { return levels_; }
  // What to add to a height above the pad to reach the table's datum.
  double Offset(double site_elevation_m) const {
    return datum_ == Datum::kSeaLevel ? site_elevation_m : 0.0;
  }

  // The state at height h above the table's datum.
  template <class T>
  AtmosphereState<T> At(const T& h) const {
    using std::exp;
    using std::sqrt;
    const T temperature = Eval(temperature_, h, true);
    const T pressure = exp(Eval(log_pressure_, h, false));
    return {temperature, pressure, pressure / (isa::kR * temperature),
            sqrt(isa::kGamma * isa::kR * temperature)};
  }
  // The steady wind at height h above the datum: (east, north, 0), m/s.
  template <class T>
  Eigen::Matrix<T, 3, 1> Wind(const T& h) const {
    return {Eval(wind_east_, h, true), Eval(wind_north_, h, true), T(0.0)};
  }

  // The double hot path (no allocation).
  double Density(double h) const { return At(h).density; }
  double SpeedOfSound(double h) const {
    return std::sqrt(isa::kGamma * isa::kR * Eval(temperature_, h, true));
  }
  double Temperature(double h) const { return Eval(temperature_, h, true); }
  double Pressure(double h) const { return std::exp(Eval(log_pressure_, h, false)); }

 private:
  // One quantity's Hermite data: its value and slope at each level.
  struct Curve {
    std::vector<double> y;
    std::vector<double> m;
  };
  static Curve Monotone(const std::vector<double>& x, const std::vector<double>& y);

  // The interval [x_i, x_i+1] holding h (the first or last beyond the table; NaN: the first).
  template <class T>
  std::size_t Interval(const T& h) const {
    std::size_t lo = 0, hi = x_.size() - 1;  // x_[lo] <= h < x_[hi] once inside
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (h < x_[mid]) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    return lo;
  }

  // The cubic at h; beyond the ends held (hold = true) or continued along the end slope.
  template <class T>
  T Eval(const Curve& c, const T& h, bool hold) const {
    if (!(h >= x_.front())) {
      return hold ? T(c.y.front()) : T(c.y.front() + c.m.front() * (h - x_.front()));
    }
    if (h >= x_.back()) {
      return hold ? T(c.y.back()) : T(c.y.back() + c.m.back() * (h - x_.back()));
    }
    const std::size_t i = Interval(h);
    const double dx = x_[i + 1] - x_[i];
    const T t = (h - x_[i]) / dx;
    const T t2 = t * t;
    const T t3 = t2 * t;
    const T h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    const T h10 = t3 - 2.0 * t2 + t;
    const T h01 = -2.0 * t3 + 3.0 * t2;
    const T h11 = t3 - t2;
    return h00 * c.y[i] + h10 * (dx * c.m[i]) + h01 * c.y[i + 1] + h11 * (dx * c.m[i + 1]);
  }

  Datum datum_;
  std::vector<AtmosphereLevel> levels_;
  std::vector<double> x_;  // heights
  Curve temperature_;
  Curve log_pressure_;
  Curve wind_east_;
  Curve wind_north_;
};

}  // namespace tvc
