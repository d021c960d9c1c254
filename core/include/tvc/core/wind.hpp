// The wind a flight meets: a steady wind with a power-law profile plus Dryden turbulence.
//
// Conventions: launch frame W, x East, y North, z Up (docs/DESIGN.md, "Frames"). The wind direction
// is meteorological: the direction the wind blows FROM, clockwise from North, so a wind "from" 0 (a
// north wind) moves the air toward -y. wind_W() is the velocity of the air in W.
//
// Steady profile (power law, e.g. Hellmann / ESDU for open terrain):
//   U(h) = U_ref * (max(h, kProfileFloor) / h_ref)^a,
// with h the height above ground, U_ref the speed at the reference height h_ref, a the shear
// exponent. Below kProfileFloor the speed is held (the law goes to zero at the ground).
//
// Cost: the power law and the Dryden scales each need a pow(); Step re-evaluates them only when the
// height has moved by more than kRefreshFraction of itself since the last evaluation, holding the
// Dryden scales and continuing the steady speed by its first-order Taylor term in between (relative
// error a (1 - a) / 2 * 0.01^2 < 1e-5; the scales move by < 1 %).
//
// Turbulence (dryden.hpp): along-wind u, cross-wind v (horizontal, 90 deg to the left of the mean
// wind looking downwind), vertical w, scaled by the flight's turbulence scale and driven by the
// flight's own random stream. W20, the 20 ft wind of the MIL-HDBK-1797 intensities, is U(6.096 m).
#pragma once

#include <Eigen/Core>

#include "tvc/core/dryden.hpp"
#include "tvc/core/rng.hpp"

namespace tvc {

// One flight's wind, as drawn from a scenario.
struct WindDraw {
  double speed_mps = 0.0;           // steady speed at reference_height_m
  double from_direction_rad = 0.0;  // the wind blows from here, clockwise from North
  double reference_height_m = 10.0;
  double shear_exponent = 0.14;
  bool turbulence = false;
  double turbulence_scale = 1.0;  // multiplies the MIL-HDBK-1797 intensities
};

class WindField {
 public:
  static constexpr double kProfileFloor = 1.0;  // m
  static constexpr double kW20Height = 6.096;   // m (20 ft)
  static constexpr double kRefreshFraction = 0.01;

  // Throws std::runtime_error when the draw is not physical (negative speed or height, NaN).
  WindField(const WindDraw& draw, Rng rng);

  // Advances the turbulence by dt at the vehicle's height above ground and airspeed, and
  // evaluates the wind there. O(1), no allocation.
  void Step(double dt, double altitude_agl_m, double airspeed_mps);

  Eigen::Vector3d wind_W() const { return wind_W_; }
  // Turbulence alone, (u along-wind, v cross-wind, w vertical), m/s.
  Eigen::Vector3d turbulence_uvw() const { return turbulence_.uvw(); }
  // Steady wind speed at height h (no turbulence).
  double SteadySpeed(double altitude_agl_m) const;
  const WindDraw& draw() const { return draw_; }

 private:
  void Refresh(double h);
  void Evaluate(double altitude_agl_m);

  WindDraw draw_;
  DrydenTurbulence turbulence_;
  Eigen::Vector3d along_W_;  // unit vector the air moves toward
  Eigen::Vector3d cross_W_;  // z x along
  double w20_mps_ = 0.0;
  bool turbulent_ = false;
  // Cache of the height-dependent terms, evaluated at h_cached_ (already floored).
  double h_cached_ = -1.0;
  double speed_cached_ = 0.0;
  double dspeed_dh_ = 0.0;
  DrydenParams dryden_;
  Eigen::Vector3d wind_W_ = Eigen::Vector3d::Zero();
};

}  // namespace tvc
