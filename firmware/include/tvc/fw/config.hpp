// Every number the flight software uses: gains, filter cutoffs, vehicle figures, state-machine
// thresholds, delays and rates, as named members. DefaultConfig() fills the tuned values and the
// vehicle figures from the generated header (firmware/generated/tvc_gains.h; docs/DESIGN.md,
// "Contracts between firmware, core and tuner") and the flight-logic thresholds from the design
// document with the fixes of docs/DESIGN.md ("The state machine"). The SIL and the tuner build a
// Config at run time, so the app reads only the Config it is given.
//
// Units: SI unless the name carries a suffix (_hz, _s counts as SI). Stations (*_m positions) are
// measured from the nose tip, positive aft.
#pragma once

#include <cstdint>

#include "tvc/fw/units.hpp"

namespace tvc::fw {

// Capacity of the nominal thrust curve in the Config (the header carries at most this many).
inline constexpr int kMaxThrustCurvePoints = 32;
inline constexpr int kMaxDragCurvePoints = 16;
inline constexpr int kProvenanceCapacity = 256;
// The generated header's hash: 16 hex digits and the terminating NUL.
inline constexpr int kHeaderHashCapacity = 17;

struct Config {
  // Loop.
  float control_rate_hz = 100.0f;  // FlightComputer::Update is called at this rate
  bool control_enabled = true;     // false: gimbal held centred (the passive reference)
  bool use_gyro_attitude = true;   // after launch, q_WB from the gyro (docs/DESIGN.md eq. 3.11)

  // Attitude controller (eq. 3.8-3.12 as docs/DESIGN.md reads them):
  // alpha = -(Kp e + Ki int e + Kd w).
  float kp_per_s2 = 0.0f;
  float ki_per_s3 = 0.0f;
  float kd_per_s = 0.0f;
  float cutoff_hz = 0.0f;  // Butterworth cutoff on the controller's inputs (rates, tilt error)
  float integral_limit_radps2 = 0.0f;  // the most angular acceleration the integral may ask for
  float max_gimbal_rad = 0.0f;         // per axis
  // Servo PWM frame rate (the header's kServoUpdate_hz, from the airframe's gimbal.update_hz):
  // the Teensy glue drives the servo pins at it; the simulator's gimbal latches at it.
  float servo_update_hz = 0.0f;
  // Roll lead (the header's kRollLead_s, from the airframe's gimbal.roll_lead_s): the sensor age
  // plus the servo's lag. Above 0, each gimbal command is turned about body z by minus the
  // measured roll rate times this lead, half a control tick and the filter's delay, so it lands
  // where the error was when the rocket has rolled on (docs/DESIGN.md, "Roll"); 0: no turn.
  float roll_lead_s = 0.0f;
  float thrust_floor_n = 0.0f;      // K = I'/(T l) uses max(T, this): bounded as T falls
  float moment_arm_floor_m = 0.0f;  // and max(l, this)

  // Vehicle figures for the ascent estimator (eq. 3.1-3.8, docs/DESIGN.md).
  float rocket_mass_kg = 0.0f;  // without motor
  float rocket_cg_m = 0.0f;
  float rocket_inertia_transverse_kgm2 = 0.0f;  // about the rocket's own centre of mass
  float casing_mass_kg = 0.0f;                  // dry motor, a thin tube
  float propellant_mass_kg = 0.0f;              // a solid cylinder, burnt uniformly
  float motor_cg_m = 0.0f;                      // station of the motor's centre of mass
  float motor_length_m = 0.0f;
  float casing_radius_m = 0.0f;
  float propellant_radius_m = 0.0f;
  float pivot_m = 0.0f;  // gimbal pivot station
  float cd = 0.0f;
  // C_d against Mach as multipliers of cd: (Mach, ratio) points, Mach increasing, piecewise
  // linear, held beyond the ends (the airframe's aero.cd_mach over its first C_d); a count
  // under 2: C_d is constant.
  float drag_curve_mach[kMaxDragCurvePoints] = {};
  float drag_curve_ratio[kMaxDragCurvePoints] = {};
  uint32_t drag_curve_count = 0;
  float reference_area_m2 = 0.0f;
  float exhaust_velocity_mps = 0.0f;
  float site_elevation_m = 0.0f;  // air density before the barometer reports
  float gravity_mps2 = units::kG0F;
  // The motor's nominal thrust curve, time from ignition, piecewise linear, starting at (0, 0)
  // and ending at the nominal burn time; thrust_curve_count = 0: no curve known.
  float thrust_curve_time_s[kMaxThrustCurvePoints] = {};
  float thrust_curve_n[kMaxThrustCurvePoints] = {};
  uint32_t thrust_curve_count = 0;
  // An axial accelerometer reading in [accel_clip_mps2, accel_clip_max_mps2] counts as clipped
  // (the BNO055's 4 g range less and plus a margin for noise, bias and quantisation): the
  // estimator then takes the thrust from the nominal curve instead of the reading. A reading
  // above the band can only come from a wider-range sensor, and is used as it is.
  float accel_clip_mps2 = 0.0f;
  float accel_clip_max_mps2 = 0.0f;

  // Barometer processing: median of the last readings (spike rejection), then a Butterworth.
  float altitude_cutoff_hz = 0.0f;
  float baro_timeout_s = 0.0f;     // no fresh reading for this long: altitude invalid
  uint32_t pad_average_count = 0;  // pad altitude: mean of this many readings, then a
                                   // moving average over as many
  uint32_t gyro_bias_samples = 0;  // gyro bias: mean of this many pad IMU samples, then a moving
                                   // average over as many
  // State machine (the design document's section 3.2 with its fixes: docs/DESIGN.md, "The state
  // machine").
  float launch_accel_mps2 = 0.0f;     // |linear acceleration| above this ...
  float launch_hold_s = 0.0f;         // ... for this long: launch
  float burnout_thrust_n = 0.0f;      // estimated thrust below this (5 lbf) ...
  float burnout_hold_s = 0.0f;        // ... for this long: burnout
  float max_burn_s = 0.0f;            // burnout at the latest this long after launch
  float burnout_min_fraction = 0.0f;  // no low-thrust burnout before this fraction of the
                                      // nominal burn time (a dip is not the tail-off) ...
  float cato_thrust_n = 0.0f;         // ... unless the thrust is below this (the motor has
  float cato_hold_s = 0.0f;           // failed) for this long
  // Apogee from the vertical filter's speed (vertical_filter.hpp): below 0 held apogee_hold_s,
  // once the estimated top is launch_confirm_agl_m up; still under power (ASCENT), below
  // -descent_under_power_mps held as long (a rocket that arcs over before burnout); or
  // apogee_backup_s after launch.
  float apogee_hold_s = 0.0f;
  float descent_under_power_mps = 0.0f;
  float apogee_backup_s = 0.0f;
  // Vertical filter. Process noise (the vertical acceleration's error, white over a tick) with
  // the IMU trusted, after burnout without it (ballistic model: gravity and the estimated drag),
  // while the motor may burn without it, and under a parachute (|f| - g from the IMU, or 0).
  float vertical_accel_sigma_mps2 = 0.0f;
  float vertical_coast_sigma_mps2 = 0.0f;
  float vertical_burn_sigma_mps2 = 0.0f;
  float vertical_descent_sigma_mps2 = 0.0f;
  float baro_sigma_floor_m = 0.0f;  // the barometer's noise as measured on the pad, at least this
  float baro_gate_sigma = 0.0f;     // readings further than this many sigmas: rejected
  // Barometer health in flight: this many consecutive rejected readings (IMU trusted: the
  // barometer is out until a reading passes the gate again; IMU lost: the filter restarts on the
  // barometer), or this many identical readings (stuck: a real sensor's noise never repeats).
  uint32_t baro_reject_count = 0;
  uint32_t baro_stuck_count = 0;
  // IMU health: a sample is unusable when flagged invalid, not finite, its quaternion not a unit
  // one (the chip out of fusion mode, e.g. after a reset), a gyro axis at gyro_range_radps or a
  // transverse accelerometer axis at the clip (a sensor stuck at full scale), or this many
  // identical samples in a row in flight (frozen). Unusable for imu_loss_s in powered or coasting
  // flight: the IMU is lost for the flight (gimbal centred, barometer-only vertical filter).
  uint32_t imu_freeze_count = 0;
  float gyro_range_radps = 0.0f;
  float imu_loss_s = 0.0f;
  // A launch the barometer does not confirm (a knock on the pad): if the filtered altitude has
  // not reached launch_confirm_agl_m launch_confirm_s after launch while the barometer works,
  // the flight computer goes back to INITIAL; apogee detection waits for that altitude too.
  float launch_confirm_agl_m = 0.0f;
  float launch_confirm_s = 0.0f;
  float main_altitude_m = 0.0f;    // main at this height above the pad (the vertical filter's
                                   // height less two of its sigmas: high rather than late) ...
  float main_delay_s = 0.0f;       // ... or this long after the drogue if apogee was lower
  float ground_altitude_m = 0.0f;  // ground below this height (2 ft) ...
  float ground_hold_s = 0.0f;      // ... held this long
  float still_accel_mps2 = 0.0f;   // or still: ||f| - g| below this,
  float still_rate_radps = 0.0f;   // |w| below this,
  float still_altitude_m = 0.0f;   // altitude within this band,
  float still_hold_s = 0.0f;       // for this long
  float pyro_on_s = 0.0f;          // each pyro channel fires once, for this long

  // Which gains these are: "tool=...; revision=...; airframe=<hash>; scenario=<hash>;
  // objective=..." from the header's provenance strings (NUL-terminated, cut to fit). Printed at
  // boot and written at the top of each flight log.
  char provenance[kProvenanceCapacity] = {};
  // The hash of the header these figures came from (docs/FORMATS.md, "The header's hash"): the
  // build's TVC_GAINS_HASH for DefaultConfig, the file's for the tuner's reading of a header;
  // empty when unknown. Printed beside the provenance as "; header=<hash>".
  char header_hash[kHeaderHashCapacity] = {};
};

// Copies text into config.provenance, cut to its capacity.
void SetProvenance(Config& config, const char* text);
// Copies text into config.header_hash, cut to its capacity.
void SetHeaderHash(Config& config, const char* text);

// The tag the build embeds in the image, "TVCHDR:" and the hash of the tvc_gains.h it compiled
// (firmware/src/gains_tag.cpp, TVC_GAINS_HASH); tvc-tune preflight finds it in a .hex.
extern const char kGainsHeaderTag[];
inline constexpr int kGainsHeaderTagPrefix = 7;  // strlen("TVCHDR:")

// The defaults: tuned values and vehicle figures from tvc_gains.h, thresholds as documented in
// firmware/README.md.
Config DefaultConfig();

}  // namespace tvc::fw
