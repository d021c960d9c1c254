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
//
// With the launch day's atmosphere (atmosphere_profile.hpp) the steady wind is the profile's wind
// at the height, interpolated in its east and north components, plus the draw's power-law wind
// (the scenario's [wind] speed and direction: with a profile they are the error of the day's wind,
// added as a vector; a scenario without [wind] keys adds nothing). The turbulence's along-wind
// axis is then the direction of that total steady wind at the height (refreshed with the Dryden
// scales; the draw's direction while it is calm), and W20 is its magnitude at 6.096 m.
#pragma once

#include <Eigen/Core>

#include "tvc/core/atmosphere_profile.hpp"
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
  // profile: the launch day's atmosphere, or nullptr; profile_offset_m: what to add to a height
  // above the pad to reach its datum (AtmosphereProfile::Offset). The profile must outlive this.
  WindField(const WindDraw& draw, Rng rng, const AtmosphereProfile* profile = nullptr,
            double profile_offset_m = 0.0);

  // Advances the turbulence by dt at the vehicle's height above ground and airspeed, and
  // evaluates the wind there. O(1), no allocation.
  void Step(double dt, double altitude_agl_m, double airspeed_mps);

  Eigen::Vector3d wind_W() const { return wind_W_; }
  // Turbulence alone, (u along-wind, v cross-wind, w vertical), m/s.
  Eigen::Vector3d turbulence_uvw() const { return turbulence_.uvw(); }
  // Steady wind speed of the draw's power law at height h (no turbulence, no profile).
  double SteadySpeed(double altitude_agl_m) const;
  // The steady wind vector at height h: the profile's (if any) plus the draw's (no turbulence).
  Eigen::Vector3d SteadyWind(double altitude_agl_m) const;
  const WindDraw& draw() const { return draw_; }

 private:
  void Refresh(double h);
  // h: the height floored at kProfileFloor; z: the height itself (for the profile).
  void Evaluate(double h, double z);

  WindDraw draw_;
  DrydenTurbulence turbulence_;
  Eigen::Vector3d along_W_;       // unit vector the air moves toward
  Eigen::Vector3d cross_W_;       // z x along
  Eigen::Vector3d draw_along_W_;  // the draw's: the power-law wind moves the air this way
  double w20_mps_ = 0.0;
  bool turbulent_ = false;
  // Cache of the height-dependent terms, evaluated at h_cached_ (already floored).
  double h_cached_ = -1.0;
  double speed_cached_ = 0.0;
  double dspeed_dh_ = 0.0;
  DrydenParams dryden_;
  const AtmosphereProfile* profile_ = nullptr;
  double profile_offset_m_ = 0.0;
  Eigen::Vector3d wind_W_ = Eigen::Vector3d::Zero();
};

}  // namespace tvc
