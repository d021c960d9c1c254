// The immutable description of one flight's vehicle: the airframe with its motor, after the
// per-flight variation (vehicle_variation.hpp) is applied. Built once per flight; RocketSim only
// reads it, so one Vehicle may be shared by several simulations (threads).
//
// Stations are measured from the nose tip, positive aft; a station s sits at body z = cg - s.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "tvc/core/air_brakes.hpp"
#include "tvc/core/atmosphere_profile.hpp"
#include "tvc/core/barrowman.hpp"
#include "tvc/core/drag_curve.hpp"
#include "tvc/core/mass_model.hpp"
#include "tvc/core/params.hpp"
#include "tvc/core/roll_aero.hpp"
#include "tvc/core/thrust_curve.hpp"
#include "tvc/core/translational.hpp"
#include "tvc/core/vehicle_variation.hpp"

namespace tvc {

struct Vehicle {
  ThrustCurve curve;  // scaled by the variation's thrust_scale; time from ignition
  double ignition_time_s = 0.0;
  double exhaust_velocity = 0.0;  // m/s
  MassModel mass;

  double reference_area = 0.0;
  double reference_diameter = 0.0;
  double cd = 0.0;       // axial, at low Mach; scaled by the variation
  DragCurve drag_curve;  // C_d(M) / C_d (empty: constant); power off, and on without the next
  DragCurve drag_curve_power_on;  // while the motor burns, on the same C_d (empty: drag_curve)
  AirBrakes air_brakes;           // passive, scheduled (air_brakes.hpp); empty: none
  double air_brakes_scale = 1.0;  // the brakes' C_d scale: the variation's cd_scale
  double cn_alpha = 0.0;
  double cp_m = 0.0;
  // Damping sums over the lifting components: sum(CNa_i), sum(CNa_i x_i), sum(CNa_i x_i^2).
  double damping_s0 = 0.0, damping_s1 = 0.0, damping_s2 = 0.0;
  double extra_cmq = 0.0;  // AeroParams::pitch_damping

  double pivot_m = 0.0;
  Eigen::Vector3d thrust_dir_motor = Eigen::Vector3d::UnitZ();  // misaligned thrust line
  Eigen::Vector3d thrust_offset_motor = Eigen::Vector3d::Zero();

  // Roll about the rocket's axis (roll_aero.hpp) and what rolls it in this flight. roll_active:
  // something does (a turned fin, the motor's torque, a thrust line offset sideways, the gimbal
  // turned about the axis, a held rate); without it the roll rate stays at round-off (1e-20 rad/s
  // from Euler's cross terms), so the roll moments are left out and such a flight is the same bit
  // for bit as one of a model without them.
  RollAero roll;
  bool roll_active = false;
  double motor_roll_torque_nm = 0.0;  // at average_thrust_n, scaled with the thrust
  double average_thrust_n = 0.0;      // total impulse / burn time
  double gimbal_roll_rad = 0.0;       // the gimbal's axes turned about body z
  std::optional<double> held_roll_rate_radps;

  double rail_length = 0.0;
  Eigen::Quaterniond initial_attitude = Eigen::Quaterniond::Identity();

  double drogue_cds = 0.0;
  double main_cds = 0.0;
  double inflation_time = 0.0;
  double site_elevation_m = 0.0;
  bool gravity_inverse_square = false;
  // The launch day's atmosphere (the scenario's [atmosphere]); nullptr: the ISA at the site's
  // elevation. Not set by BuildVehicle: the flight (FlySil) sets it from its disturbances.
  std::shared_ptr<const AtmosphereProfile> atmosphere;

  // Reported figures.
  double total_impulse = 0.0;
  double burn_time = 0.0;  // from ignition
  double static_margin_liftoff_cal = 0.0;
  double static_margin_burnout_cal = 0.0;
  MassProperties liftoff;
  MassProperties burnout;

  // The point-mass model of this vehicle (for fits and quick checks).
  TranslationalModel Translational() const {
    TranslationalModel m{&curve,     mass, reference_area, site_elevation_m, gravity_inverse_square,
                         &drag_curve};
    m.atmosphere = atmosphere.get();
    m.drag_curve_power_on = PowerOnCurve();
    if (!air_brakes.empty()) {
      m.air_brakes = &air_brakes;
      m.air_brakes_cd_reference = cd / air_brakes_scale;
    }
    return m;
  }
  // The drag curve at thrust `thrust_n`: the power-on one while the motor pushes, when given.
  const DragCurve* DragCurveAt(double thrust_n) const {
    return thrust_n > 0.0 && !drag_curve_power_on.empty() ? &drag_curve_power_on : &drag_curve;
  }
  const DragCurve* PowerOnCurve() const {
    return drag_curve_power_on.empty() ? nullptr : &drag_curve_power_on;
  }
};

// The thrust table under the shape variation of VehicleVariation (burn_time_scale, shape_warp):
// the same number of points, mapped by the warp, with the table's trapezoidal impulse kept.
// The pitch/yaw damping law (aero.hpp) for this vehicle: the moment per unit body rate, N m s/rad
// (negative: against the rate), at air density rho_kgm3 and air speed speed_mps with the CG at
// cg_m, -(rho V A / 2) sum(CNa_i (x_i - x_cg)^2) + (rho V A d^2 / 4) C_mq. One definition for the
// 6-DoF model (rocket_sim.cpp) and the margins' linear model (campaign/margins.cpp).
inline double PitchDamping(const Vehicle& v, double rho_kgm3, double speed_mps, double cg_m) {
  const double sum_cna_x2 = v.damping_s2 - 2.0 * cg_m * v.damping_s1 + cg_m * cg_m * v.damping_s0;
  const double area = v.reference_area;
  const double d = v.reference_diameter;
  return -0.5 * rho_kgm3 * speed_mps * area * sum_cna_x2 +
         0.25 * rho_kgm3 * speed_mps * area * d * d * v.extra_cmq;
}

void WarpThrustCurve(const std::vector<double>& time_s, const std::vector<double>& thrust_n,
                     double burn_time_scale, double shape_warp, std::vector<double>& out_time_s,
                     std::vector<double>& out_thrust_n);

// Throws std::runtime_error naming the offending field on an impossible airframe or variation.
Vehicle BuildVehicle(const Airframe& airframe, const VehicleVariation& variation = {});

}  // namespace tvc
