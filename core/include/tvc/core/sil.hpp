// Software in the loop: one flight of the simulated rocket with the unmodified flight software.
//
// FlySil owns a flight: it builds the vehicle for the flight's disturbance draw, then steps the
// world in lockstep with the flight computer. Each 100 Hz control tick k, due at t_k:
//   1. the tick starts a uniform [0, loop_jitter_s] late (Disturbances::loop_jitter_s, drawn per
//      tick from loop_key), at t_k + d_k; the IMU and barometer models are read then (with their
//      noise, latency, jitter, vibration and fusion; the physics is known at t_k) and the flight
//      computer's clock says t_k + d_k;
//   2. the flight computer (tvc::fw::FlightComputer) runs one Update and returns gimbal commands
//      and pyro outputs;
//   3. the command reaches the gimbal actuator at t_k + d_k (it latches it at its next servo
//      frame); the pyro outputs deploy the simulated parachutes;
//   4. the physics advances to the next tick in fixed RK4 steps, the actuator, wind and turbulence
//      stepping with it; each physics step holds the nozzle at the actuator's mean angle over it.
// Everything random comes from the Disturbances (seed, flight index), so a flight can be replayed
// alone and gives the same numbers on any thread.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/params.hpp"
#include "tvc/core/rocket_sim.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/fw/hal.hpp"

namespace tvc {

// A state change or a pyro firing of the flight computer, at the true altitude AGL.
struct FlightEvent {
  const char* name = "";  // state name ("ASCENT", ...) or "PYRO_DROGUE" / "PYRO_MAIN"
  double t_s = 0.0;
  double altitude_m = 0.0;
};

// One sample of the simulated world, for the truth CSV (one per control tick).
struct TruthRow {
  double t_s;
  std::array<double, 3> p_W, v_W;
  std::array<double, 4> q_WB;  // w, x, y, z
  std::array<double, 3> w_B;
  double mass_kg, thrust_n, alpha_deg, mach, tilt_deg;
  double gimbal_cmd_x_rad, gimbal_cmd_y_rad, gimbal_x_rad, gimbal_y_rad;
  std::array<double, 3> wind_W;
  int state;  // the flight computer's state (tvc::fw::FlightState as int)
};

// Stability-margin hooks (tvc-tune margins and robustness, tests/tuner/test_margins.cpp): the
// airframe sees the nozzle angle of extra_delay_s ago (rounded to whole physics steps: a pure
// delay added to the loop), and the flight computer's gimbal commands reach the actuator
// multiplied by command_gain (a loop-gain change). 0 and 1: the flight as flown.
struct SilMarginHooks {
  double extra_delay_s = 0.0;
  double command_gain = 1.0;
};

// Test hooks (and the fc_reset fault's and `tvc-tune sim --reset-trials`' reset).
struct SilTestHooks {
  // Start in free flight (off the rail) at this speed along the body axis, tilted from vertical
  // by this angle toward this azimuth, with the motor already burning this long.
  struct FreeStart {
    double speed_mps = 30.0;
    double tilt_rad = 0.0;
    double tilt_azimuth_rad = 0.0;
    double roll_rad = 0.0;
    double motor_time_s = 0.5;
  };
  std::optional<FreeStart> free_start;
  // Reset the flight computer at this control tick (counted from its first tick on the pad; -1:
  // never). It is down for reset_down_s (no Update: the servos hold their last command, the pyro
  // gates are off), then built again from the same Config and resumes from the flight it saved
  // (an in-memory FlightStore standing in for the Teensy's SNVS registers). The flight log goes
  // on in the same text after a '#' line; the event list gets a "RESET".
  long reset_at_tick = -1;
  double reset_down_s = 0.4;
};

struct SilOptions {
  double step_s = RocketSim::kDefaultStep;  // physics step; divides the 10 ms control tick
  // The flight computer runs this long on the pad before the igniter fires, to calibrate (times
  // in the metrics and the truth are from the igniter command, the log's are the flight
  // computer's clock). 0: long enough for the configured calibration (PadTime below).
  double pad_time_s = 0.0;
  StopAt stop = StopAt::kLanding;
  double max_time_s = 400.0;
  // After touchdown the flight computer runs on for at most this long (it detects the landing).
  double landed_time_s = 10.0;
  // With stop = kApogee the flight goes on this long past the true apogee, so that the drogue
  // decision is seen and judged.
  double apogee_grace_s = 2.0;
  // With stop = kApogee, end the flight as soon as its outcome is settled: the true apogee has
  // passed and the drogue has fired (from then on nothing the metrics judge can change: the pyro
  // window is decided, the powered-ascent and apogee figures are in). The Monte Carlo sets it;
  // flight_time_s and the event list then end there instead of at apogee + apogee_grace_s.
  bool end_once_judged = false;
  bool record_truth = false;  // fill FlightRecord::truth at every control tick
  bool record_log = false;    // fill FlightRecord::log with the firmware's flight log
  // Loss of control: tilt beyond this during the powered ascent counts the flight as failed.
  double loss_of_control_tilt_deg = 30.0;
  // Drogue pyro judged: fired no earlier than this before the true apogee, and no later than
  // this after it.
  double drogue_early_s = 1.5;
  double drogue_late_s = 2.0;
  // Processor in the loop: when set, each control tick's inputs go to this flight software (the
  // cross-built image on an emulated core, tuner/src/campaign/pil.cpp) instead of the built-in
  // FlightComputer, and its outputs drive the gimbal and the pyros.
  std::function<fw::Outputs(const fw::Inputs&)> flight_software;
  SilMarginHooks margin;  // 0 and 1: the flight as flown
  SilTestHooks test;      // none: a flight from the pad, no reset but the fc_reset fault's
};

// How a deployment went, judged against the truth (SilOptions' windows): on time, before its
// window (a drogue more than drogue_early_s before the true apogee or while still climbing, a
// main before the drogue), after it (a drogue more than drogue_late_s after apogee, or none by
// the end of a flight stopped at apogee; a main below half its altitude), or never before
// touchdown. kNotJudged: the flight ended before it could be judged.
enum class Deployment : int { kNotJudged, kOnTime, kEarly, kLate, kMissed };
const char* DeploymentName(Deployment d);

// What a flight did. Tilt figures are over the powered ascent: from rail exit to burnout.
struct FlightMetrics {
  double apogee_m = 0.0;  // above the pad
  double t_apogee_s = 0.0;
  double max_speed_mps = 0.0;
  double burnout_speed_mps = 0.0;
  double rail_exit_speed_mps = 0.0;
  double max_mach = 0.0;
  double max_roll_rate_radps = 0.0;  // |w_z| over the flight, at the control ticks
  double max_dynamic_pressure_pa = 0.0;
  double static_margin_liftoff_cal = 0.0;
  double static_margin_burnout_cal = 0.0;
  double tilt_rms_deg = 0.0;
  double tilt_max_deg = 0.0;
  double gimbal_saturated_fraction = 0.0;  // of the powered ascent's control ticks
  double gimbal_saturated_time_s = 0.0;
  double gimbal_rate_rms_dps = 0.0;  // control effort: RMS rate of the commanded gimbal angles
  double drift_at_apogee_m = 0.0;    // horizontal distance from the pad at apogee
  double landing_speed_mps = 0.0;
  // Touchdown point from the pad (launch frame: x East, y North), when landed; NaN otherwise.
  double landing_x_m = std::numeric_limits<double>::quiet_NaN();
  double landing_y_m = std::numeric_limits<double>::quiet_NaN();
  double flight_time_s = 0.0;
  bool finite = true;            // every state stayed finite
  bool loss_of_control = false;  // tilt beyond the limit in the powered ascent
  bool pyro_fault = false;       // drogue early or missed, main early, or a pyro on the pad
  bool pyro_on_pad = false;
  Deployment drogue = Deployment::kNotJudged;
  Deployment main = Deployment::kNotJudged;
  uint32_t faults = 0;  // the injected fault kinds (bit k: FaultKind k), see faults.hpp
  bool landed = false;
  bool no_liftoff = false;  // never left the rail (thrust below the weight, or no ignition)
  int event_count = 0;
  std::array<FlightEvent, 16> events{};

  bool failed() const { return !finite || loss_of_control || pyro_fault || no_liftoff; }
};

struct FlightRecord {
  FlightMetrics metrics;
  std::vector<TruthRow> truth;  // when SilOptions::record_truth
  std::string log;              // when SilOptions::record_log
};

// The pad time a flight uses: options.pad_time_s if set, else the time the flight computer needs
// for its pad calibration (pad_average_count barometer readings at the scenario's rate,
// gyro_bias_samples IMU samples at the control rate) plus half a second, in whole control ticks.
double PadTime(const fw::Config& config, const Disturbances& disturbances,
               const SilOptions& options);

// Flies one flight. `airframe` is the nominal rocket; `disturbances` this flight's draw (from
// SampleDisturbances); `config` the flight software's configuration (gains and vehicle figures).
FlightRecord FlySil(const Airframe& airframe, const fw::Config& config,
                    const Disturbances& disturbances, const SilOptions& options);

}  // namespace tvc
