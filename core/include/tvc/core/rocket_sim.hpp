// One flight's simulated truth: the fixed-step 6-DoF rocket model.
//
// State x = (p_W, v_W, q_WB, w_B), 13 numbers, integrated with classical RK4 at a fixed step that
// divides the 10 ms control tick; q_WB is renormalised after every step. Inputs (gimbal angles,
// wind, parachute deploy flags) are held constant over a step.
//
// Forces and moments (body frame B, z tail->nose; a station s is at body z = cg(t) - s); thrust,
// mass flow, drag coefficient and the rail are force_laws.hpp's, shared with the fit's point mass:
//   thrust T(t) along d_B = Rx(gx) Ry(gy) d_motor (d_motor: the misaligned thrust line) through
//     the pivot plus the lateral thrust-line offset;
//   aero: axial drag, normal force at the CP, pitch/yaw damping (aero.hpp), on v_air = v_W - wind;
//   roll (when the vehicle's roll_active): fin forcing and damping (roll_aero.hpp) and the motor's
//     roll torque, scaled with thrust; the gimbal's axes may be turned about body z
//     (Vehicle::gimbal_roll_rad); a held roll rate is set at rail exit and kept (dw_z/dt = 0);
//   gravity (0, 0, -g0); mass, CG and inertia from mass_model.hpp, continuous in time.
// Phases:
//   pad: at rest until the thrust's component along the rail exceeds the weight's;
//   rail: 1-DoF along the rail axis (the initial body axis), no rotation, until the rocket has
//     travelled the rail length;
//   free flight: full 6-DoF (Euler's equations, rigid_body.hpp);
//   under chute: once a parachute is out, translational only (attitude frozen, rates zero): the
//     rocket hangs under the canopy and the flight software no longer steers;
//     drag -rho |v_air| v_air (C_d A + sum C_dS_i f_i(t)) / 2, f_i ramping 0 -> 1 over the
//     inflation time;
//   landed: z <= 0 after liftoff while descending; the touchdown time and speed are interpolated.
// Step() allocates nothing and searches no tables (the thrust curve keeps a cursor; the air
// density comes from the uniform DensityTable, within 1.3e-11 relative of the ISA's). With the
// vehicle's launch-day atmosphere (atmosphere_profile.hpp) the density and the speed of sound come
// from it instead, at the height above the pad (a bisection over its few dozen levels).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <limits>
#include <vector>

#include "tvc/core/atmosphere.hpp"
#include "tvc/core/force_laws.hpp"
#include "tvc/core/vehicle.hpp"

namespace tvc {

struct SimInputs {
  double gimbal_x_rad = 0.0;
  double gimbal_y_rad = 0.0;
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();
  bool drogue = false;
  bool main = false;
  // The motor's roll-torque noise at its average thrust, N m (scaled with the thrust like the
  // vehicle's constant part).
  double motor_roll_noise_nm = 0.0;
};

struct RigidState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
};

enum class FlightPhase { kPad, kRail, kFreeFlight, kUnderChute, kLanded };

// Event bookkeeping; times are simulation seconds, negative until the event happens.
struct FlightEvents {
  double liftoff_time = -1.0;
  double rail_exit_time = -1.0;
  double rail_exit_speed = 0.0;
  double burnout_time = -1.0;
  double burnout_speed = 0.0;
  double apogee_time = -1.0;
  double apogee_m = 0.0;
  double max_speed = 0.0;
  double max_mach = 0.0;
  double max_dynamic_pressure = 0.0;
  double drogue_time = -1.0;
  double main_time = -1.0;
  double landing_time = -1.0;
  double landing_speed = 0.0;
};

class RocketSim {
 public:
  static constexpr double kDefaultStep = 0.01;  // s, from the accuracy study (test_accuracy)

  // step_s must divide 0.01 s (throws std::runtime_error otherwise). Keeps a reference to vehicle.
  RocketSim(const Vehicle& vehicle, double step_s = kDefaultStep);

  // Advances one step with the inputs held constant.
  void Step(const SimInputs& in);

  // Start tilted on the pad/rail (the rail follows the body axis) ...
  void SetInitialAttitude(const Eigen::Quaterniond& q_WB);
  // ... or anywhere in free flight (marks liftoff and rail exit at the current time).
  void SetFreeFlightState(const RigidState& state);

  double time() const { return t_; }
  double step() const { return h_; }
  RigidState state() const;
  const Eigen::Vector3d& p_W() const { return p_; }
  const Eigen::Vector3d& v_W() const { return v_; }
  const Eigen::Quaterniond& q_WB() const { return q_; }
  const Eigen::Vector3d& w_B() const { return w_; }
  FlightPhase phase() const { return phase_; }
  const FlightEvents& events() const { return ev_; }
  const Vehicle& vehicle() const { return veh_; }

  // Instantaneous figures at the current time with the last step's inputs.
  double mass() const;
  MassProperties mass_properties() const;
  double thrust() const;
  Eigen::Vector3d specific_force_B() const;  // (total force - gravity force) / m, body axes
  double angle_of_attack() const;            // rad, 0 when the air speed is ~0
  double mach() const;
  double dynamic_pressure() const;
  double tilt() const;  // rad

 private:
  using State = Eigen::Matrix<double, 13, 1>;
  struct StepConst {
    Eigen::Vector3d d_B;      // thrust direction
    Eigen::Vector3d r_off_B;  // thrust line offset from the pivot
    Eigen::Vector3d wind_W;
    double motor_roll_noise_nm = 0.0;
  };
  State Pack() const;
  void Unpack(const State& x);
  // The state derivative; with kTranslationOnly the rotational rows are left zero (what the
  // specific force needs, without the moments).
  template <bool kTranslationOnly = false>
  State Derivative(double t, const State& x, const StepConst& c, std::size_t& hint) const;
  // The roll moment about body z beyond the thrust line's (roll_aero.hpp and the motor's torque)
  // at air density rho, air speed `speed` (body air velocity (bx, by, bz)), height z above the
  // pad, roll rate wz and thrust.
  double RollMoment(double rho, double speed, double bx, double by, double bz, double z, double wz,
                    double thrust, const StepConst& c) const;
  // Refreshes c_ for the inputs (the gimbal rotation only when the angles changed).
  void UpdateConst(const SimInputs& in);
  double ChuteCds(double t) const;
  // Axial C_d at air speed squared `speed2`, height z above the site, thrust `thrust` and time t
  // (force_laws.hpp; the power-on curve while the motor pushes, when the airframe gives one; the
  // air brakes while deployed, air_brakes.hpp).
  double DragCoefficient(double speed2, double z, double thrust, double t) const {
    const DragCurve* curve = veh_.DragCurveAt(thrust);
    const double cd = atm_ != nullptr
                          ? DragCoefficientAtSoundSpeed(veh_.cd, curve, speed2,
                                                        atm_->SpeedOfSound(z + atm_offset_))
                          : DragCoefficientAt(veh_.cd, curve, speed2, veh_.site_elevation_m + z);
    if (veh_.air_brakes.empty()) return cd;
    return veh_.air_brakes.DragCoefficient(cd, t - veh_.ignition_time_s,
                                           MachAt(speed2, SoundSpeed(z)), veh_.air_brakes_scale);
  }
  // Air density and speed of sound at height z above the pad.
  double Density(double z) const {
    return atm_ != nullptr ? atm_->Density(z + atm_offset_) : density_(veh_.site_elevation_m + z);
  }
  double SoundSpeed(double z) const {
    return atm_ != nullptr ? atm_->SpeedOfSound(z + atm_offset_)
                           : SpeedOfSound(veh_.site_elevation_m + z);
  }
  double GravityAt(double z) const {
    return veh_.gravity_inverse_square ? isa::Gravity(veh_.site_elevation_m + z, true) : kG0;
  }

  const Vehicle& veh_;
  double h_;
  bool roll_active_;  // the vehicle's roll_active, or a free start spinning (SetFreeFlightState)
  double t_ = 0.0;
  long step_count_ = 0;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_;
  Eigen::Vector3d w_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rail_axis_W_;
  FlightPhase phase_ = FlightPhase::kPad;
  FlightEvents ev_;
  SimInputs last_in_;
  StepConst c_;  // of last_in_
  bool have_c_ = false;
  const DensityTable& density_ = DensityTable::Standard();
  const AtmosphereProfile* atm_ = nullptr;  // the vehicle's, or nullptr: ISA
  double atm_offset_ = 0.0;                 // height above the pad to the profile's datum
  mutable std::size_t hint_ = 0;
  // Simulation times where the forcing has a kink: the thrust curve's points (piecewise linear in
  // time) and the moment the propellant runs out (the mass stops falling). A step that holds one
  // is integrated in pieces split there (rk4.hpp, the fit's point mass likewise): RK4 across a
  // kink is only second order, and the fit, which compares a logged flight with the model to
  // 1e-4, would see that error.
  std::vector<double> kinks_;
  std::size_t next_kink_ = 0;
  // Thrust and mass properties depend on the time alone: RK4's two midpoint stages share them,
  // and so do the specific force at the end of a step and the next step's first stage.
  struct MotorState {
    double t = std::numeric_limits<double>::quiet_NaN();  // of the figures below; NaN: none yet
    double thrust = 0.0;
    double impulse = 0.0;  // of mp
    MassProperties mp{};
  };
  mutable MotorState motor_;
  const MotorState& MotorAt(double t, std::size_t& hint) const;
};

enum class StopAt { kApogee, kLanding };

// The gimbal-centred, windless flight of a vehicle, to apogee or to landing (drogue at apogee,
// main below the airframe's main altitude, given as main_altitude_m). Returns the final sim.
struct NominalFlight {
  FlightEvents events;
  double final_time = 0.0;
};
NominalFlight FlyNominal(const Vehicle& vehicle, double step_s, StopAt stop,
                         double main_altitude_m = 61.0, double max_time_s = 600.0);

}  // namespace tvc
