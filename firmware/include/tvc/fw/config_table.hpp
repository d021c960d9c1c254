// The one table of the figures the generated header (tvc_gains.h) carries into the flight
// software's Config: each entry names the Config member, the header constant, how the header's
// unit converts to the member's, the valid range and what the figure is. Every reader and writer
// expands it: fw::DefaultConfig (the firmware's compile-time reading of the header), the tuner's
// header writer (MakeGainsHeader), its reader and checks (ConfigFromHeader) and the tuner's
// decision variables (the tuned list). A figure added here is read, written and checked everywhere.
//
// X(member, header_name, label, unit, scale, lo, hi, what, optional, fallback, tuning)
//   member       fw::Config member (float)
//   header_name  the header constant, kName_unit
//   label        short name in printed figures
//   unit         the header's unit, printed after the figure
//   scale        Config value = header value * scale (1 unless the header's unit differs)
//   lo, hi       the valid range in the header's unit: Closed(v), Open(v), or v times another
//                figure (ClosedTimes / OpenTimes, e.g. the cutoff below half the control rate)
//   what         the unit and meaning, quoted in every message about the figure
//   optional     false: the header must carry it; true: it may be left out, the flight software
//                then flies `fallback` (and the writer leaves out a figure equal to it)
//   tuning       the tuned list's member of TuningBounds ([tuning] table): the search bounds;
//                the other lists write `none`
//
// Portable: plain constexpr data, no host code (the firmware build includes it).
#pragma once

#include "tvc/fw/units.hpp"

namespace tvc::fw {

// One end of a figure's valid range: `value`, or `value` times the figure named `times`.
struct FigureBound {
  double value;
  bool open;          // the end itself is outside the range
  const char* times;  // nullptr: an absolute bound
};
constexpr FigureBound Closed(double v) { return {v, false, nullptr}; }
constexpr FigureBound Open(double v) { return {v, true, nullptr}; }
constexpr FigureBound ClosedTimes(double v, const char* figure) { return {v, false, figure}; }
constexpr FigureBound OpenTimes(double v, const char* figure) { return {v, true, figure}; }

}  // namespace tvc::fw

// The tuned figures: the tuner's decision variables (searched in log space within the
// [tuning] bounds), in the header's order.
#define TVC_FW_TUNED_FIGURES(X)                                                                  \
  X(kp_per_s2, kKp_per_s2, "Kp", "/s^2", 1.0, Closed(0.0), Closed(1e6), "1/s^2", false, 0.0, kp) \
  X(ki_per_s3, kKi_per_s3, "Ki", "/s^3", 1.0, Closed(0.0), Closed(1e6), "1/s^3", false, 0.0, ki) \
  X(kd_per_s, kKd_per_s, "Kd", "/s", 1.0, Closed(0.0), Closed(1e4), "1/s", false, 0.0, kd)       \
  X(cutoff_hz, kCutoff_hz, "cutoff", "Hz", 1.0, Open(0.0), OpenTimes(0.5, "kControlRate_hz"),    \
    "Hz, below the Nyquist frequency, half the control rate", false, 0.0, cutoff_hz)             \
  /* The integral alone may ask for the angular acceleration full gimbal gives at the motor's    \
     sustain thrust (about 40 N * 0.4 m * sin 5 deg / 0.39 kg m^2 = 3.6 rad/s^2), doubled:       \
     enough to cancel a few degrees of thrust misalignment, not enough to hold a wound-up        \
     saturation. Tuned only when [tuning] integral_limit gives bounds. */                        \
  X(integral_limit_radps2, kIntegralLimit_radps2, "integral limit", "rad/s^2", 1.0, Open(0.0),   \
    Closed(1e4), "rad/s^2, the most angular acceleration the integral may ask for", true, 8.0,   \
    integral_limit)

// The loop: written after the tuned figures (the biquad designed for both follows it).
#define TVC_FW_LOOP_FIGURES(X)                                                         \
  X(control_rate_hz, kControlRate_hz, "rate", "Hz", 1.0, Closed(10.0), Closed(1000.0), \
    "the flight computer's loop rate in Hz", false, 0.0, none)

// The estimator's vehicle figures and the flight's fixed figures, from the airframe.
#define TVC_FW_VEHICLE_FIGURES(X)                                                                  \
  X(rocket_mass_kg, kRocketMass_kg, "mass", "kg", 1.0, Open(0.0), Closed(1e4), "kg", false, 0.0,   \
    none)                                                                                          \
  X(rocket_cg_m, kRocketCg_m, "CG", "m", 1.0, Open(0.0), Closed(100.0), "m from the nose tip",     \
    false, 0.0, none)                                                                              \
  X(rocket_inertia_transverse_kgm2, kRocketInertiaTransverse_kgm2, "I'", "kg m^2", 1.0, Open(0.0), \
    Closed(1e6), "kg m^2", false, 0.0, none)                                                       \
  X(casing_mass_kg, kCasingMass_kg, "casing", "kg", 1.0, Closed(0.0), Closed(1e3), "kg", false,    \
    0.0, none)                                                                                     \
  X(propellant_mass_kg, kPropellantMass_kg, "propellant", "kg", 1.0, Closed(0.0), Closed(1e3),     \
    "kg", false, 0.0, none)                                                                        \
  X(motor_cg_m, kMotorCg_m, "motor CG", "m", 1.0, Open(0.0), Closed(100.0), "m from the nose tip", \
    false, 0.0, none)                                                                              \
  X(motor_length_m, kMotorLength_m, "motor length", "m", 1.0, Open(0.0), Closed(10.0), "m", false, \
    0.0, none)                                                                                     \
  X(casing_radius_m, kCasingRadius_m, "casing radius", "m", 1.0, Open(0.0), Closed(1.0), "m",      \
    false, 0.0, none)                                                                              \
  X(propellant_radius_m, kPropellantRadius_m, "propellant radius", "m", 1.0, Open(0.0),            \
    ClosedTimes(1.0, "kCasingRadius_m"), "m, at most the casing radius", false, 0.0, none)         \
  X(pivot_m, kPivot_m, "pivot", "m", 1.0, OpenTimes(1.0, "kRocketCg_m"), Closed(100.0),            \
    "m from the nose tip, aft of the rocket's centre of mass kRocketCg_m, or the gimbal steers "   \
    "the wrong way",                                                                               \
    false, 0.0, none)                                                                              \
  X(cd, kCd, "C_d", "", 1.0, Open(0.0), Closed(10.0), "a drag coefficient", false, 0.0, none)      \
  X(reference_area_m2, kReferenceArea_m2, "area", "m^2", 1.0, Open(0.0), Closed(10.0), "m^2",      \
    false, 0.0, none)                                                                              \
  X(exhaust_velocity_mps, kExhaustVelocity_mps, "v_e", "m/s", 1.0, Open(0.0), Closed(1e4), "m/s",  \
    false, 0.0, none)                                                                              \
  X(max_gimbal_rad, kMaxGimbal_deg, "gimbal limit", "deg", ::tvc::units::kDegToRad, Open(0.0),     \
    Closed(30.0), "deg, as an airframe's", false, 0.0, none)                                       \
  X(servo_update_hz, kServoUpdate_hz, "servo rate", "Hz", 1.0, Open(0.0), Closed(1000.0),          \
    "Hz, the servo PWM frame rate (gimbal.update_hz)", false, 0.0, none)                           \
  X(site_elevation_m, kSiteElevation_m, "elevation", "m", 1.0, Closed(-500.0), Closed(9000.0),     \
    "m, dry land on Earth", false, 0.0, none)                                                      \
  X(main_altitude_m, kMainAltitude_m, "main", "m", 1.0, Closed(0.0), Closed(1e4),                  \
    "m above the pad", false, 0.0, none)                                                           \
  /* The roll lead (gimbal.roll_lead_s): the sensor age and the servo's lag the flight software   \
     turns each command against the measured roll for, with its own half tick and filter delay   \
     (docs/DESIGN.md, "Roll"); 0, the fallback: no turn. */                                       \
  X(roll_lead_s, kRollLead_s, "roll lead", "s", 1.0, Closed(0.0), Closed(0.5),                     \
    "s, the sensor age plus the servo's lag", true, 0.0, none)

// Every numeric figure, in the header's order less the biquad.
#define TVC_FW_HEADER_FIGURES(X) \
  TVC_FW_TUNED_FIGURES(X)        \
  TVC_FW_LOOP_FIGURES(X)         \
  TVC_FW_VEHICLE_FIGURES(X)

// The curves: X(time_member, value_member, count_member, capacity, time_name, value_name), two
// arrays of equal length each. The firmware build needs both; a header the tuner reads may leave
// either out (no thrust curve known: count 0; no drag curve: constant C_d). Their checks
// (lengths, ordering, the thrust curve from rest) are the reader's.
#define TVC_FW_HEADER_CURVES(X)                                                               \
  X(thrust_curve_time_s, thrust_curve_n, thrust_curve_count, kMaxThrustCurvePoints,           \
    kThrustCurveTime_s, kThrustCurve_n)                                                       \
  X(drag_curve_mach, drag_curve_ratio, drag_curve_count, kMaxDragCurvePoints, kDragCurveMach, \
    kDragCurveRatio)
