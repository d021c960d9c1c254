// Starting gains from the airframe's own figures; the rule is described in first_gains.hpp.
#include "tvc/tuner/tune/first_gains.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tvc/core/math.hpp"
#include "tvc/tuner/campaign/margins.hpp"

namespace tvc::tuner {

FirstGainsReport FirstGains(const Airframe& airframe, const Scenario& scenario,
                            const fw::Config& base, const Gains& fallback,
                            const TuningBounds& bounds) {
  const LoopTiming t = TimingFor(airframe, scenario, base, 0.0);
  const double T = 1.0 / t.control_rate_hz;
  const double nyquist_hz = 0.5 * t.control_rate_hz;
  const double cutoff = std::clamp(0.8 * nyquist_hz, bounds.cutoff_hz.lo(),
                                   std::min(bounds.cutoff_hz.hi(), nyquist_hz));
  const int refresh_ticks =
      std::max(1, static_cast<int>(std::lround(t.control_rate_hz / t.update_hz)));
  FirstGainsReport r;
  r.dead_time_s = (t.sensor_latency_ticks + 1) * T + t.time_constant_s +
                  0.5 * (refresh_ticks - 1) * T + std::sqrt(2.0) / (2.0 * kPi * cutoff);
  const double wc = 0.35 / r.dead_time_s;
  r.crossover_hz = wc / (2.0 * kPi);
  r.least_stiffness = std::numeric_limits<double>::infinity();
  for (const FlightCondition& c : NominalConditions(airframe, base))
    r.least_stiffness = std::min(r.least_stiffness, c.aero_stiffness_per_s2);
  const double lead = 70.0 * kDegToRad;
  const double kp = wc * wc * std::cos(lead) + std::max(0.0, -r.least_stiffness);
  r.gains = fallback;
  r.gains.kp_per_s2 = std::clamp(kp, bounds.kp.lo(), bounds.kp.hi());
  r.gains.kd_per_s = std::clamp(wc * std::sin(lead), bounds.kd.lo(), bounds.kd.hi());
  r.gains.ki_per_s3 = std::clamp(0.1 * wc * r.gains.kp_per_s2, bounds.ki.lo(), bounds.ki.hi());
  r.gains.cutoff_hz = cutoff;
  r.summary = fmt::format(
      "from the airframe's own figures: dead time {:.1f} ms, crossover {:.2f} Hz, least "
      "stiffness K_a {:.1f} /s^2: Kp {:.4g} /s^2, Ki {:.4g} /s^3, Kd {:.4g} /s, cutoff {:.4g} Hz",
      1e3 * r.dead_time_s, r.crossover_hz, r.least_stiffness, r.gains.kp_per_s2, r.gains.ki_per_s3,
      r.gains.kd_per_s, r.gains.cutoff_hz);
  return r;
}

}  // namespace tvc::tuner
