#include "sil_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "tvc/core/math.hpp"

namespace tvc {

SilMetrics::SilMetrics(double tick_s, double burnout_s, double loss_of_control_tilt_deg)
    : tick_s_(tick_s), burnout_s_(burnout_s), loss_of_control_tilt_deg_(loss_of_control_tilt_deg) {}

bool SilMetrics::Powered(double t, const RocketSim& sim) const {
  const FlightEvents& ev = sim.events();
  return ev.rail_exit_time >= 0.0 && t >= ev.rail_exit_time && t <= burnout_s_ &&
         sim.phase() == FlightPhase::kFreeFlight;
}

void SilMetrics::AddPowered(double tilt_deg, bool gimbal_saturated,
                            const std::array<double, 2>& cmd_rad) {
  tilt_sq_ += tilt_deg * tilt_deg;
  tilt_max_ = std::max(tilt_max_, tilt_deg);
  if (gimbal_saturated) ++saturated_ticks_;
  if (have_last_cmd_) {
    for (size_t i = 0; i < 2; ++i) {
      const double rate = (cmd_rad[i] - last_cmd_[i]) / tick_s_ * kRadToDeg;
      rate_sq_ += rate * rate;
    }
  }
  ++powered_ticks_;
  if (tilt_deg > loss_of_control_tilt_deg_) loss_of_control_ = true;
}

void SilMetrics::AddTick(double t, const RocketSim& sim, bool gimbal_saturated,
                         const std::array<double, 2>& cmd_rad) {
  if (Powered(t, sim)) AddPowered(sim.tilt() * kRadToDeg, gimbal_saturated, cmd_rad);
  last_cmd_ = cmd_rad;
  have_last_cmd_ = true;
  max_roll_rate_ = std::max(max_roll_rate_, std::abs(sim.w_B().z()));
  if (!apogee_seen_ && sim.events().apogee_time >= 0.0) {
    apogee_seen_ = true;
    drift_at_apogee_m_ = sim.p_W().head<2>().norm();
  }
}

void SilMetrics::FinishPowered(FlightMetrics& m) const {
  if (powered_ticks_ <= 0) return;
  const double ticks = static_cast<double>(powered_ticks_);
  m.tilt_rms_deg = std::sqrt(tilt_sq_ / ticks);
  m.tilt_max_deg = tilt_max_;
  m.gimbal_saturated_fraction = static_cast<double>(saturated_ticks_) / ticks;
  m.gimbal_saturated_time_s = static_cast<double>(saturated_ticks_) * tick_s_;
  m.gimbal_rate_rms_dps = std::sqrt(rate_sq_ / (2.0 * ticks));
}

void SilMetrics::Finish(const RocketSim& sim, const Vehicle& vehicle, bool finite,
                        FlightMetrics& m) const {
  const FlightEvents& ev = sim.events();
  m.finite = finite;
  m.loss_of_control = loss_of_control_;
  m.drift_at_apogee_m = drift_at_apogee_m_;
  m.apogee_m = ev.apogee_m;
  m.t_apogee_s = ev.apogee_time;
  m.max_speed_mps = ev.max_speed;
  m.burnout_speed_mps = ev.burnout_speed;
  m.rail_exit_speed_mps = ev.rail_exit_speed;
  m.max_mach = ev.max_mach;
  m.max_roll_rate_radps = max_roll_rate_;
  m.max_dynamic_pressure_pa = ev.max_dynamic_pressure;
  m.static_margin_liftoff_cal = vehicle.static_margin_liftoff_cal;
  m.static_margin_burnout_cal = vehicle.static_margin_burnout_cal;
  FinishPowered(m);
  m.landed = sim.phase() == FlightPhase::kLanded;
  m.no_liftoff = ev.rail_exit_time < 0.0;
  m.landing_speed_mps = ev.landing_speed;
  if (m.landed) {
    // The simulator stops the landed rocket at the interpolated touchdown point.
    m.landing_x_m = sim.p_W().x();
    m.landing_y_m = sim.p_W().y();
  }
  m.flight_time_s = sim.time();
  if (!finite) m.tilt_rms_deg = m.tilt_max_deg = std::nan("");
}

}  // namespace tvc
