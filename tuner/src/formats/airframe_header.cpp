// The header written for an airframe's gains; see airframe_header.hpp.
#include "tvc/tuner/formats/airframe_header.hpp"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>
#include <utility>

#include "tvc/core/vehicle.hpp"
#include "tvc/fw/filter.hpp"
#include "tvc/tuner/base/revision.hpp"
#include "tvc/tuner/formats/firmware_curve.hpp"

namespace tvc::tuner {

namespace {

// The loop's and the vehicle's figures of the table, named as in the header, in its units:
// where each comes from. A figure the table gains and this leaves out stays NaN, which the
// writer refuses (FormatGainsHeader: not finite).
struct AirframeFigures {
#define TVC_TUNER_SOURCE(member, name, label, unit, scale, lo, hi, what, optional, fallback, \
                         tuning)                                                             \
  double name = std::numeric_limits<double>::quiet_NaN();
  TVC_FW_LOOP_FIGURES(TVC_TUNER_SOURCE)
  TVC_FW_VEHICLE_FIGURES(TVC_TUNER_SOURCE)
#undef TVC_TUNER_SOURCE
};

AirframeFigures FiguresFor(const Airframe& a) {
  const Vehicle v = BuildVehicle(a);
  AirframeFigures f;
  f.kControlRate_hz = fw::DefaultConfig().control_rate_hz;  // the flight software's own
  f.kRocketMass_kg = a.mass.mass_kg;
  f.kRocketCg_m = a.mass.cg_m;
  f.kRocketInertiaTransverse_kgm2 = a.mass.inertia_transverse_kgm2;
  f.kCasingMass_kg = v.mass.casing_mass;
  f.kPropellantMass_kg = v.mass.propellant_mass;
  f.kMotorCg_m = v.mass.motor_cg_m;
  f.kMotorLength_m = v.mass.motor_length;
  f.kCasingRadius_m = v.mass.casing_radius;
  f.kPropellantRadius_m = v.mass.propellant_radius;
  f.kPivot_m = a.gimbal.pivot_m;
  f.kCd = a.aero.cd;
  f.kReferenceArea_m2 = v.reference_area;
  f.kExhaustVelocity_mps = v.exhaust_velocity;
  f.kMaxGimbal_deg = a.gimbal.max_angle_deg;
  // The servo PWM rate: the airframe's gimbal.update_hz, the one figure the simulator's gimbal
  // model latches commands at and the firmware drives its servos at.
  f.kServoUpdate_hz = a.gimbal.update_hz;
  f.kSiteElevation_m = a.site.elevation_m;
  f.kMainAltitude_m = a.recovery.main_altitude_m;
  f.kRollLead_s = a.gimbal.roll_lead_s;
  return f;
}

}  // namespace

GainsHeader MakeGainsHeader(const Airframe& a, const Gains& g, const Provenance& p) {
  const AirframeFigures f = FiguresFor(a);
  // The double-precision design, printed round-trip exact (the firmware redesigns in float).
  const fw::Biquad<double> bq = fw::DesignButterworth<double>(f.kControlRate_hz, g.cutoff_hz);
  GainsHeader h;
  h.comment_lines = {
      fmt::format("tool: tvc-tune {}, source revision {}", ToolVersion(), SourceRevision()),
      fmt::format("airframe: {} (hash {})", p.airframe, p.airframe_hash),
      fmt::format("scenario: {} (hash {})", p.scenario, p.scenario_hash),
      fmt::format("objective: {}, seed {}, {} training flights, {} validation flights", p.objective,
                  p.seed, p.training_flights, p.validation_flights),
      fmt::format("training score {:.4f} deg; validation score {:.4f} deg ({} failures); starting "
                  "gains' validation score {:.4f} deg",
                  p.training_score, p.validation_score, p.validation_failures,
                  p.start_validation_score),
      "Kp, Ki, Kd act on the tilt error (rad) and give a desired angular acceleration (rad/s^2);",
      "the biquad is the 2nd-order Butterworth low-pass at the cutoff for the control rate.",
  };
  if (!p.verdict.empty()) h.comment_lines.push_back("verdict: " + p.verdict);
  for (const std::string& note : p.notes) h.comment_lines.push_back(note);
  auto num = [&](const char* name, double value) { h.numbers.emplace_back(name, value); };
  // The table's order: the tuned figures, the loop's, the biquad, the vehicle's (an optional
  // figure only when not at its fallback).
  for (std::size_t i = 0; i < kTunedFigureCount; ++i) {
    const TunedFigure& t = kTunedFigures[i];
    if (!t.figure.optional || g.*t.gain != t.figure.fallback) num(t.figure.name, g.*t.gain);
  }
#define TVC_TUNER_WRITE(member, name, label, unit, scale, lo, hi, what, optional, fallback, \
                        tuning)                                                             \
  if (!(optional) || f.name != (fallback)) num(#name, f.name);
  TVC_FW_LOOP_FIGURES(TVC_TUNER_WRITE)
  num("kBiquadB0", bq.b0);
  num("kBiquadB1", bq.b1);
  num("kBiquadB2", bq.b2);
  num("kBiquadA1", bq.a1);
  num("kBiquadA2", bq.a2);
  TVC_FW_VEHICLE_FIGURES(TVC_TUNER_WRITE)
#undef TVC_TUNER_WRITE
  const FirmwareThrustCurve curve = FirmwareCurveForAirframe(a);
  h.arrays.emplace_back("kThrustCurveTime_s", curve.time_s);
  h.arrays.emplace_back("kThrustCurve_n", curve.thrust_n);
  // The drag curve as multipliers of kCd; one point (0, 1) when C_d is constant. A curve of more
  // points than the flight computer holds is simplified, and its header says by how much.
  FirmwareDragCurve drag;
  drag.mach = {0.0};
  drag.ratio = {1.0};
  // The flight computer uses its drag only while the motor burns (the estimator's thrust, and so
  // its propellant, mass and centre of mass, is the measured acceleration plus the drag; after
  // burnout the thrust is zero whatever the drag): with two curves the header carries the power-on
  // one, as multipliers of the same kCd (the power-off curve's first C_d).
  const bool power_on = !a.aero.cd_mach_power_on.empty() && !a.aero.cd_mach.empty();
  const auto& given = power_on ? a.aero.cd_mach_power_on : a.aero.cd_mach;
  if (!given.empty()) drag = SimplifyDragCurve(given, fw::kMaxDragCurvePoints);
  if (power_on) {
    const double to_kcd = given.front()[1] / a.aero.cd_mach.front()[1];
    for (double& r : drag.ratio) r *= to_kcd;
  }
  if (drag.mach.size() < drag.given_points) {
    h.comment_lines.push_back(fmt::format(
        "drag curve{}: the airframe's {} points simplified to {}; C_d within {:.3g} "
        "of the airframe's at every Mach",
        power_on ? " (power on)" : "", drag.given_points, drag.mach.size(), drag.max_cd_error));
  }
  h.arrays.emplace_back("kDragCurveMach", drag.mach);
  h.arrays.emplace_back("kDragCurveRatio", drag.ratio);
  auto str = [&](const char* name, std::string value) {
    h.strings.emplace_back(name, std::move(value));
  };
  str("kProvenanceTool", fmt::format("tvc-tune {}", ToolVersion()));
  str("kProvenanceRevision", SourceRevision());
  str("kProvenanceAirframeHash", p.airframe_hash);
  str("kProvenanceScenarioHash", p.scenario_hash);
  str("kProvenanceObjective", p.objective);
  if (!p.verdict.empty()) str("kProvenanceVerdict", p.verdict);
  num("kProvenanceSeed", static_cast<double>(p.seed));
  num("kProvenanceFlights", p.training_flights);
  num("kProvenanceTrainingScore", p.training_score);
  num("kProvenanceValidationScore", p.validation_score);
  return h;
}

fw::Config ConfigForAirframe(const Airframe& a, const Gains& g) {
  // The writer's figures through the reader's checks and narrowing: the one mapping of the
  // figures (the table), so the configuration is the one the flashed firmware would fly. The
  // tuner makes it once per run and scores each candidate through WithGains.
  GainsHeader h = MakeGainsHeader(a, g, {});
  h.source = "airframe " + a.source;
  return ConfigFromHeader(h);
}

}  // namespace tvc::tuner
