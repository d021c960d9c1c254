// Classical stability margins of the attitude loop as the flight software closes it, from the
// frequency response of the discrete (z-domain) loop at the control rate.
//
// One pitch (or yaw) plane, linearised about vertical flight at a frozen flight condition (speed
// V, thrust T, drag D, mass m, CG, transverse inertia I', air density) taken from the nominal
// 6-DoF flight (gimbal centred, no wind: it stays vertical). States of the airframe, with
// theta the tilt, q = theta' the body rate, gamma the flight path's angle from vertical,
// alpha = theta - gamma the angle of attack and d the nozzle angle (positive: positive torque):
//   q'     = -K_a alpha - K_q q + B d,           K_a = N_a (x_cp - x_cg) / I',  B = T l / I'
//   gamma' = ((T - D + N_a) alpha - T d) / (m V) + g gamma / V     (the thrust's and the normal
//            force's turn of the path, and gravity's turn of a tilted path)
// with N_a = C_N_alpha qbar A, K_q = (rho V A / 2) sum(C_N_alpha_i x_i^2) / I' (the 6-DoF
// model's damping, aero.hpp) and l the pivot's distance aft of the CG. For a finless rocket
// x_cp < x_cg and K_a < 0: the airframe alone diverges.
// The actuator as the SIL integrates it: the command is latched at the control tick (held, the
// zero-order hold), each physics step h the nozzle moves by (1 - exp(-h / tau)) of its distance
// to the command and the airframe sees that angle over the step; the tick map is the exact
// product of the steps. A servo refreshed at update_hz below the control rate (m = rate /
// update_hz ticks per frame) holds one command of m: modelled by its fundamental, the mean of the
// last m commands (the hold's mean delay (m - 1) / 2 ticks and its sinc attenuation).
// Small-signal: the rate limit, deadband, resolution and the gimbal's angle limit are left out;
// the rate limit is inactive while the nozzle's swing at the crossover, A, keeps A w_c below the
// limit, so the report gives A_max = rate_limit / w_c (the largest oscillation the linear margins
// describe).
// The sensor: the IMU's latency (one 10 ms fusion period) and any extra delay, e^{-j w tau}
// (exact for whole ticks). The flight software (firmware/src/flight_computer.cpp, controller.cpp):
// attitude from the gyro's rectangular integral, theta_k = theta_{k-1} + T w_k; the Butterworth
// biquad (the firmware's float coefficients) on the tilt error and on the rate; PID
// alpha_cmd = -(Kp e_f + Ki I + Kd w_f) with I_k = I_{k-1} + T e_f (used before the update);
// gimbal = alpha_cmd I' / (max(T, T_min) max(l, l_min)) (eq. 3.8 as the firmware bounds it).
// So, broken at the gimbal command, the loop is
//   L(z) = g_c R(z) P(z) z^-L F(z) [ (Kp + Ki T z^-1 / (1 - z^-1)) T / (1 - z^-1) + Kd ],
// g_c = I' / (max(T, T_min) max(l, l_min)), P(z) from the command to the sampled rate.
// Margins: gain margin (upward: the smallest gain multiplier > 1 that puts -1 on the Nyquist
// curve; downward: the largest < 1, for a loop that needs a least gain), phase margin at each gain
// crossover (the smallest over several), delay margin min_i lag_i / w_i, crossover frequency.
// They mean something only for a closed loop that is stable at gain 1: checked from the
// eigenvalues of the closed loop's one-tick map (all states: airframe, actuator, delays, filters,
// integrators), whose spectral radius must be below 1. Given that, the phase margin at a
// crossover is the smallest phase change, lead or lag, that puts L there on -1: the angle between
// L(j w_c) and -1, in [0, 180] deg, wherever the phase has wrapped to (above 0 deg, below
// -360 deg). The delay margin takes the lag alone (a delay only lags): the lag from L's phase down
// to the next odd multiple of -180 deg, over w_c.
// Which gain crossovers are demanded: the phase and delay margins at a gain crossover w_c describe
// the damping of the closed loop's oscillatory pair near w_c at a frozen condition, and the
// condition lasts the controlled ascent (rail exit to burnout, T_c) at most. The pair turns
// through w_c T_c radians in that time; one that turns less than 2 rad (a third of a period) can
// neither ring nor, with its margin used up, grow by more than e^(sigma T_c), sigma << w_c, before
// the ascent is over. So gain crossovers below f_min = 2 / (2 pi T_c) (LowestDemandedHz) are left
// out of the phase and delay margins and counted (Margins::left_out). The gain margins are
// demanded at every phase crossover: a loop gain below the downward margin leaves an airframe
// that diverges by itself (K_a < 0) to diverge at its own rate sqrt(-K_a), whatever the frequency
// of the crossing. The closed loop's stability is demanded at every frequency. docs/MARGINS.md
// gives the reasoning and the SIL cross-check on every corpus airframe.
#pragma once

#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/fw/config.hpp"

namespace tvc::tuner {

// The vehicle at one instant of the nominal flight.
struct FlightCondition {
  std::string name;  // rail_exit, max_q, burnout (or "t=...")
  double t_s = 0.0;  // from the igniter command
  double speed_mps = 0.0;
  double altitude_m = 0.0;  // above the pad
  double thrust_n = 0.0;
  double drag_n = 0.0;
  double mass_kg = 0.0;
  double cg_m = 0.0;
  double inertia_kgm2 = 0.0;  // transverse, about the CG
  double density_kgm3 = 0.0;
  double dynamic_pressure_pa = 0.0;
  double normal_force_per_rad = 0.0;   // N_a = C_N_alpha qbar A
  double aero_stiffness_per_s2 = 0.0;  // K_a (> 0: statically stable)
  double aero_damping_per_s = 0.0;     // K_q
  double control_per_s2 = 0.0;         // B = T l / I' (angular acceleration per rad of gimbal)
  double moment_arm_m = 0.0;           // l: pivot aft of the CG
};

// The loop's timing and actuator (from the airframe's [gimbal] and the sensors).
struct LoopTiming {
  double control_rate_hz = 100.0;
  double step_s = 0.001;  // physics step of the actuator and airframe model
  double time_constant_s = 0.025;
  double update_hz = 100.0;
  double rate_limit_dps = 90.0;
  int sensor_latency_ticks = 1;
  double extra_delay_s = 0.0;       // between actuator and airframe, whole steps (as SilOptions')
  double gain = 1.0;                // loop-gain multiplier (margins tests)
  double lowest_demanded_hz = 0.0;  // crossovers below are left out (LowestDemandedHz)
};

struct Margins {
  bool stable = false;                    // closed loop at gain 1 (spectral radius < 1)
  double spectral_radius = 0.0;           // of the closed loop's one-tick map
  double gain_margin_db = 0.0;            // upward; +inf when no phase crossover above gain 1
  double gain_margin_low_db = 0.0;        // downward (positive dB); +inf when none
  double phase_margin_deg = 0.0;          // smallest over the gain crossovers
  double delay_margin_s = 0.0;            // smallest over the gain crossovers
  double crossover_hz = 0.0;              // gain crossover of the smallest delay margin
  double phase_crossover_hz = 0.0;        // of the upward gain margin (0: none)
  double rate_limit_amplitude_deg = 0.0;  // A_max: nozzle swing at w_c the rate limit allows
  int left_out = 0;                       // gain crossovers below LoopTiming::lowest_demanded_hz
  // The smaller of the two gain margins (what a minimum gain margin constrains).
  double min_gain_margin_db() const {
    return gain_margin_db < gain_margin_low_db ? gain_margin_db : gain_margin_low_db;
  }
};

// The nominal flight's figures every tick from rail exit to burnout (the last tick whose thrust
// is at or above the flight software's burnout threshold), and the three named conditions.
// (The conditions change slowly: the core's default 10 ms step finds them.)
std::vector<FlightCondition> NominalConditions(const Airframe& airframe, const fw::Config& config,
                                               double step_s = 0.01);
std::vector<FlightCondition> KeyConditions(const std::vector<FlightCondition>& along);

// f_min = 2 / (2 pi T_c), T_c the controlled ascent of `along` (rail exit to burnout): the lowest
// frequency at which a frozen-condition margin is demanded (see the top of this file).
double LowestDemandedHz(const std::vector<FlightCondition>& along);

LoopTiming TimingFor(const Airframe& airframe, const Scenario& scenario, const fw::Config& config,
                     double step_s);

// The open loop L(e^{j w T}) at w (rad/s).
std::complex<double> OpenLoop(const fw::Config& config, const FlightCondition& c,
                              const LoopTiming& timing, double w_radps);

Margins ComputeMargins(const fw::Config& config, const FlightCondition& c,
                       const LoopTiming& timing);

// The frequency-response part of the margins, for any loop L(w) (w in rad/s) on [w_lo, w_hi]:
// gain and phase crossovers located on a logarithmic grid and refined by bisection, gain
// crossovers below lowest_demanded_hz left out of the phase and delay margins. Fills the gain,
// phase and delay margins, the crossover frequencies and left_out; `stable` and the spectral radius
// are the caller's.
Margins MarginsOfResponse(const std::function<std::complex<double>(double)>& loop, double w_lo,
                          double w_hi, double lowest_demanded_hz);

// Spectral radius of the closed loop's one-tick map with the loop gain and extra delay of
// `timing` (less the neutral mode of the attitude's offset, see margins.cpp).
double ClosedLoopSpectralRadius(const fw::Config& config, const FlightCondition& c,
                                const LoopTiming& timing);

// Tilt of the linear closed loop after a unit step of the tilt reference, every tick for
// `duration_s` (the condition frozen).
std::vector<double> StepResponse(const fw::Config& config, const FlightCondition& c,
                                 const LoopTiming& timing, double duration_s);

// Constraint values for the optimiser, <= 0 when met: one per (condition, limit), each the
// shortfall relative to the limit; an unstable closed loop gives 1 + its spectral radius.
std::vector<double> MarginShortfalls(const std::vector<Margins>& margins,
                                     const MarginLimits& limits, double control_rate_hz);

// The margins of one configuration at the three key conditions of the nominal flight.
struct MarginReport {
  LoopTiming timing;
  std::vector<FlightCondition> conditions;  // rail_exit, max_q, burnout
  std::vector<Margins> margins;             // one per condition
  bool meets(const MarginLimits& limits) const;
};
MarginReport MarginsAtKeyConditions(const Airframe& airframe, const Scenario& scenario,
                                    const fw::Config& config, double step_s);
// Conditions every `stride` ticks of the nominal flight, with the loop model of `report`:
// margins all along the powered ascent.
std::vector<Margins> MarginsAlong(const fw::Config& config, const LoopTiming& timing,
                                  const std::vector<FlightCondition>& along);

// One line per condition ("rail_exit  t 0.25 s  V 14.6 m/s: GM +12.3/-20.1 dB, PM 45.2 deg, DM
// 38.0 ms (3.8 ticks), crossover 2.41 Hz"), for terminals and the header's comments.
std::vector<std::string> MarginLines(const MarginReport& report);

}  // namespace tvc::tuner
