// The diagnosis of an airframe on which no candidate met the margin limits (infeasible.hpp).
#include "tvc/tuner/tune/infeasible.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tvc/core/math.hpp"

namespace tvc::tuner {

ControlAuthority AuthorityAt(const FlightCondition& c, double max_gimbal_deg) {
  ControlAuthority a;
  a.control_nm_per_rad = c.thrust_n * c.moment_arm_m;
  a.aero_nm_per_rad = std::abs(c.aero_stiffness_per_s2) * c.inertia_kgm2;
  const double moment = a.control_nm_per_rad * std::sin(max_gimbal_deg * kDegToRad);
  a.held_rad =
      a.aero_nm_per_rad > 0.0 ? std::asin(std::min(1.0, moment / a.aero_nm_per_rad)) : kPi / 2.0;
  return a;
}

std::vector<std::string> DiagnoseInfeasible(const MarginReport& closest, const MarginLimits& limits,
                                            const Airframe& airframe) {
  std::vector<std::string> out;
  const std::vector<double> s =
      MarginShortfalls(closest.margins, limits, closest.timing.control_rate_hz);
  if (s.empty()) return out;
  // MarginShortfalls: four per condition (upward GM, downward GM, PM, DM).
  const size_t worst = static_cast<size_t>(std::max_element(s.begin(), s.end()) - s.begin());
  const FlightCondition& c = closest.conditions[worst / 4];
  const Margins& m = closest.margins[worst / 4];
  const std::string where =
      fmt::format("at {} (t {:.2f} s, V {:.1f} m/s)", c.name, c.t_s, c.speed_mps);
  if (!m.stable) {
    out.push_back(fmt::format("binding: the closed loop is unstable {} (spectral radius {:.4f})",
                              where, m.spectral_radius));
  } else {
    switch (worst % 4) {
      case 0:
        out.push_back(
            fmt::format("binding: upward gain margin {:.1f} dB {} against {:g} dB, "
                        "phase crossover {:.2f} Hz",
                        m.gain_margin_db, where, limits.gain_margin_db(), m.phase_crossover_hz));
        break;
      case 1:
        out.push_back(
            fmt::format("binding: downward gain margin {:.1f} dB {} against {:g} dB "
                        "(the airframe needs a least loop gain)",
                        m.gain_margin_low_db, where, limits.gain_margin_db()));
        break;
      case 2:
        out.push_back(
            fmt::format("binding: phase margin {:.1f} deg {} against {:g} deg, "
                        "crossover {:.2f} Hz",
                        m.phase_margin_deg, where, limits.phase_margin_deg(), m.crossover_hz));
        break;
      default:
        out.push_back(
            fmt::format("binding: delay margin {:.1f} ms ({:.2f} ticks) {} against {:g} "
                        "ticks, crossover {:.2f} Hz",
                        1e3 * m.delay_margin_s, m.delay_margin_s * closest.timing.control_rate_hz,
                        where, limits.delay_margin_ticks(), m.crossover_hz));
    }
  }
  // Control authority: the gimbal's moment per radian against the airframe's, and the angle of
  // attack full gimbal holds.
  const ControlAuthority auth = AuthorityAt(c, airframe.gimbal.max_angle_deg);
  const double control = auth.control_nm_per_rad;
  const double aero = auth.aero_nm_per_rad;
  if (aero > 0.0) {
    const double held = auth.held_rad;
    out.push_back(fmt::format(
        "authority {}: T l = {:.3g} N m/rad against the aerodynamic moment N_alpha d = {:.3g} N "
        "m/rad ({}); full gimbal ({:g} deg) holds {:.1f} deg of angle of attack",
        c.name, control, aero, c.aero_stiffness_per_s2 < 0.0 ? "destabilising" : "restoring",
        airframe.gimbal.max_angle_deg, held * kRadToDeg));
  }
  // The actuator and the loop's dead time against the crossover.
  const double wc_hz = m.stable ? m.crossover_hz : 0.0;
  const LoopTiming& t = closest.timing;
  const double servo_hz = t.time_constant_s > 0.0 ? 1.0 / (2.0 * kPi * t.time_constant_s) : 0.0;
  if (wc_hz > 0.0) {
    const double dead = (t.sensor_latency_ticks + 1) / t.control_rate_hz + t.time_constant_s;
    out.push_back(fmt::format(
        "actuator: servo bandwidth {:.2f} Hz (time constant {:g} s) against the {:.2f} Hz "
        "crossover; sensor age, tick and servo lag ({:.0f} ms) cost {:.0f} deg of phase there; "
        "the {:g} deg/s rate limit allows a {:.2f} deg swing at that frequency",
        servo_hz, t.time_constant_s, wc_hz, 1e3 * dead, 360.0 * wc_hz * dead, t.rate_limit_dps,
        m.rate_limit_amplitude_deg));
  }
  if (t.lowest_demanded_hz > 0.0)
    out.push_back(
        fmt::format("margins demanded at crossovers above {:.2f} Hz (2 rad of turn "
                    "within the {:.2f} s controlled ascent)",
                    t.lowest_demanded_hz, 1.0 / (kPi * t.lowest_demanded_hz)));
  return out;
}

}  // namespace tvc::tuner
