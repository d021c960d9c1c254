// Builds a Vehicle from an airframe and a per-flight variation; see vehicle.hpp.
#include "tvc/core/vehicle.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/thrust_curve.hpp"

namespace tvc {
namespace {

void Require(bool ok, const Airframe& a, const std::string& what) {
  if (!ok) {
    throw std::runtime_error((a.source.empty() ? std::string("airframe") : a.source) + ": " + what);
  }
}

}  // namespace

void WarpThrustCurve(const std::vector<double>& time_s, const std::vector<double>& thrust_n,
                     double burn_time_scale, double shape_warp, std::vector<double>& out_time_s,
                     std::vector<double>& out_thrust_n) {
  const double burn = time_s.back();
  const double k = kPi / burn;
  out_time_s.resize(time_s.size());
  out_thrust_n.resize(time_s.size());
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    const double tau = time_s[i];
    out_time_s[i] = burn_time_scale * (tau + shape_warp / k * std::sin(k * tau));
    out_thrust_n[i] = thrust_n[i] / (burn_time_scale * (1.0 + shape_warp * std::cos(k * tau)));
  }
  // The piecewise-linear table through the mapped points holds the impulse to second order in
  // the point spacing; one factor makes it exact.
  const double before = TrapezoidImpulse(time_s, thrust_n);
  const double after = TrapezoidImpulse(out_time_s, out_thrust_n);
  if (after > 0.0) {
    for (double& f : out_thrust_n) f *= before / after;
  }
}

Vehicle BuildVehicle(const Airframe& a, const VehicleVariation& var) {
  const MotorData& m = a.motor_data;
  Require(m.time_s.size() >= 2, a, "motor: no thrust curve loaded");
  Require(a.body.diameter_m > 0.0, a, "body.diameter_m must be > 0");
  Require(a.mass.mass_kg > 0.0, a, "mass.mass_kg must be > 0");
  Require(a.mass.inertia_transverse_kgm2 > 0.0 && a.mass.inertia_axial_kgm2 > 0.0, a,
          "mass inertias must be > 0");
  Require(m.loaded_kg >= m.propellant_kg && m.propellant_kg > 0.0, a,
          "motor: loaded mass must be at least the propellant mass > 0");
  Require(var.thrust_scale > 0.0 && var.mass_scale > 0.0 && var.inertia_scale > 0.0 &&
              var.cd_scale >= 0.0 && var.ignition_delay_s >= 0.0,
          a, "variation: scales must be positive and the ignition delay >= 0");
  Require(a.rail.length_m >= 0.0, a, "rail.length_m must be >= 0");

  Require(var.burn_time_scale > 0.0 && std::isfinite(var.burn_time_scale) &&
              std::abs(var.shape_warp) <= kMaxShapeWarp && std::isfinite(var.pivot_shift_m),
          a, "variation: burn-time scale must be > 0, |shape warp| <= 0.5, pivot shift finite");

  Vehicle v;
  if (var.burn_time_scale == 1.0 && var.shape_warp == 0.0) {
    v.curve = ThrustCurve(m.time_s, m.thrust_n, var.thrust_scale);
  } else {
    std::vector<double> t_s;
    std::vector<double> f_n;
    WarpThrustCurve(m.time_s, m.thrust_n, var.burn_time_scale, var.shape_warp, t_s, f_n);
    v.curve = ThrustCurve(t_s, f_n, var.thrust_scale);
  }
  v.ignition_time_s = var.ignition_delay_s;
  v.total_impulse = v.curve.total_impulse();
  v.burn_time = v.curve.burn_time();
  // The default exhaust velocity burns exactly the loaded propellant over the (scaled) curve.
  v.exhaust_velocity = a.motor.exhaust_velocity_mps.value_or(v.total_impulse / m.propellant_kg);
  Require(v.exhaust_velocity > 0.0, a, "motor.exhaust_velocity_mps must be > 0");

  MassModel& mm = v.mass;
  mm.rocket_mass = a.mass.mass_kg * var.mass_scale;
  mm.rocket_cg_m = a.mass.cg_m + var.cg_shift_m;
  mm.rocket_inertia_transverse = a.mass.inertia_transverse_kgm2 * var.inertia_scale;
  mm.rocket_inertia_axial = a.mass.inertia_axial_kgm2 * var.inertia_scale;
  mm.casing_mass = m.loaded_kg - m.propellant_kg;
  mm.propellant_mass = m.propellant_kg;
  mm.motor_cg_m = a.motor.position_m - a.motor.cg_from_nozzle_m;
  mm.motor_length = m.length_m;
  mm.casing_radius = a.motor.casing_radius_m;
  mm.propellant_radius = 0.5 * m.diameter_m;
  if (a.motor.constant_mass_flow) {
    mm.flow_time = v.burn_time;
    mm.flow_impulse = v.total_impulse;
  }

  v.reference_diameter = a.body.diameter_m;
  v.reference_area =
      a.aero.reference_area_m2.value_or(0.25 * kPi * a.body.diameter_m * a.body.diameter_m);
  v.cd = a.aero.cd * var.cd_scale;
  v.drag_curve = DragCurve(a.aero.cd_mach);
  if (!a.aero.cd_mach_power_on.empty()) {
    Require(!a.aero.cd_mach.empty(), a,
            "aero.cd_mach_power_on needs the power-off curve (aero.cd_mach or aero.cd_mach_file)");
    v.drag_curve_power_on = DragCurve(a.aero.cd_mach_power_on, a.aero.cd_mach.front()[1]);
  }
  if (!a.air_brakes.cd.empty() && !a.air_brakes.schedule.empty()) {
    const double brakes_area = a.air_brakes.reference_area_m2.value_or(v.reference_area);
    Require(brakes_area > 0.0, a, "air_brakes.reference_area_m2 must be positive");
    v.air_brakes = AirBrakes(a.air_brakes.cd, a.air_brakes.schedule, brakes_area / v.reference_area,
                             a.air_brakes.override_rocket_drag);
    v.air_brakes_scale = var.cd_scale;
  }
  const BarrowmanResult b = Barrowman(a);
  if (a.aero.cn_alpha_per_rad || a.aero.cp_m) {
    // Given figures replace the estimate; damping then treats them as one lifting component.
    v.cn_alpha = a.aero.cn_alpha_per_rad.value_or(b.cn_alpha);
    v.cp_m = a.aero.cp_m.value_or(b.cp_m);
    v.damping_s0 = v.cn_alpha;
    v.damping_s1 = v.cn_alpha * v.cp_m;
    v.damping_s2 = v.cn_alpha * v.cp_m * v.cp_m;
  } else {
    v.cn_alpha = b.cn_alpha;
    v.cp_m = b.cp_m;
    for (const AeroComponent& c : b.components) {
      v.damping_s0 += c.cn_alpha;
      v.damping_s1 += c.cn_alpha * c.cp_m;
      v.damping_s2 += c.cn_alpha * c.cp_m * c.cp_m;
    }
  }
  v.extra_cmq = a.aero.pitch_damping;

  v.pivot_m = a.gimbal.pivot_m + var.pivot_shift_m;
  const double ma = var.misalignment_rad;
  const double maz = var.misalignment_azimuth_rad;
  v.thrust_dir_motor =
      Eigen::Vector3d(std::sin(ma) * std::cos(maz), std::sin(ma) * std::sin(maz), std::cos(ma));
  v.thrust_offset_motor =
      Eigen::Vector3d(var.thrust_offset_m * std::cos(var.thrust_offset_azimuth_rad),
                      var.thrust_offset_m * std::sin(var.thrust_offset_azimuth_rad), 0.0);

  // Roll: each fin set at the body radius Barrowman's method takes (its mid-root station), the
  // flight's drawn misalignments dealt out to the fins in order.
  if (!a.fin_sets.empty()) {
    const BodyProfile profile(a.body, a.nose, a.transitions);
    std::size_t next_fin = 0;
    for (const FinParams& f : a.fin_sets) {
      if (f.count <= 0) continue;
      std::vector<double> drawn;
      for (int i = 0; i < f.count; ++i, ++next_fin) {
        drawn.push_back(
            next_fin < var.fin_misalignment_rad.size() ? var.fin_misalignment_rad[next_fin] : 0.0);
      }
      const double root_radius = profile.RadiusAt(f.position_m + 0.5 * Planform(f).length_m);
      v.roll.sets.push_back(RollFinSetOf(f, root_radius, drawn));
      v.roll.forcing = v.roll.forcing || v.roll.sets.back().cant_sum_rad != 0.0;
    }
  }
  v.motor_roll_torque_nm = var.motor_roll_torque_nm;
  v.average_thrust_n = v.burn_time > 0.0 ? v.total_impulse / v.burn_time : 0.0;
  v.gimbal_roll_rad = var.gimbal_roll_rad;
  v.held_roll_rate_radps = var.held_roll_rate_radps;
  Require(std::isfinite(var.motor_roll_torque_nm) && std::isfinite(var.gimbal_roll_rad) &&
              (!var.held_roll_rate_radps || std::isfinite(*var.held_roll_rate_radps)),
          a, "variation: roll torque, gimbal roll and held roll rate must be finite");
  v.roll_active = v.roll.forcing || var.motor_roll_torque_nm != 0.0 || var.motor_roll_noise ||
                  var.thrust_offset_m != 0.0 || var.gimbal_roll_rad != 0.0 ||
                  var.held_roll_rate_radps.has_value();

  v.rail_length = a.rail.length_m;
  v.initial_attitude = TiltedAttitude(var.rail_tilt_rad, var.rail_tilt_azimuth_rad);
  v.drogue_cds = a.recovery.drogue_cds_m2;
  v.main_cds = a.recovery.main_cds_m2;
  v.inflation_time = a.recovery.inflation_time_s;
  v.site_elevation_m = a.site.elevation_m;
  v.gravity_inverse_square = a.site.gravity_inverse_square;

  v.liftoff = mm.Properties(0.0, v.exhaust_velocity);
  v.burnout = mm.Properties(v.total_impulse, v.exhaust_velocity);
  v.static_margin_liftoff_cal = (v.cp_m - v.liftoff.cg_m) / v.reference_diameter;
  v.static_margin_burnout_cal = (v.cp_m - v.burnout.cg_m) / v.reference_diameter;
  return v;
}

}  // namespace tvc
