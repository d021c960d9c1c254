// Plain parameter structs for an airframe, its motor and a disturbance scenario.
//
// These are what the airframe and scenario TOML files (data/airframes, data/scenarios) hold, one
// struct per TOML table, one member per key, with the key's name. The core never reads files: the
// tuner's loaders fill these structs and validate them; the core builds its models from them.
//
// Defaults: a member's initialiser is what a file that omits its key gets (the tuner's key schema,
// tuner/include/tvc/tuner/formats/config_schema.hpp, reads it from here and prints it in the key
// reference of docs/FORMATS.md). A default-constructed Scenario is therefore calm: every
// disturbance off, every sensor imperfection off. Members of keys a file must give (the airframe's
// geometry, masses, gimbal limits, recovery) hold the default airframe's figures
// (data/airframes/default.toml) so a program can build an Airframe without a file; a test checks
// that they match the file.
//
// Conventions (docs/DESIGN.md, "Units" and "Frames"): SI units unless the name carries a suffix
// (_deg, _dps, _hz); axial stations (*_m positions) are measured from the nose tip, positive aft.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tvc/core/fault_params.hpp"
#include "tvc/core/tuning_limits.hpp"

namespace tvc {

class AtmosphereProfile;  // atmosphere_profile.hpp

// A motor file's figures (RASP .eng header, or RockSim .rse attributes) and its thrust curve,
// which starts at (0, 0).
struct MotorData {
  std::string designation;
  double diameter_m = 0.0;
  double length_m = 0.0;
  std::string delays;
  double propellant_kg = 0.0;
  double loaded_kg = 0.0;
  std::string maker;
  std::vector<double> time_s;    // strictly increasing, time_s[0] == 0
  std::vector<double> thrust_n;  // all >= 0; thrust_n[0] == 0 but for a thrust-curve CSV that
                                 // starts at t = 0 with thrust (RocketPy's files do)
  // Centre of mass of the loaded motor, forward of the nozzle exit, when the file gives it
  // (.rse: its cg at t = 0); the airframe's motor.cg_from_nozzle_m defaults to it, else to
  // length_m / 2.
  std::optional<double> cg_from_nozzle_m;
  // .rse only: the motor's mass and centre of mass (forward of the nozzle exit) at each thrust
  // point, as the file tabulates them (empty for .eng).
  std::vector<double> mass_kg;
  std::vector<double> cg_m;
  std::string source;  // where it came from (file path[:designation]), for messages and provenance
};

struct BodyParams {
  double diameter_m = 0.0762;
  double length_m = 1.45;
};

// The rocket without its motor.
struct MassParams {
  double mass_kg = 1.9;
  double cg_m = 0.85;
  double inertia_transverse_kgm2 = 0.30;  // about the rocket's own centre of mass
  double inertia_axial_kgm2 = 0.0030;
};

// Nose profiles r(x) for x from the tip, t = x / L, R the base radius (barrowman.hpp gives each):
// ogive (tangent), conical, parabolic (paraboloid, r = R sqrt(t)), von_karman (Haack C = 0), and
// OpenRocket's parameterised families ellipsoid, power (r = R t^n), parabolic_series
// (r = R (2t - K t^2) / (2 - K)) and haack (C).
enum class NoseShape {
  kOgive,
  kConical,
  kParabolic,
  kVonKarman,
  kEllipsoid,
  kPower,
  kParabolicSeries,
  kHaack
};

struct NoseParams {
  NoseShape shape = NoseShape::kOgive;
  double length_m = 0.25;
  // n of power (default 0.5), K of parabolic_series (default 1), C of haack (default 0); unused
  // by the other shapes.
  double shape_parameter = 0.0;
};

// A change of the body diameter (a conical frustum): from the diameter the profile has at
// position_m to aft_diameter_m, over length_m. A boat tail is a transition that ends at the aft end
// with a smaller diameter; a shoulder is one that grows.
struct TransitionParams {
  double position_m = 0.0;  // station of its fore end
  double length_m = 0.0;
  double aft_diameter_m = 0.0;
};

enum class FinShape { kTrapezoidal, kElliptical, kFreeform };
enum class FinCrossSection { kSquare, kRounded, kAirfoil };

// One fin set; count == 0 means no fins. Trapezoidal: root/tip chord, span, sweep. Elliptical: root
// chord and span (half-ellipse, mid-chord line straight). Freeform: points (x aft of the root
// leading edge, y outward from the body), from (0, 0) round to the trailing edge on the root.
struct FinParams {
  int count = 4;
  FinShape shape = FinShape::kTrapezoidal;
  double root_chord_m = 0.150;
  double tip_chord_m = 0.060;
  double span_m = 0.060;
  double sweep_m = 0.090;    // axial distance from root leading edge to tip leading edge
  double position_m = 1.30;  // station of the root leading edge
  double thickness_m = 0.003;
  FinCrossSection cross_section = FinCrossSection::kRounded;
  std::vector<std::array<double, 2>> points;  // freeform only
  std::optional<double> surface_roughness_m;  // its finish; default aero.surface_roughness_m
  // A stated drag coefficient of the whole set (on the reference area), replacing its friction,
  // leading- and trailing-edge drag in the estimate (OpenRocket's component C_d override).
  std::optional<double> cd;
  // Roll (roll_aero.hpp): every fin's chord turned from the rocket's axis by cant_deg, plus each
  // fin's own misalignment_deg (one per fin, in order; missing ones 0). Positive rolls the rocket
  // positively about body z (tail to nose), as OpenRocket's positive cant gives its positive roll
  // rate.
  double cant_deg = 0.0;
  std::vector<double> misalignment_deg;
};

// Rail buttons and launch lugs: drag only (no lift, no mass here: the mass table holds theirs).
struct ProtuberanceParams {
  enum class Kind { kRailButton, kLaunchLug };
  Kind kind = Kind::kRailButton;
  int count = 2;
  double position_m = 0.0;        // station (of the first button, or of the lug's fore end)
  double separation_m = 0.0;      // between buttons, aft of the first
  double length_m = 0.0;          // lug length (buttons: unused)
  double outer_diameter_m = 0.0;  // button flange / lug tube outer diameter
  double inner_diameter_m = 0.0;  // button waist / lug bore
  double height_m = 0.0;          // button height above the body (lugs: unused)
  double inner_height_m = 0.0;    // button waist height (the notch)
  std::optional<double> surface_roughness_m;  // lug bore finish; default aero.surface_roughness_m
  std::optional<double> cd;  // stated C_d of each one (times count), replacing the estimate's
};

// A stretch [from_m, to_m] of the body profile (a part of the nose, a tube or a transition, as a
// design tool divides the body into components) with its own surface finish, or with a stated
// drag coefficient that replaces the estimate's friction, pressure and base drag of the stretch
// (OpenRocket's component C_d override). Stretches lie in station order and do not overlap;
// stations outside every stretch take aero.surface_roughness_m.
struct BodySectionParams {
  double from_m = 0.0;
  double to_m = 0.0;
  std::optional<double> surface_roughness_m;
  std::optional<double> cd;  // on the reference area
};

enum class DragSource { kConstant, kCurve, kGeometry };

struct AeroParams {
  double cd = 0.45;  // axial drag coefficient on reference_area_m2 (at the curve's first Mach)
  // Optional C_d against Mach, (Mach, C_d) points: its shape, scaled so its first point is `cd`
  // (drag_curve.hpp). Empty: C_d is constant. The loader fills it from aero.cd_mach,
  // aero.cd_mach_file or the geometry estimate (drag_estimate.hpp), times aero.cd_scale.
  std::vector<std::array<double, 2>> cd_mach;
  // Optional C_d against Mach while the motor burns (thrust > 0), from aero.cd_mach_power_on or
  // its _file: divided by cd_mach's first C_d (one C_d0 and one fitted scale carry both), times
  // aero.cd_scale. Empty: cd_mach in every phase. Needs a given cd_mach.
  std::vector<std::array<double, 2>> cd_mach_power_on;
  DragSource cd_source = DragSource::kConstant;
  double cd_scale = 1.0;               // applied to the curve (given or estimated)
  double surface_roughness_m = 60e-6;  // for the geometry estimate (OpenRocket's "regular paint")
  std::optional<double> reference_area_m2;  // default: body cross-section
  std::optional<double> cn_alpha_per_rad;   // default: Barrowman
  std::optional<double> cp_m;               // default: Barrowman
  double pitch_damping = 0.0;               // extra C_mq (per rad), added to the estimate
  // Added to the geometry estimate at every Mach: a stated C_d of an assembly (OpenRocket's stage
  // or rocket C_d override that leaves its components' own drag in place).
  double cd_added = 0.0;
};

// Passive air brakes (the airframe's [air_brakes]): a C_d grid over deployment level and Mach
// and a deployment schedule against time from ignition (air_brakes.hpp). Empty cd: none.
struct AirBrakesParams {
  std::vector<std::array<double, 3>> cd;        // (deployment in [0, 1], Mach, C_d), a full grid
  std::optional<double> reference_area_m2;      // default: the rocket's reference area
  bool override_rocket_drag = false;            // deployed: the brakes' C_d replaces the rocket's
  std::vector<std::array<double, 2>> schedule;  // (time from ignition s, deployment in [0, 1])
};

struct MotorMountParams {
  std::string file;                            // .eng path as written in the airframe file
  double position_m = 1.45;                    // nozzle exit station
  double cg_from_nozzle_m = 0.116;             // motor centre of mass forward of the nozzle
  double casing_radius_m = 0.019;              // casing as a thin tube of the motor's length
  std::optional<double> exhaust_velocity_mps;  // default: total impulse / propellant mass
  // A thrust-curve CSV motor (its file holds only the curve): the figures the airframe states,
  // as RocketPy's SolidMotor and GenericMotor take them (MotorData is filled from them).
  std::optional<double> propellant_mass_kg;
  std::optional<double> dry_mass_kg;  // default 0: the casing counted in the rocket's mass
  std::optional<double> length_m;
  std::optional<double> burn_time_s;  // default: the curve's last point
  // The propellant burnt at a constant rate over the burn (a liquid engine's tanks, RocketPy's
  // LiquidMotor with constant flows), not in proportion to the impulse (solid motors).
  bool constant_mass_flow = false;
};

struct GimbalParams {
  double pivot_m = 1.35;
  double max_angle_deg = 5.0;
  double rate_limit_dps = 90.0;
  double time_constant_s = 0.025;
  double deadband_deg = 0.1;
  double resolution_deg = 0.05;
  double update_hz = 100.0;
  // The sensor age plus the servo's lag the flight software turns each command against the roll
  // for (the header's kRollLead_s; docs/DESIGN.md, "Roll"); 0: no turn.
  double roll_lead_s = 0.0;
};

struct RailParams {
  double length_m = 2.0;
};

struct RecoveryParams {
  double drogue_cds_m2 = 0.3;
  double main_cds_m2 = 1.5;
  double main_altitude_m = 61.0;
  double inflation_time_s = 0.5;
};

struct SiteParams {
  double elevation_m = 0.0;
  // Gravity's fall with altitude (eq. 5.8 of docs/DESIGN.md, g0 (r0 / (r0 + h))^2, 0.03 % at 1 km);
  // off: g0.
  bool gravity_inverse_square = false;
};

struct Airframe {
  std::string name = "default";
  BodyParams body;
  MassParams mass;
  NoseParams nose;
  std::vector<TransitionParams> transitions;  // in station order, not overlapping
  std::vector<FinParams> fin_sets = {FinParams{}};
  std::vector<ProtuberanceParams> protuberances;
  std::vector<BodySectionParams> body_sections;  // finishes and stated C_d of body stretches
  AeroParams aero;
  AirBrakesParams air_brakes;
  MotorMountParams motor;
  GimbalParams gimbal;
  RailParams rail;
  RecoveryParams recovery;
  SiteParams site;
  TuningBounds tuning;
  MarginLimits margin_limits;
  MotorData motor_data;      // the .eng the [motor] file names (or --motor), already read
  std::string source;        // airframe file path, for messages and provenance
  std::string content_hash;  // FNV-1a 64 (hex) of the file, its --set overrides and the motor file
};

// A random quantity of a scenario: uniform on [lo, hi], or normal(0, sigma), or fixed at 0.
struct Spread {
  enum class Kind { kNone, kUniform, kNormal };
  Kind kind = Kind::kNone;
  double lo = 0.0;
  double hi = 0.0;
  double sigma = 0.0;
  static Spread Uniform(double lo, double hi) { return {Kind::kUniform, lo, hi, 0.0}; }
  static Spread Normal(double sigma) { return {Kind::kNormal, 0.0, 0.0, sigma}; }
  static Spread Fixed(double v) { return {Kind::kUniform, v, v, 0.0}; }
};

struct WindScenario {
  Spread speed_mps;
  Spread direction_deg;  // blows from, clockwise from North
  double reference_height_m = 10.0;
  double shear_exponent = 0.14;
  bool turbulence = false;
  Spread turbulence_scale;  // none: 0, i.e. no turbulence even with `turbulence` on
};

// The launch day's atmosphere (atmosphere_profile.hpp): a weather file's column at a time and
// place, or a table of levels; absent (profile nullptr): the ISA at the site's elevation and the
// [wind] table's power-law wind. The loader reads the keys and builds `profile`; the flight uses
// `profile` only.
struct AtmosphereScenario {
  std::string file;      // an ERA5/ECMWF pressure-level netCDF file, relative to the scenario
  std::string time_utc;  // ISO 8601
  std::optional<double> latitude_deg;
  std::optional<double> longitude_deg;
  // [[height_m, temperature_K, pressure_Pa, wind_speed_mps, wind_from_deg], ...]
  std::vector<std::vector<double>> rows;
  std::shared_ptr<const AtmosphereProfile> profile;
};

struct ThrustScenario {
  Spread misalignment_deg;
  Spread offset_m;
  Spread scale;  // relative
  Spread ignition_delay_s;
  // Shape of the curve at constant impulse (vehicle_variation.hpp): a relative stretch of the
  // burn time, and the amplitude of a smooth time warp that moves impulse between the start and
  // the end of the burn.
  Spread burn_time;   // relative
  Spread shape_warp;  // warp amplitude a, |a| <= kMaxShapeWarp
};

// The servos and linkage of one flight against the airframe's [gimbal] figures (the nominal).
struct GimbalScenario {
  Spread zero_offset_deg;
  Spread rate_limit;     // relative change of rate_limit_dps
  Spread time_constant;  // relative change of time_constant_s
  Spread deadband_deg;   // added to the airframe's deadband_deg
  Spread backlash_deg;   // linkage play at the nozzle
  Spread update_hz;      // none: the airframe's update_hz
  Spread linkage_gain;   // relative, per axis
  Spread pivot_m;        // error of the pivot station, m
};

struct ImuScenario {
  Spread mounting_error_deg;
  // Age of the fused outputs when the flight computer reads them (sensors.imu_latency on):
  // drawn once per flight; each read adds a uniform [0, latency_jitter_s] on top.
  Spread latency_s;  // none: 10 ms
  double latency_jitter_s = 0.0;
};

// The flight computer's loop: each control tick starts (reads the sensors, writes the servo
// command) a uniform [0, loop_jitter_s] after its nominal time.
struct FlightComputerScenario {
  double loop_jitter_s = 0.0;
};

// Motor vibration at the IMU while the motor burns (sensors.hpp ImuVibration): a tone at
// frequency_hz plus broadband noise, per axis, proportional to thrust; the figures hold at the
// motor's average thrust and are multiplied by the flight's `scale` draw.
struct VibrationScenario {
  Spread scale;                       // factor, floored at 0; none: 0 (no vibration)
  Spread frequency_hz;                // of the tone
  double accel_tone_mps2 = 0.0;       // peak, before the chip's filter
  double accel_broadband_mps2 = 0.0;  // RMS per sample
  double gyro_tone_dps = 0.0;         // peak, before the chip's filter
  double gyro_broadband_dps = 0.0;    // RMS per sample
};

struct RailScenario {
  Spread tilt_deg;
  Spread tilt_direction_deg;
};

// The motor's own ejection charge (the deployment OpenRocket and model rockets use): when given,
// it opens the drogue this long after the motor burns out, whatever the flight computer decides.
// For passive comparison flights against tools that deploy so; absent on a flight-computer rocket.
struct RecoveryScenario {
  std::optional<double> ejection_delay_s;
};

struct AirframeScenario {  // relative spreads unless a unit is given
  Spread mass;
  Spread inertia;
  Spread cd;
  Spread cg_m;
};

struct SensorScenario {
  bool imu_noise = false;
  bool imu_bias = false;
  bool imu_quantisation = false;
  bool imu_latency = false;
  double fusion_tilt_gain = 1.0;
  bool baro_noise = false;
  double baro_noise_m = 0.25;
  double baro_rate_hz = 50.0;
  // Static-port pressure coefficient: the port reads p + baro_port_cp * q, an altitude error of
  // -baro_port_cp * V^2 / (2 g0). 0 turns the dynamic-pressure error off.
  double baro_port_cp = 0.0;
};

// What rolls the rocket in one flight (roll_aero.hpp, vehicle.hpp); every spread off by default.
struct RollScenario {
  Spread fin_misalignment_deg;  // each fin's own error, one draw per fin
  // The motor's roll torque (swirl of the exhaust, a grain or nozzle off axis) at its average
  // thrust, scaled with the thrust: one constant per flight, plus white noise of this RMS per
  // control tick.
  Spread motor_torque_nm;
  double motor_torque_noise_nm = 0.0;
  Spread gimbal_deg;  // the gimbal's two axes turned about the rocket's axis
  Spread imu_deg;     // the IMU turned about the rocket's axis (on top of imu.mounting_error_deg)
  // A roll rate held from rail exit on, rev/s (a spin test: whatever the fins and the motor do);
  // none: the rocket rolls freely.
  Spread rate_rps;
};

struct Scenario {
  std::string name = "default";
  bool nominal = false;  // true: every disturbance off (the sensors keep their [sensors] settings)
  WindScenario wind;
  AtmosphereScenario atmosphere;
  ThrustScenario thrust;
  GimbalScenario gimbal;
  ImuScenario imu;
  RailScenario rail;
  AirframeScenario airframe;
  SensorScenario sensors;
  FlightComputerScenario flight_computer;
  VibrationScenario vibration;
  RecoveryScenario recovery;
  RollScenario roll;
  FaultScenario faults;                // [faults]: none by default
  std::optional<TuningBounds> tuning;  // overrides the airframe's bounds when given
  std::string source;
  std::string content_hash;  // FNV-1a 64 (hex) of the file and its --set overrides
};

}  // namespace tvc
