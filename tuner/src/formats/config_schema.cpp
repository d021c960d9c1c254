#include "tvc/tuner/formats/config_schema.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "tvc/core/fault_params.hpp"
#include "tvc/core/roll_aero.hpp"
#include "tvc/core/sensors.hpp"
#include "tvc/core/vehicle_variation.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/enum_names.hpp"

namespace tvc::tuner {

namespace {

// The member a row reads: `AT(gimbal.update_hz)` is a function from the owner to that member.
#define AT(member) \
  [](auto& o) -> auto& { return o.member; }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Limits Positive() { return Limits{0.0, kNaN, true, false, "", ""}; }
Limits NonNegative() { return Limits{0.0, kNaN, false, false, "", ""}; }
Limits Within(double lo, double hi, const char* why = "") {
  return Limits{lo, hi, false, false, why, ""};
}
Limits NoLimits() { return Limits{}; }
// A spread whose zero-mean normal form makes no sense; `why` is the message when a file gives it.
Limits NoSigma(Limits l, const char* why) {
  l.no_sigma = why;
  return l;
}

template <class O>
struct Rows {
  using R = KeyRow<O>;
  // A number the generic reader fills; absent: the member's default.
  static R Number(std::string key, double& (*at)(O&), std::string unit, Limits lim,
                  std::string doc) {
    R r{std::move(key), KeyType::kNumber, std::move(unit), "", lim, std::move(doc)};
    r.number = at;
    return r;
  }
  // A number every file must give.
  static R Required(std::string key, double& (*at)(O&), std::string unit, Limits lim,
                    std::string doc) {
    R r = Number(std::move(key), at, std::move(unit), lim, std::move(doc));
    r.fallback = "required";
    return r;
  }
  // A number a file may omit: the member stays empty and `fallback` says what is used instead.
  static R Optional(std::string key, std::optional<double>& (*at)(O&), std::string unit,
                    std::string fallback, Limits lim, std::string doc) {
    R r{std::move(key), KeyType::kNumber, std::move(unit), std::move(fallback), lim,
        std::move(doc)};
    r.optional_number = at;
    return r;
  }
  static R Flag(std::string key, bool& (*at)(O&), std::string doc) {
    R r{std::move(key), KeyType::kBool, "", "", NoLimits(), std::move(doc)};
    r.flag = at;
    return r;
  }
  static R Drawn(std::string key, Spread& (*at)(O&), std::string unit, Limits lim,
                 std::string doc) {
    R r{std::move(key), KeyType::kSpread, std::move(unit), "", lim, std::move(doc)};
    r.spread = at;
    return r;
  }
  static R Bounds(std::string key, SearchBounds& (*at)(O&), std::string unit, std::string doc) {
    R r{std::move(key), KeyType::kBounds, std::move(unit), "", NoLimits(), std::move(doc)};
    r.bounds = at;
    return r;
  }
  // A key the hand-written part of the loader reads (choices, derived defaults, checks across
  // keys); `fallback` says what a file that omits it gets.
  static R Hand(std::string key, KeyType type, std::string unit, std::string fallback, Limits lim,
                std::string doc) {
    return R{std::move(key), type, std::move(unit), std::move(fallback), lim, std::move(doc)};
  }
};

// The bounds of the tuner's decision variables: the same rows in both files.
std::vector<KeyRow<TuningBounds>> TuningRows(const std::string& doc, const std::string& fallback) {
  using B = Rows<TuningBounds>;
  std::vector<KeyRow<TuningBounds>> rows = {
      B::Bounds("tuning.kp", AT(kp), "1/s^2", "proportional gain, " + doc),
      B::Bounds("tuning.ki", AT(ki), "1/s^3", "integral gain, " + doc),
      B::Bounds("tuning.kd", AT(kd), "1/s", "derivative gain, " + doc),
      B::Bounds("tuning.cutoff_hz", AT(cutoff_hz), "Hz",
                "filter cutoff, below the loop's Nyquist frequency; " + doc),
  };
  for (auto& r : rows) r.fallback = fallback;
  // Optional: a fifth decision variable only when bounded (fw/config_table.hpp).
  rows.push_back(B::Hand("tuning.integral_limit", KeyType::kBounds, "rad/s^2",
                         "not searched: the flight software flies 8 rad/s^2", NoLimits(),
                         "integral limit (the most angular acceleration the integral may ask "
                         "for): given, it is tuned too, within these bounds"));
  return rows;
}

AirframeSchema MakeAirframeSchema() {
  using A = Rows<Airframe>;
  using K = KeyType;
  AirframeSchema s;
  s.top = {
      A::Hand("name", K::kString, "", "the file's name without .toml", NoLimits(),
              "name in reports and the header's provenance"),
      A::Required("body.diameter_m", AT(body.diameter_m), "m", Positive(),
                  "body tube outer diameter (at the nose base)"),
      A::Required("body.length_m", AT(body.length_m), "m", Positive(),
                  "nose tip to aft end, motor excluded"),
      A::Required("mass.mass_kg", AT(mass.mass_kg), "kg", Positive(), "rocket without motor"),
      A::Required("mass.cg_m", AT(mass.cg_m), "m", NoLimits(),
                  "its centre of mass (a station inside the body)"),
      A::Required("mass.inertia_transverse_kgm2", AT(mass.inertia_transverse_kgm2), "kg m^2",
                  Positive(), "pitch/yaw moment of inertia about its own centre of mass"),
      A::Required("mass.inertia_axial_kgm2", AT(mass.inertia_axial_kgm2), "kg m^2", Positive(),
                  "roll moment of inertia, at most twice the transverse one"),
      A::Hand("nose.shape", K::kString, "", std::string(Name(NoseParams{}.shape)), NoLimits(),
              NameList(kNoseShapeNames, true)),
      A::Required("nose.length_m", AT(nose.length_m), "m", Positive(), "shorter than the body"),
      A::Hand("nose.shape_parameter", K::kNumber, "", "power 0.5, parabolic_series 1, haack 0",
              Within(0.0, 1.0),
              "power: n of r ~ x^n; parabolic_series: K; haack: C (0 = von Kármán, 1/3 = "
              "LV-Haack); unused by the other shapes"),
      A::Hand("aero.cd", K::kNumber, "", "the curve's first point, else a geometry estimate",
              Positive(),
              "alone: a constant C_d on the reference area; with a curve: the curve rescaled so "
              "its first point is cd (give cd or cd_scale, not both); with neither cd nor a "
              "curve, C_d(Mach) is estimated from the geometry (\"C_d from the geometry\")"),
      A::Hand("aero.cd_mach", K::kPoints, "", "none", NoLimits(),
              "C_d against Mach, [[M, C_d], ...]: Mach from >= 0 rising, C_d > 0; piecewise "
              "linear, held beyond the ends; any number of points (the header carries 16, "
              "simplified: \"Generated header\")"),
      A::Hand("aero.cd_mach_file", K::kString, "", "none", NoLimits(),
              "the same curve as CSV (Mach,C_d rows, an optional header line, # comments), "
              "relative to the airframe file; not with cd_mach"),
      A::Hand("aero.cd_mach_power_on", K::kPoints, "", "none (cd_mach throughout)", NoLimits(),
              "C_d against Mach while the motor burns (thrust > 0), as cd_mach; needs cd_mach or "
              "cd_mach_file (the power-off curve, whose first C_d both are multiples of); "
              "cd_scale and cd apply to both; the header carries this one (\"Generated "
              "header\")"),
      A::Hand("aero.cd_mach_power_on_file", K::kString, "", "none", NoLimits(),
              "the power-on curve as CSV (as cd_mach_file), relative to the airframe file; not "
              "with cd_mach_power_on"),
      A::Number("aero.cd_scale", AT(aero.cd_scale), "", Positive(),
                "multiplies every point of the curve (given or estimated); not with cd"),
      A::Number("aero.surface_roughness_m", AT(aero.surface_roughness_m), "m", NonNegative(),
                "for the drag estimate: 60e-6 OpenRocket's \"regular paint\", 20e-6 smooth, "
                "150e-6 unfinished"),
      A::Number("aero.cd_added", AT(aero.cd_added), "", NonNegative(),
                "added to the geometry estimate at every Mach (a stated C_d of the whole rocket "
                "that leaves its parts' drag in place); not with cd or a curve"),
      A::Optional("aero.reference_area_m2", AT(aero.reference_area_m2), "m^2",
                  "the nose-base cross-section", Positive(), "area the coefficients refer to"),
      A::Optional("aero.cn_alpha_per_rad", AT(aero.cn_alpha_per_rad), "1/rad", "Barrowman",
                  Positive(), "normal-force slope (Barrowman over nose, transitions and fin sets)"),
      A::Hand("aero.cp_m", K::kNumber, "m", "Barrowman", NoLimits(),
              "centre of pressure, a station inside the body"),
      A::Number("aero.pitch_damping", AT(aero.pitch_damping), "1/rad", NoLimits(),
                "extra damping-moment coefficient C_mq, added to the fin/body estimate"),
      A::Hand("air_brakes.cd", K::kRows, "", "none (no air brakes)", NoLimits(),
              "passive air brakes' C_d on their reference area, [[deployment, Mach, C_d], ...]: "
              "a full grid (every deployment level at every Mach, at least 2 x 2, any order), "
              "deployment in [0, 1], C_d > 0; bilinear, held at the grid's edges; needs "
              "air_brakes.schedule"),
      A::Hand("air_brakes.schedule", K::kPoints, "", "none", NoLimits(),
              "deployment against time from ignition, [[time_s, deployment], ...]: times not "
              "decreasing (a time given twice is a step), deployment in [0, 1]; piecewise linear, "
              "held beyond the ends; flown by the simulator and the fit, not by the flight "
              "software"),
      A::Optional("air_brakes.reference_area_m2", AT(air_brakes.reference_area_m2), "m^2",
                  "aero.reference_area_m2", Positive(), "area the brakes' C_d refers to"),
      A::Flag("air_brakes.override_rocket_drag", AT(air_brakes.override_rocket_drag),
              "true: while deployed (deployment > 0) the brakes' drag replaces the rocket's; "
              "false: it is added to the rocket's (RocketPy's override_rocket_drag)"),
      A::Hand("motor.file", K::kString, "", "required (or --motor)", NoLimits(),
              ".eng, .rse or a thrust-curve .csv (time_s,thrust_N rows, as RocketPy takes them; "
              "its masses from the keys below), relative to the airframe file; FILE:DESIGNATION "
              "or FILE:MAKER:DESIGNATION picks from a multi-motor file"),
      A::Hand("motor.propellant_mass_kg", K::kNumber, "kg", "required with a .csv motor",
              Positive(),
              "a thrust-curve CSV motor's propellant (burnt in proportion to the impulse); only "
              "with a .csv motor"),
      A::Hand("motor.dry_mass_kg", K::kNumber, "kg", "0 (the casing in mass.mass_kg)",
              NonNegative(), "a .csv motor's mass without propellant; only with a .csv motor"),
      A::Hand("motor.length_m", K::kNumber, "m", "required with a .csv motor", Positive(),
              "a .csv motor's length (the casing and propellant as tubes of it); only with a .csv "
              "motor"),
      A::Hand("motor.burn_time_s", K::kNumber, "s", "the curve's last point", Positive(),
              "a .csv motor's burn: the curve is cut there (thrust interpolated, none after), as "
              "RocketPy's burn_time crops its thrust source; in (0, the last point]; only with a "
              ".csv motor"),
      A::Hand("motor.position_m", K::kNumber, "m", "required", NoLimits(),
              "nozzle exit station, in (0, body length + motor length]"),
      A::Hand("motor.cg_from_nozzle_m", K::kNumber, "m",
              "the .rse's centre of mass at ignition, else half the motor's length", NoLimits(),
              "motor centre of mass forward of the nozzle exit, in (0, motor length]; with "
              "--motor, the new file's"),
      A::Hand("motor.casing_radius_m", K::kNumber, "m",
              "half the motor's diameter (required with a .csv motor)", Positive(),
              "casing as a thin tube of the motor's length, within the body (a .csv motor's "
              "propellant a cylinder of this radius); with --motor, the new file's"),
      A::Flag("motor.constant_mass_flow", AT(motor.constant_mass_flow),
              "the propellant burnt at a constant rate over the burn (a liquid engine's tanks "
              "emptying at constant flows), not in proportion to the impulse (solid motors)"),
      A::Hand("motor.exhaust_velocity_mps", K::kNumber, "m/s", "total impulse / propellant mass",
              Positive(),
              "effective exhaust velocity (mass flow = thrust / v_e); with --motor, the new "
              "file's"),
      A::Hand("gimbal.pivot_m", K::kNumber, "m", "required", NoLimits(),
              "pivot station, aft of the rocket's centre of mass"),
      A::Required("gimbal.max_angle_deg", AT(gimbal.max_angle_deg), "deg",
                  Limits{0.0, 30.0, true, false, "", ""}, "deflection limit per axis"),
      A::Number("gimbal.rate_limit_dps", AT(gimbal.rate_limit_dps), "deg/s", Positive(),
                "servo slew-rate limit"),
      A::Number("gimbal.time_constant_s", AT(gimbal.time_constant_s), "s", NonNegative(),
                "first-order servo lag"),
      A::Number("gimbal.deadband_deg", AT(gimbal.deadband_deg), "deg", NonNegative(),
                "servo deadband, below max_angle_deg"),
      A::Number("gimbal.resolution_deg", AT(gimbal.resolution_deg), "deg", NonNegative(),
                "command quantisation"),
      A::Number("gimbal.update_hz", AT(gimbal.update_hz), "Hz", Positive(), "servo frame rate"),
      A::Number("gimbal.roll_lead_s", AT(gimbal.roll_lead_s), "s", Within(0.0, 0.5),
                "the sensor age plus the servo's lag: the flight software turns each command "
                "against the measured roll rate for it (with its own half tick and filter delay); "
                "0: no turn"),
      A::Required("rail.length_m", AT(rail.length_m), "m", NonNegative(), "launch rail length"),
      A::Required("recovery.drogue_cds_m2", AT(recovery.drogue_cds_m2), "m^2", NonNegative(),
                  "drogue drag area C_d S"),
      A::Required("recovery.main_cds_m2", AT(recovery.main_cds_m2), "m^2", Positive(),
                  "main parachute drag area C_d S"),
      A::Required("recovery.main_altitude_m", AT(recovery.main_altitude_m), "m", NonNegative(),
                  "main deployment height above the pad"),
      A::Number("recovery.inflation_time_s", AT(recovery.inflation_time_s), "s", NonNegative(),
                "time a canopy takes to open"),
      A::Number("site.elevation_m", AT(site.elevation_m), "m", Within(-500.0, 9000.0),
                "launch-site elevation above sea level"),
      A::Flag("site.gravity_inverse_square", AT(site.gravity_inverse_square),
              "true: g0 (r0 / (r0 + h))^2 (eq. 5.8, docs/DESIGN.md); false: constant g0"),
      A::Hand("tuning.min_gain_margin_db", K::kNumber, "dB",
              FormatDouble(MarginLimits{}.gain_margin_db()), NonNegative(),
              "least gain margin every tuned candidate keeps at rail exit, max q and burnout "
              "(0: not required)"),
      A::Hand("tuning.min_phase_margin_deg", K::kNumber, "deg",
              FormatDouble(MarginLimits{}.phase_margin_deg()),
              Limits{0.0, MarginLimits::kPhaseAbove, false, true, "", ""},
              "least phase margin (0: not required)"),
      A::Hand("tuning.min_delay_margin_ticks", K::kNumber, "ticks",
              FormatDouble(MarginLimits{}.delay_margin_ticks()), NonNegative(),
              "least delay margin in control ticks (0: not required)"),
  };

  s.tuning = TuningRows("[min, max] of the tuner's search (in log space)", "");

  using T = Rows<TransitionParams>;
  s.transitions = {
      T::Required("transitions.position_m", AT(position_m), "m", NoLimits(),
                  "fore end, aft of the nose and of the previous transition"),
      T::Required("transitions.length_m", AT(length_m), "m", NonNegative(), "0: a step"),
      T::Required("transitions.aft_diameter_m", AT(aft_diameter_m), "m", Positive(),
                  "diameter at its aft end (a boat tail ends at the aft end, smaller)"),
  };

  using F = Rows<FinParams>;
  const char* with_fins = "required with fins";
  s.fins = {
      F::Hand("fins.count", K::kInteger, "", "required", NoLimits(),
              "0 (finless), or 1 to 8 (1 or 2: their lift averaged over roll)"),
      F::Hand("fins.shape", K::kString, "", std::string(Name(FinParams{}.shape)), NoLimits(),
              NameList(kFinShapeNames)),
      F::Hand("fins.position_m", K::kNumber, "m", with_fins, NoLimits(),
              "root leading edge station; the root ends inside the body"),
      F::Hand("fins.root_chord_m", K::kNumber, "m", with_fins, Positive(),
              "trapezoidal and elliptical"),
      F::Hand("fins.span_m", K::kNumber, "m", with_fins, Positive(), "trapezoidal and elliptical"),
      F::Hand("fins.tip_chord_m", K::kNumber, "m", with_fins, NonNegative(), "trapezoidal"),
      F::Hand("fins.sweep_m", K::kNumber, "m", with_fins, NoLimits(),
              "trapezoidal: root leading edge to tip leading edge, axially"),
      F::Hand("fins.points", K::kPoints, "m", "required with freeform fins", NoLimits(),
              "freeform: [[x, y], ...] from the root leading edge (0, 0) round to the root "
              "trailing edge (x aft, y outward)"),
      F::Number("fins.thickness_m", AT(thickness_m), "m", Positive(), "for the drag estimate"),
      F::Hand("fins.cross_section", K::kString, "", std::string(Name(FinParams{}.cross_section)),
              NoLimits(), NameList(kFinCrossSectionNames) + ": for the drag estimate"),
      F::Optional("fins.surface_roughness_m", AT(surface_roughness_m), "m",
                  "aero.surface_roughness_m", NonNegative(),
                  "the set's finish, for the drag estimate"),
      F::Optional("fins.cd", AT(cd), "", "estimated", NonNegative(),
                  "a stated C_d of the whole set on the reference area, in place of its estimated "
                  "friction and edge drag (lift unchanged)"),
      F::Number("fins.cant_deg", AT(cant_deg), "deg",
                Within(-kMaxFinCantDeg, kMaxFinCantDeg, "OpenRocket's own limit"),
                "every fin turned from the rocket's axis (roll forcing); positive rolls the "
                "rocket positively about body z, as OpenRocket's positive cant"),
      F::Hand("fins.misalignment_deg", K::kNumbers, "deg", "none (0)",
              Within(-kMaxFinCantDeg, kMaxFinCantDeg, "OpenRocket's own limit"),
              "each fin's own error on top of cant_deg, one per fin in order (at most count)"),
  };

  using P = Rows<ProtuberanceParams>;
  s.rail_buttons = {
      P::Hand("rail_buttons.count", K::kInteger, "", "2", NoLimits(), "1 to 16"),
      P::Hand("rail_buttons.position_m", K::kNumber, "m", "required", NoLimits(),
              "station of the first, inside the body"),
      P::Number("rail_buttons.separation_m", AT(separation_m), "m", NonNegative(),
                "between buttons, aft of the first"),
      P::Required("rail_buttons.outer_diameter_m", AT(outer_diameter_m), "m", Positive(), "flange"),
      P::Hand("rail_buttons.inner_diameter_m", K::kNumber, "m", "outer_diameter_m", Positive(),
              "waist, at most the flange"),
      P::Required("rail_buttons.height_m", AT(height_m), "m", Positive(), "height above the body"),
      P::Hand("rail_buttons.inner_height_m", K::kNumber, "m", "0", NoLimits(),
              "waist height (the notch), in [0, height_m]"),
      P::Optional("rail_buttons.cd", AT(cd), "", "estimated", NonNegative(),
                  "a stated C_d of each button on the reference area, in place of the estimate"),
  };
  s.launch_lugs = {
      P::Hand("launch_lugs.count", K::kInteger, "", "1", NoLimits(), "1 to 16"),
      P::Hand("launch_lugs.position_m", K::kNumber, "m", "required", NoLimits(),
              "fore end, inside the body"),
      P::Required("launch_lugs.length_m", AT(length_m), "m", Positive(), "tube length"),
      P::Required("launch_lugs.outer_diameter_m", AT(outer_diameter_m), "m", Positive(),
                  "tube outer diameter"),
      P::Required("launch_lugs.inner_diameter_m", AT(inner_diameter_m), "m", NonNegative(),
                  "bore, narrower than the tube"),
      P::Optional("launch_lugs.surface_roughness_m", AT(surface_roughness_m), "m",
                  "aero.surface_roughness_m", NonNegative(),
                  "the bore's finish, for the drag estimate"),
      P::Optional("launch_lugs.cd", AT(cd), "", "estimated", NonNegative(),
                  "a stated C_d of each lug on the reference area, in place of the estimate"),
  };
  using B = Rows<BodySectionParams>;
  s.body_sections = {
      B::Required("body_sections.from_m", AT(from_m), "m", NonNegative(),
                  "fore end of a stretch of the body profile, at or aft of the previous one's end"),
      B::Required("body_sections.to_m", AT(to_m), "m", Positive(),
                  "its aft end, at most the body length"),
      B::Optional("body_sections.surface_roughness_m", AT(surface_roughness_m), "m",
                  "aero.surface_roughness_m", NonNegative(), "its finish, for the drag estimate"),
      B::Optional(
          "body_sections.cd", AT(cd), "", "estimated", NonNegative(),
          "a stated C_d on the reference area in place of the stretch's estimated friction, "
          "pressure and base drag (OpenRocket's component C_d override)"),
  };
  return s;
}

ScenarioSchema MakeScenarioSchema() {
  using S = Rows<Scenario>;
  using K = KeyType;
  const char* relative = "a relative spread; beyond it masses and areas turn negative";
  const double latency_max = 0.5 * ImuModel::kMaxLatencyS;  // latency and jitter, each half
  ScenarioSchema s;
  s.top = {
      S::Hand("name", K::kString, "", "the file's name without .toml", NoLimits(),
              "name in reports"),
      S::Flag("nominal", AT(nominal),
              "true: every disturbance off, the sensors keep their [sensors] settings"),
      S::Drawn("wind.speed_mps", AT(wind.speed_mps), "m/s",
               Within(0.0, 100.0, "a wind speed in m/s"), "steady wind at the reference height"),
      S::Drawn("wind.direction_deg", AT(wind.direction_deg), "deg", NoLimits(),
               "direction the wind blows from, clockwise from North"),
      S::Number("wind.reference_height_m", AT(wind.reference_height_m), "m", Positive(),
                "height of speed_mps"),
      S::Number("wind.shear_exponent", AT(wind.shear_exponent), "",
                Limits{0.0, 1.0, false, true, "a power-law exponent", ""},
                "power-law profile above the reference height"),
      S::Flag("wind.turbulence", AT(wind.turbulence),
              "Dryden turbulence (MIL-HDBK-1797, low-altitude model)"),
      S::Drawn(
          "wind.turbulence_scale", AT(wind.turbulence_scale), "",
          Limits{0.0, kNaN, false, false, "a non-negative factor", ""},
          "multiplies the MIL-HDBK-1797 low-altitude intensity (off: 0, no turbulence even with "
          "turbulence = true)"),
      S::Hand("atmosphere.file", K::kString, "", "none (ISA and the [wind] power law)", NoLimits(),
              "the launch day's weather: an ERA5/ECMWF pressure-level netCDF file (geopotential z, "
              "temperature t, winds u, v), relative to the scenario file; with time_utc, "
              "latitude_deg and longitude_deg"),
      S::Hand("atmosphere.time_utc", K::kString, "", "required with file", NoLimits(),
              "the launch time, ISO 8601 (2022-08-27T17:00:00Z; no zone: UTC), within the file's "
              "times"),
      S::Optional("atmosphere.latitude_deg", AT(atmosphere.latitude_deg), "deg",
                  "required with file", Within(-90.0, 90.0, "a latitude"),
                  "the pad's latitude, within the file's grid"),
      S::Optional("atmosphere.longitude_deg", AT(atmosphere.longitude_deg), "deg",
                  "required with file", Within(-180.0, 360.0, "a longitude"),
                  "the pad's longitude (east positive), within the file's grid"),
      S::Hand("atmosphere.profile", K::kRows, "", "none", NoLimits(),
              "instead of a file: [[height_m, temperature_K, pressure_Pa, wind_speed_mps, "
              "wind_from_deg], ...], heights above the pad ascending from <= 0, the wind "
              "blowing from wind_from_deg clockwise from North"),
      S::Drawn("thrust.misalignment_deg", AT(thrust.misalignment_deg), "deg",
               Within(-10.0, 10.0, "degrees"), "angle of the thrust line from the motor axis"),
      S::Drawn("thrust.offset_m", AT(thrust.offset_m), "m",
               Within(-0.05, 0.05, "a lateral offset in m"),
               "lateral offset of the thrust line at the nozzle"),
      S::Drawn("thrust.scale", AT(thrust.scale), "",
               Within(-0.5, 0.5, "a relative change of the thrust"),
               "relative total-impulse change"),
      S::Drawn(
          "thrust.ignition_delay_s", AT(thrust.ignition_delay_s), "s",
          NoSigma(Within(0.0, 10.0, "a delay in s"), "a delay cannot be negative: give [lo, hi]"),
          "igniter command to first thrust"),
      S::Drawn("thrust.burn_time", AT(thrust.burn_time), "",
               Within(-0.5, 0.5, "a relative change of the burn time"),
               "relative stretch of the burn at constant impulse"),
      S::Drawn("thrust.shape_warp", AT(thrust.shape_warp), "",
               Within(-kMaxShapeWarp, kMaxShapeWarp,
                      "a warp amplitude; beyond it the warped time runs backwards"),
               "amplitude a of the time warp t = s (τ + a T/π sin(πτ/T)), impulse kept; a > 0 "
               "softer start, harder end"),
      S::Drawn("gimbal.zero_offset_deg", AT(gimbal.zero_offset_deg), "deg",
               Within(-10.0, 10.0, "degrees"), "servo zero error, per axis"),
      S::Drawn("gimbal.rate_limit", AT(gimbal.rate_limit), "",
               Within(-0.9, 2.0, "a relative change of the airframe's rate_limit_dps"),
               "relative change of the airframe's rate_limit_dps"),
      S::Drawn("gimbal.time_constant", AT(gimbal.time_constant), "",
               Within(-0.9, 10.0, "a relative change of the airframe's time_constant_s"),
               "relative change of the airframe's time_constant_s"),
      S::Drawn("gimbal.deadband_deg", AT(gimbal.deadband_deg), "deg",
               Within(-5.0, 5.0, "degrees added to the airframe's deadband_deg"),
               "added to the airframe's deadband_deg"),
      S::Drawn("gimbal.backlash_deg", AT(gimbal.backlash_deg), "deg",
               Within(0.0, 5.0, "degrees of linkage play"),
               "linkage play between horn and nozzle (total width)"),
      S::Drawn("gimbal.update_hz", AT(gimbal.update_hz), "Hz",
               NoSigma(Within(1.0, 1000.0, "a servo frame rate in Hz"),
                       "a frame rate is not a zero-mean offset: give a rate or [lo, hi]"),
               "servo frame rate replacing the airframe's update_hz (off: the airframe's); the "
               "frame phase against the loop is uniform [0, 1)"),
      S::Drawn("gimbal.linkage_gain", AT(gimbal.linkage_gain), "",
               Within(-0.5, 0.5, "a relative error of the linkage ratio"),
               "relative error of the servo-to-nozzle ratio, per axis"),
      S::Drawn("gimbal.pivot_m", AT(gimbal.pivot_m), "m",
               Within(-0.1, 0.1, "a pivot station error in m"),
               "true pivot station minus the airframe's (the header keeps the airframe's)"),
      S::Drawn("imu.mounting_error_deg", AT(imu.mounting_error_deg), "deg",
               Within(-10.0, 10.0, "degrees"), "tilt of the IMU against the body axes, per axis"),
      S::Drawn("imu.latency_s", AT(imu.latency_s), "s", Within(0.0, latency_max, "a latency in s"),
               "age of the fused outputs at the read (sensors.imu_latency on; off: 10 ms)"),
      S::Number("imu.latency_jitter_s", AT(imu.latency_jitter_s), "s",
                Within(0.0, latency_max, "a per-read jitter in s"),
                "each read adds uniform [0, this]"),
      S::Number("flight_computer.loop_jitter_s", AT(flight_computer.loop_jitter_s), "s",
                Within(0.0, 0.005, "a loop start delay in s, within a tick"),
                "each control tick starts uniform [0, this] late"),
      S::Drawn("vibration.scale", AT(vibration.scale), "",
               Within(0.0, 100.0, "a non-negative factor"),
               "factor on the vibration amplitudes (off: 0, no vibration)"),
      S::Drawn("vibration.frequency_hz", AT(vibration.frequency_hz), "Hz",
               NoSigma(Within(1.0, 5000.0, "a frequency in Hz"),
                       "a frequency is not a zero-mean offset: give [lo, hi]"),
               "frequency of the tone"),
      S::Number("vibration.accel_tone_mps2", AT(vibration.accel_tone_mps2), "m/s^2",
                Within(0.0, 1000.0, "m/s^2"),
                "tone peak per axis at the motor's average thrust, before the chip's low-pass"),
      S::Number("vibration.accel_broadband_mps2", AT(vibration.accel_broadband_mps2), "m/s^2",
                Within(0.0, 1000.0, "m/s^2"),
                "white part, RMS per axis per sample, at the average thrust"),
      S::Number("vibration.gyro_tone_dps", AT(vibration.gyro_tone_dps), "deg/s",
                Within(0.0, 2000.0, "deg/s"),
                "tone peak per axis at the motor's average thrust, before the chip's low-pass"),
      S::Number("vibration.gyro_broadband_dps", AT(vibration.gyro_broadband_dps), "deg/s",
                Within(0.0, 2000.0, "deg/s"),
                "white part, RMS per axis per sample, at the average thrust"),
      S::Drawn("roll.fin_misalignment_deg", AT(roll.fin_misalignment_deg), "deg",
               Within(-kMaxFinCantDeg, kMaxFinCantDeg, "degrees, OpenRocket's cant limit"),
               "each fin's own error on top of the airframe's, one draw per fin"),
      S::Drawn("roll.motor_torque_nm", AT(roll.motor_torque_nm), "N m",
               Within(-10.0, 10.0, "a roll torque in N m"),
               "the motor's roll torque about body z at its average thrust, scaled with the "
               "thrust; one per flight"),
      S::Number("roll.motor_torque_noise_nm", AT(roll.motor_torque_noise_nm), "N m",
                Within(0.0, 10.0, "an RMS torque in N m"),
                "white noise on it, RMS per control tick at the average thrust"),
      S::Drawn("roll.gimbal_deg", AT(roll.gimbal_deg), "deg", Within(-45.0, 45.0, "degrees"),
               "the gimbal's two axes turned about the rocket's axis"),
      S::Drawn("roll.imu_deg", AT(roll.imu_deg), "deg", Within(-45.0, 45.0, "degrees"),
               "the IMU turned about the rocket's axis, on top of imu.mounting_error_deg"),
      S::Drawn("roll.rate_rps", AT(roll.rate_rps), "rev/s", Within(-20.0, 20.0, "rev/s"),
               "a roll rate held from rail exit on (a spin test; off: the rocket rolls freely)"),
      S::Drawn("rail.tilt_deg", AT(rail.tilt_deg), "deg",
               Within(0.0, 30.0, "degrees from vertical"), "rail tilt from vertical"),
      S::Drawn("rail.tilt_direction_deg", AT(rail.tilt_direction_deg), "deg", NoLimits(),
               "direction of the tilt, clockwise from North"),
      S::Optional(
          "recovery.ejection_delay_s", AT(recovery.ejection_delay_s), "s",
          "none (the flight computer deploys)", Within(0.0, 60.0),
          "the motor's ejection charge opens the drogue this long after burnout, whatever the "
          "flight computer does (OpenRocket's deployment at the ejection charge; for passive "
          "comparison flights)"),
      S::Drawn("airframe.mass", AT(airframe.mass), "", Within(-0.5, 0.5, relative),
               "relative change of the airframe's mass"),
      S::Drawn("airframe.inertia", AT(airframe.inertia), "", Within(-0.5, 0.5, relative),
               "relative change of its moments of inertia"),
      S::Drawn("airframe.cd", AT(airframe.cd), "", Within(-0.5, 0.5, relative),
               "relative change of its C_d"),
      S::Drawn("airframe.cg_m", AT(airframe.cg_m), "m",
               Within(-0.5, 0.5, "a centre-of-mass shift in m"), "shift of its centre of mass"),
      S::Flag("sensors.imu_noise", AT(sensors.imu_noise), "IMU white noise"),
      S::Flag("sensors.imu_bias", AT(sensors.imu_bias), "IMU bias, drawn per flight"),
      S::Flag("sensors.imu_quantisation", AT(sensors.imu_quantisation), "IMU output quantisation"),
      S::Flag("sensors.imu_latency", AT(sensors.imu_latency),
              "the fused outputs' age (imu.latency_s, imu.latency_jitter_s)"),
      S::Number("sensors.fusion_tilt_gain", AT(sensors.fusion_tilt_gain), "", NonNegative(),
                "how hard the modelled BNO055 fusion pulls toward the accelerometer's \"down\" "
                "(0: a pure gyro integral)"),
      S::Flag("sensors.baro_noise", AT(sensors.baro_noise), "barometer noise"),
      S::Number("sensors.baro_noise_m", AT(sensors.baro_noise_m), "m", NonNegative(),
                "barometer noise, RMS"),
      S::Number("sensors.baro_rate_hz", AT(sensors.baro_rate_hz), "Hz",
                Limits{0.0, 1000.0, true, false, "", ""}, "barometer reading rate"),
      S::Number("sensors.baro_port_cp", AT(sensors.baro_port_cp), "",
                Within(-2.0, 1.0, "a static-port pressure coefficient"),
                "the port reads p + cp q: an altitude error of -cp V^2 / (2 g0) (0: off)"),
  };
  // [faults] (fault_params.hpp): read by hand (the kinds share the table-wide ranges).
  const FaultSpec spec;
  const auto range = [](const std::array<double, 2>& r) {
    return fmt::format("[{}, {}]", FormatDouble(r[0]), FormatDouble(r[1]));
  };
  using F = Rows<FaultScenario>;
  s.faults.push_back(F::Hand("faults.onset_s", K::kRange, "s", range(spec.onset_s),
                             Limits{-600.0, kNaN, false, false, "", ""},
                             "when a fault starts, after the launch command (every kind's "
                             "default)"));
  s.faults.push_back(F::Hand("faults.duration_s", K::kRange, "s", range(spec.duration_s),
                             NonNegative(), "how long it lasts (every kind's default)"));
  for (int k = 0; k < kFaultKindCount; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    if (!FaultSupported(kind)) continue;
    const std::string name = std::string("faults.") + FaultName(kind);
    s.faults.push_back(F::Hand(name, K::kNumber, "", FormatDouble(spec.probability),
                               Within(0.0, 1.0), "probability per flight"));
    if (kind == FaultKind::kFcReset) continue;  // its tick is drawn over the flight
    s.faults.push_back(F::Hand(name + "_onset_s", K::kRange, "s", "faults.onset_s",
                               Limits{-600.0, kNaN, false, false, "", ""}, "its onset range"));
    s.faults.push_back(F::Hand(name + "_duration_s", K::kRange, "s",
                               kind == FaultKind::kImuReset ? "[0.65, 1]" : "faults.duration_s",
                               NonNegative(), "its duration range"));
  }
  s.faults.push_back(F::Number("faults.baro_spike_m", AT(baro_spike_m), "m", Positive(),
                               "size of a barometer spike"));
  s.faults.push_back(F::Number("faults.baro_spike_fraction", AT(baro_spike_fraction), "",
                               Within(0.0, 1.0, "a probability"),
                               "share of the readings a spike fault spoils"));
  s.faults.push_back(F::Number("faults.i2c_fail_fraction", AT(i2c_fail_fraction), "",
                               Within(0.0, 1.0, "a probability"),
                               "share of the reads an I2C fault fails"));
  s.faults.push_back(F::Number("faults.servo_slow_dps", AT(servo_slow_dps), "deg/s", Positive(),
                               "slew rate of a slowed servo"));
  s.faults.push_back(F::Number("faults.loop_overrun_fraction", AT(loop_overrun_fraction), "",
                               Within(0.0, 1.0, "a probability"),
                               "share of the ticks a loop-overrun fault makes late"));
  s.tuning = TuningRows(
      "replaces the airframe's bounds; a scenario's [tuning] table gives all "
      "of them",
      "the airframe's");
  return s;
}

#undef AT

std::string Cell(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += c;
    }
  }
  return out;
}

const char* TypeText(KeyType t) {
  switch (t) {
    case KeyType::kNumber:
      return "number";
    case KeyType::kInteger:
      return "integer";
    case KeyType::kBool:
      return "true/false";
    case KeyType::kString:
      return "text";
    case KeyType::kSpread:
      return "spread";
    case KeyType::kBounds:
      return "[lo, hi], 0 < lo < hi";
    case KeyType::kRange:
      return "[lo, hi]";
    case KeyType::kPoints:
      return "[[x, y], ...]";
    case KeyType::kNumbers:
      return "[a, b, ...]";
    case KeyType::kRows:
      return "[[a, b, ...], ...]";
  }
  return "";
}

std::string LimitsText(const Limits& l) {
  if (!l.Bounded()) return "";
  if (std::isnan(l.hi)) return (l.lo_open ? "> " : ">= ") + FormatDouble(l.lo);
  if (std::isnan(l.lo)) return (l.hi_open ? "< " : "<= ") + FormatDouble(l.hi);
  return std::string(l.lo_open ? "(" : "[") + FormatDouble(l.lo) + ", " + FormatDouble(l.hi) +
         (l.hi_open ? ")" : "]");
}

std::string SpreadText(const Spread& s) {
  switch (s.kind) {
    case Spread::Kind::kNone:
      return "off";
    case Spread::Kind::kUniform:
      if (s.lo == s.hi) return FormatDouble(s.lo);
      return "[" + FormatDouble(s.lo) + ", " + FormatDouble(s.hi) + "]";
    case Spread::Kind::kNormal:
      return "_sigma = " + FormatDouble(s.sigma);
  }
  return "";
}

template <class O>
std::string DefaultText(const KeyRow<O>& row) {
  if (!row.fallback.empty()) return row.fallback;
  O o{};
  if (row.number) return FormatDouble(row.number(o));
  if (row.flag) return row.flag(o) ? "true" : "false";
  if (row.spread) return SpreadText(row.spread(o));
  if (row.bounds) {
    const SearchBounds& b = row.bounds(o);
    return "[" + FormatDouble(b.lo()) + ", " + FormatDouble(b.hi()) + "]";
  }
  return "";
}

template <class O>
void AppendRows(std::string& out, const std::vector<KeyRow<O>>& rows) {
  for (const auto& row : rows) {
    std::string valid = LimitsText(row.limits);
    if (row.type == KeyType::kSpread && *row.limits.no_sigma != '\0') {
      valid += valid.empty() ? "no _sigma" : ", no _sigma";
    }
    out += "| `" + row.key + "` | " + TypeText(row.type) + " | " + Cell(DefaultText(row)) + " | " +
           Cell(row.unit) + " | " + Cell(valid) + " | " + Cell(row.doc) + " |\n";
  }
}

const char* kHeader =
    "| key | value | default | unit | valid | meaning |\n|---|---|---|---|---|---|\n";

}  // namespace

const AirframeSchema& AirframeKeySchema() {
  static const AirframeSchema s = MakeAirframeSchema();
  return s;
}

const ScenarioSchema& ScenarioKeySchema() {
  static const ScenarioSchema s = MakeScenarioSchema();
  return s;
}

std::string KeysMarkdown(const std::string& file) {
  std::string out = kHeader;
  if (file == "airframe") {
    const auto& s = AirframeKeySchema();
    AppendRows(out, s.top);
    AppendRows(out, s.transitions);
    AppendRows(out, s.fins);
    AppendRows(out, s.rail_buttons);
    AppendRows(out, s.launch_lugs);
    AppendRows(out, s.body_sections);
    AppendRows(out, s.tuning);
  } else if (file == "scenario") {
    const auto& s = ScenarioKeySchema();
    AppendRows(out, s.top);
    AppendRows(out, s.faults);
    AppendRows(out, s.tuning);
  } else {
    throw std::invalid_argument("keys: unknown file kind \"" + file + "\" (airframe, scenario)");
  }
  return out;
}

}  // namespace tvc::tuner
