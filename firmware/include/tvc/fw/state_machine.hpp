// The flight's six states (the design document's section 3.2) and their triggers, with the fixes of
// docs/DESIGN.md ("The state machine"). States only move forward, but for a false launch; each pyro
// channel fires once, for a set time.
//
//   INITIAL -> ASCENT   |linear acceleration| > launch_accel held launch_hold_s
//   ASCENT  -> CRUISE   estimated thrust < burnout_thrust (5 lbf) held burnout_hold_s, not
//                       before burnout_min_fraction of the nominal burn time after ignition;
//                       or thrust < cato_thrust held cato_hold_s (a failed motor), at any
//                       time; or max_burn_s after launch; with the IMU lost (no thrust
//                       estimate), at the end of the nominal burn.
//   CRUISE  -> DROGUE   apogee: the vertical filter's speed below 0 held apogee_hold_s, once its
//                       highest height is launch_confirm_agl_m up; or apogee_backup_s after
//                       launch. Fires the drogue.
//   ASCENT  -> DROGUE   the same with the speed below -descent_under_power_mps: the rocket
//                       arcs over before burnout (a badly trimmed one) and falls under power.
//   ASCENT, CRUISE -> INITIAL  a false launch (a knock on the pad): launch_confirm_s after launch
//                       the barometer works and the filtered altitude never reached
//                       launch_confirm_agl_m. Without a working barometer the flight goes on.
//   DROGUE  -> MAIN     the vertical filter's height less two sigmas below main_altitude (AGL):
//                       with the barometer lost it dead-reckons, and the margin errs high; if
//                       the highest height was already below it, main_delay_s after the drogue.
//                       Without a vertical filter, the filtered barometric altitude. Fires the
//                       main.
//   MAIN    -> GROUND   filtered altitude below ground_altitude held ground_hold_s, or still
//                       (specific force ~ g, no rotation, altitude steady) held still_hold_s.
// Launch time is the start of the held run-up, so "time since launch" includes the hold.
// Comparisons are written so that a NaN input never satisfies a trigger.
#pragma once

#include <cstdint>

#include "tvc/fw/config.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/fw/persist.hpp"

namespace tvc::fw {

struct StateMachineInputs {
  uint32_t time_us = 0;
  bool imu_valid = false;
  float lin_accel_mps2 = 0.0f;  // |linear acceleration|
  float accel_mps2 = 0.0f;      // |specific force|
  float rate_radps = 0.0f;      // |body rate|
  float thrust_n = 0.0f;        // the estimator's
  bool altitude_valid = false;
  float altitude_agl_m = 0.0f;  // filtered, above the pad
  bool imu_trusted = true;      // false: the IMU was lost in flight (thrust_n meaningless)
  // The vertical filter (barometer and accelerometer): valid while either source feeds it.
  bool vertical_valid = false;
  float vertical_agl_m = 0.0f;
  float vertical_sigma_m = 0.0f;
  float vertical_speed_mps = 0.0f;
};

class StateMachine {
 public:
  explicit StateMachine(const Config& config);

  FlightState Update(const StateMachineInputs& in);

  // The flight in its saved form at now_us (persist.hpp; the pad altitude and arming are the
  // FlightComputer's), and the resumption of a saved flight after a reset, at now_us: the state,
  // the fired channels (a channel fired before the reset never fires again; a drogue pulse cut
  // by the reset runs to its end), launch, burnout and drogue times from the saved offsets. The
  // peaks and the descent hold start again from the next readings (the FlightComputer restarts
  // its vertical filter on the barometer); no decision until then (or for a second).
  void Save(PersistedFlight* p, uint32_t now_us) const;
  void Resume(const PersistedFlight& p, uint32_t now_us);

  FlightState state() const { return state_; }
  // INITIAL and the launch condition is holding (the run-up the estimator should integrate).
  bool launch_pending() const { return state_ == FlightState::kInitial && launch_.active; }
  bool pyro_drogue() const { return pyro_drogue_; }
  bool pyro_main() const { return pyro_main_; }
  float peak_altitude_agl_m() const { return peak_agl_m_; }
  float vertical_peak_m() const { return vertical_peak_m_; }
  uint32_t launch_time_us() const { return launch_us_; }
  // Seconds since the launch (the start of the run-up, also while it is pending); -1 before.
  float TimeSinceLaunch(uint32_t now_us) const;

 private:
  struct HoldTimer {
    bool active = false;
    uint32_t since_us = 0;
    bool Update(bool condition, uint32_t now_us, float hold_s);
  };

  void Enter(FlightState next, uint32_t now_us);
  void TrackPeaks(const StateMachineInputs& in);
  bool FalseLaunch(const StateMachineInputs& in, float since_launch_s) const;
  // The vertical filter's speed below `threshold` held apogee_hold_s, the rocket confirmed up.
  bool Descending(const StateMachineInputs& in, float threshold);

  Config config_;
  FlightState state_ = FlightState::kInitial;
  HoldTimer launch_, burnout_, cato_, ground_low_, still_, descending_;
  float min_burnout_s_ = 0.0f;      // after launch: burnout_min_fraction of the nominal burn
  float nominal_burnout_s_ = 0.0f;  // after launch: the nominal burn's end
  float still_altitude_ref_m_ = 0.0f;
  uint32_t launch_us_ = 0, burnout_us_ = 0, drogue_us_ = 0, main_us_ = 0;
  bool drogue_fired_ = false, main_fired_ = false;
  bool pyro_drogue_ = false, pyro_main_ = false;
  float peak_agl_m_ = 0.0f;       // of the filtered barometric altitude
  float vertical_peak_m_ = 0.0f;  // of the vertical filter's height
  bool vertical_seen_ = false;
  // After a resume: no decision until the altitude or the vertical estimate is known again (or
  // a second has passed).
  bool resume_hold_ = false;
  uint32_t resumed_us_ = 0;
};

}  // namespace tvc::fw
