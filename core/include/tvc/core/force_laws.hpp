// The force laws of the rocket's flight, one definition each, shared by the 6-DoF model
// (rocket_sim.cpp) and the point-mass model of the fit (translational.hpp), templated on the
// scalar (double, or ceres::Jet for the fit's derivatives) so the two cannot drift apart.
//
//   motor: thrust s F(t - t_ign) (F piecewise linear through the curve's points, 0 outside the
//     burn), impulse s I(t - t_ign) (its integral), mass from mass_model.hpp (propellant burnt =
//     impulse / v_e, clamped at the load);
//   drag coefficient: C_d r(M), r the drag curve's shape (drag_curve.hpp; 1 without a curve), M
//     the air speed over the ISA speed of sound at the altitude;
//   axial drag: aero.hpp's AxialDrag;
//   roll about the rocket's axis (fin cant forcing, roll damping): roll_aero.hpp (the point mass
//     of the fit has no roll);
//   rail: the motion is along the rail; the pad (its lower stop) holds the rocket, a = 0, while
//     it sits at the bottom, not moving up, and the net force does not point up the rail;
//   kinks: the times where these laws have a kink (a discontinuous slope): the curve's points, the
//     propellant running out (the mass stops falling) and liftoff (max(0, a) on the pad). An
//     integrator that steps across one is only second order there; both models split at them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "tvc/core/atmosphere.hpp"
#include "tvc/core/drag_curve.hpp"
#include "tvc/core/mass_model.hpp"
#include "tvc/core/thrust_curve.hpp"

namespace tvc {

template <class T>
struct MotorSample {
  T thrust;   // N
  T impulse;  // N s since ignition
};

// The motor at t_motor seconds since ignition, its thrust scaled by `scale`; any scalar.
template <class T>
MotorSample<T> MotorAt(const ThrustCurve& curve, const T& scale, const T& t_motor) {
  return {scale * curve.ThrustAt(t_motor), scale * curve.ImpulseAt(t_motor)};
}

// The same on the double hot path with the curve's cursor (`hint`, see thrust_curve.hpp).
inline MotorSample<double> MotorAt(const ThrustCurve& curve, double scale, double t_motor,
                                   std::size_t& hint) {
  return {scale * curve.Thrust(t_motor, hint), scale * curve.Impulse(t_motor, hint)};
}

// Mach number at air speed squared `speed2` and speed of sound `speed_of_sound`.
template <class T, class S>
T MachAt(const T& speed2, const S& speed_of_sound) {
  using std::sqrt;
  return speed2 > 0.0 ? T(sqrt(speed2) / speed_of_sound) : T(0.0);
}

// Axial drag coefficient at air speed squared `speed2` and altitude `altitude_msl`; `curve`
// nullptr or empty: the constant cd.
template <class T>
T DragCoefficientAt(const T& cd, const DragCurve* curve, const T& speed2, const T& altitude_msl) {
  if (curve == nullptr || curve->empty()) return cd;
  using std::sqrt;
  // |v_air| through its square: sqrt(0) has no derivative.
  const T mach = speed2 > 0.0 ? T(sqrt(speed2) / SpeedOfSound(altitude_msl)) : T(0.0);
  return cd * curve->Ratio(mach);
}

// The same with the speed of sound given (the launch day's atmosphere, atmosphere_profile.hpp).
template <class T>
T DragCoefficientAtSoundSpeed(const T& cd, const DragCurve* curve, const T& speed2,
                              const T& speed_of_sound) {
  if (curve == nullptr || curve->empty()) return cd;
  using std::sqrt;
  const T mach = speed2 > 0.0 ? T(sqrt(speed2) / speed_of_sound) : T(0.0);
  return cd * curve->Ratio(mach);
}

// Acceleration along the rail given the unconstrained one's component a_along there, the
// distance s travelled up the rail and the speed along it.
template <class T>
T RailAcceleration(const T& a_along, double s, double v_along) {
  if (s <= 0.0 && v_along <= 0.0 && a_along < 0.0) return T(0.0);
  return a_along;
}

// The kinks (see above) in simulation time, sorted: thrust scaled by `scale`, ignition at
// `ignition_time`, exhaust velocity v_e; the liftoff one where the thrust's component along the
// rail, thrust_along_rail per newton, first exceeds the weight's, weight_along_rail per kg.
inline std::vector<double> ForcingKinks(const ThrustCurve& curve, double scale,
                                        const MassModel& mass, double v_e, double ignition_time,
                                        double thrust_along_rail, double weight_along_rail) {
  std::vector<double> kinks;
  for (double t_motor : curve.time()) kinks.push_back(ignition_time + t_motor);
  std::size_t hint = 0;
  // The propellant is gone when impulse / v_e reaches the load (only when v_e is below total
  // impulse / propellant): that time on the cumulative impulse, by bisection.
  const double exhausted = mass.propellant_mass * v_e;
  if (exhausted < scale * curve.total_impulse()) {
    double lo = 0.0, hi = curve.burn_time();
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (mass.DepletionImpulse(mid, scale * curve.Impulse(mid, hint), scale) < exhausted ? lo : hi) =
          mid;
    }
    kinks.push_back(ignition_time + hi);
  }
  // Liftoff: the first curve segment where the net force along the rail turns positive,
  // bisected there.
  auto net_up = [&](double t_motor) {
    const MotorSample<double> m = MotorAt(curve, scale, t_motor, hint);
    return m.thrust * thrust_along_rail -
           mass.Mass(mass.DepletionImpulse(t_motor, m.impulse, scale), v_e) * weight_along_rail;
  };
  const std::vector<double>& knots = curve.time();
  for (std::size_t i = 1; i < knots.size(); ++i) {
    if (net_up(knots[i]) <= 0.0) continue;
    double lo = knots[i - 1], hi = knots[i];
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (net_up(mid) <= 0.0 ? lo : hi) = mid;
    }
    kinks.push_back(ignition_time + hi);
    break;
  }
  std::sort(kinks.begin(), kinks.end());
  return kinks;
}

}  // namespace tvc
