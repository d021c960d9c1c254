// Point-mass (3-DoF) translational dynamics of the rocket, templated on the scalar so that a fit
// can differentiate through it with ceres::Jet.
//
//   m(t) a_W = F_thrust + D + m g,  g = (0, 0, -g0)
//   F_thrust = s F((t - t_ign)) along the rocket axis;  m(t) = m_dry + m_p - min(s I(t - t_ign) /
//   v_e, m_p) (mass_model.hpp);  D = axial drag on the air-relative velocity (aero.hpp) with
//   C_d(M) = C_d r(M) (drag_curve.hpp; r = 1 without a curve; the power-on curve's r while the
//   thrust is positive, when given), air density and speed of sound
//   from ISA at site elevation + z (atmosphere.hpp), or from the launch day's profile at z
//   (atmosphere_profile.hpp), whose steady wind is then added to the caller's wind_W.
// The rocket axis comes from the caller: a logged attitude, or the flight-path direction.
// The thrust, mass, drag and rail laws are force_laws.hpp's, the ones the 6-DoF RocketSim calls,
// without normal force and rotation.
#pragma once

#include <vector>

#include "tvc/core/aero.hpp"
#include "tvc/core/air_brakes.hpp"
#include "tvc/core/atmosphere.hpp"
#include "tvc/core/atmosphere_profile.hpp"
#include "tvc/core/drag_curve.hpp"
#include "tvc/core/force_laws.hpp"
#include "tvc/core/mass_model.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/thrust_curve.hpp"

namespace tvc {

// The fixed (double) part of the point-mass model.
struct TranslationalModel {
  const ThrustCurve* curve = nullptr;  // unscaled thrust curve, time from ignition
  MassModel mass;
  double reference_area = 0.0;
  double site_elevation_m = 0.0;
  bool gravity_inverse_square = false;            // eq. 5.8, docs/DESIGN.md; false: g0
  const DragCurve* drag_curve = nullptr;          // nullptr or empty: constant C_d
  const AtmosphereProfile* atmosphere = nullptr;  // nullptr: ISA, no steady wind of its own
  // While the motor burns (thrust > 0), when given: the power-on curve (drag_curve.hpp).
  const DragCurve* drag_curve_power_on = nullptr;
  // Passive air brakes (air_brakes.hpp), nullptr: none; their C_d scales with the fitted C_d
  // over this nominal one (the vehicle's C_d over its variation's scale).
  const AirBrakes* air_brakes = nullptr;
  double air_brakes_cd_reference = 1.0;
};

// The parameters a fit may estimate.
template <class T>
struct TranslationalParams {
  T cd;
  T exhaust_velocity;
  T thrust_scale;
  T ignition_time;  // simulation time of ignition
};

template <class T>
Vec3<T> TranslationalAccel(const TranslationalModel& model, const TranslationalParams<T>& prm,
                           const T& t, const Vec3<T>& p_W, const Vec3<T>& v_W,
                           const Vec3<T>& axis_W, const Vec3<T>& wind_W) {
  const MotorSample<T> motor = MotorAt(*model.curve, prm.thrust_scale, T(t - prm.ignition_time));
  const T mass = model.mass.Mass(
      model.mass.DepletionImpulse(T(t - prm.ignition_time), motor.impulse, prm.thrust_scale),
      prm.exhaust_velocity);
  const T altitude = T(model.site_elevation_m) + p_W.z();
  const DragCurve* drag_curve = model.drag_curve_power_on != nullptr && motor.thrust > 0.0
                                    ? model.drag_curve_power_on
                                    : model.drag_curve;
  T rho;
  T cd;
  Vec3<T> v_air;
  if (model.atmosphere == nullptr) {
    rho = AirDensity(altitude);
    v_air = v_W - wind_W;
    cd = DragCoefficientAt(prm.cd, drag_curve, T(v_air.squaredNorm()), altitude);
    if (model.air_brakes != nullptr) {
      cd = model.air_brakes->DragCoefficient(cd, T(t - prm.ignition_time),
                                             MachAt(T(v_air.squaredNorm()), SpeedOfSound(altitude)),
                                             T(prm.cd / model.air_brakes_cd_reference));
    }
  } else {
    const T h = p_W.z() + model.atmosphere->Offset(model.site_elevation_m);
    const AtmosphereState<T> air = model.atmosphere->At(h);
    rho = air.density;
    v_air = v_W - wind_W - model.atmosphere->Wind(h);
    cd =
        DragCoefficientAtSoundSpeed(prm.cd, drag_curve, T(v_air.squaredNorm()), air.speed_of_sound);
    if (model.air_brakes != nullptr) {
      cd = model.air_brakes->DragCoefficient(cd, T(t - prm.ignition_time),
                                             MachAt(T(v_air.squaredNorm()), air.speed_of_sound),
                                             T(prm.cd / model.air_brakes_cd_reference));
    }
  }
  const Vec3<T> drag = AxialDrag(rho, v_air, axis_W, T(cd * model.reference_area));
  Vec3<T> a = (motor.thrust * axis_W + drag) / mass;
  a.z() -= isa::Gravity(altitude, model.gravity_inverse_square);
  return a;
}

// The forcing's kinks (force_laws.hpp) of the model at parameters prm, in simulation time, for
// an integrator to split at; rail_z: the vertical component of the rail (and thrust) axis.
inline std::vector<double> TranslationalKinks(const TranslationalModel& model,
                                              const TranslationalParams<double>& prm,
                                              double rail_z) {
  return ForcingKinks(*model.curve, prm.thrust_scale, model.mass, prm.exhaust_velocity,
                      prm.ignition_time, 1.0,
                      isa::Gravity(model.site_elevation_m, model.gravity_inverse_square) * rail_z);
}

}  // namespace tvc
