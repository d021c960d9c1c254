// Starting gains from an airframe's own figures, for a rocket no header was tuned for: a
// loop-shaping rule on the frozen-condition model of campaign/margins.hpp, so that a team's first
// tuning run needs no hand-made start header.
//
// The flight software asks for an angular acceleration and divides it by T l / I', so the
// attitude loop it closes is a double integrator plus the airframe's stiffness K_a (> 0 with
// fins, < 0 finless), behind a dead time tau_d that is the loop's own:
//   tau_d = (sensor latency + 1 tick) T   the IMU's age and the tick's hold and integration
//         + tau_servo + (m - 1) T / 2     the servo's lag and its refresh's mean hold
//         + sqrt(2) / (2 pi f_c)          the Butterworth biquad's group delay at low frequency
// The crossover is put where that dead time costs 20 deg of phase, w_c = 0.35 / tau_d, and the
// PD part leads by 70 deg there (a 50 deg phase margin before the integral and the filter's
// further lag): Kp' = w_c^2 cos 70 deg, Kd = w_c sin 70 deg, so |L(j w_c)| = 1 on the double
// integrator. An airframe that diverges by itself (K_a < 0 anywhere on the powered ascent) needs
// its stiffness cancelled on top: Kp = Kp' + max(0, -min K_a). The integral's zero a decade
// below the crossover: Ki = 0.1 w_c Kp. The cutoff at 0.8 of the Nyquist frequency. Each figure
// is then clamped into its [tuning] bounds. The search (tune/optimize.hpp) restores the margins
// from there when the rule's gains miss them, and improves on it.
#pragma once

#include <string>

#include "tvc/core/params.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/tuner/formats/gains.hpp"

namespace tvc::tuner {

struct FirstGainsReport {
  Gains gains;
  double dead_time_s = 0.0;      // tau_d
  double crossover_hz = 0.0;     // w_c / (2 pi)
  double least_stiffness = 0.0;  // min K_a over the powered ascent, 1/s^2
  std::string summary;           // one line, for the terminal and the report
};

// `base`: the airframe's configuration (ConfigForAirframe), for the flight software's burnout
// threshold and thrust floor; its gains are not used. `fallback` gives the figures the rule
// leaves alone (the integral limit).
FirstGainsReport FirstGains(const Airframe& airframe, const Scenario& scenario,
                            const fw::Config& base, const Gains& fallback,
                            const TuningBounds& bounds);

}  // namespace tvc::tuner
