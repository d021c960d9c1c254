// The robustness sweep's plant changes and rows; see robustness.hpp.
#include "tvc/tuner/campaign/robustness.hpp"

#include <fmt/format.h>

#include "tvc/core/math.hpp"

namespace tvc::tuner {

std::vector<PlantChange> PlantChanges() {
  std::vector<PlantChange> out;
  out.push_back({"none", "nominal hardware", false, [](Airframe&, FlightSet&, SilOptions&) {}});
  for (double f : {0.5, 0.75, 1.25, 1.5})
    out.push_back({"servo rate", fmt::format("x{:g}", f), false,
                   [f](Airframe& a, FlightSet&, SilOptions&) { a.gimbal.rate_limit_dps *= f; }});
  for (double f : {0.5, 2.0, 4.0})
    out.push_back({"servo time constant", fmt::format("x{:g}", f), false,
                   [f](Airframe& a, FlightSet&, SilOptions&) { a.gimbal.time_constant_s *= f; }});
  for (double hz : {50.0, 100.0})
    out.push_back({"servo refresh", fmt::format("{:g} Hz", hz), false,
                   [hz](Airframe& a, FlightSet& s, SilOptions&) {
                     a.gimbal.update_hz = hz;
                     for (Disturbances& d : s.draws) d.gimbal.update_hz = hz;
                   }});
  for (double ms : {10.0, 20.0})
    out.push_back(
        {"latency", fmt::format("+{:g} ms", ms), false,
         [ms](Airframe&, FlightSet&, SilOptions& o) { o.margin.extra_delay_s = 1e-3 * ms; }});
  for (double f : {0.7, 1.3})
    out.push_back({"inertia", fmt::format("{:+.0f} %", 100.0 * (f - 1.0)), false,
                   [f](Airframe&, FlightSet& s, SilOptions&) {
                     for (Disturbances& d : s.draws) d.vehicle.inertia_scale *= f;
                   }});
  for (double f : {0.9, 1.1})
    out.push_back({"thrust", fmt::format("{:+.0f} %", 100.0 * (f - 1.0)), false,
                   [f](Airframe&, FlightSet& s, SilOptions&) {
                     for (Disturbances& d : s.draws) d.vehicle.thrust_scale *= f;
                   }});
  // The scenario's vibration draw (its scale per flight, itself around 1) times this factor.
  for (double f : {0.0, 2.0, 3.0})
    out.push_back(
        {"vibration", fmt::format("x{:g}", f), false, [f](Airframe&, FlightSet& s, SilOptions&) {
           for (Disturbances& d : s.draws) d.vibration.scale *= f;
         }});
  // Roll (docs/DESIGN.md, "Roll"): the motor's roll torque added to every flight's (N m at its
  // average thrust, scaled with the thrust), every fin misaligned the same way (a cant, the
  // worst case of a per-fin error), and a roll rate held from rail exit.
  for (double nm : {0.01, 0.05})
    out.push_back({"roll torque", fmt::format("+{:g} N m", nm), true,
                   [nm](Airframe&, FlightSet& s, SilOptions&) {
                     for (Disturbances& d : s.draws) d.vehicle.motor_roll_torque_nm += nm;
                   }});
  for (double deg : {0.5, 1.0})
    out.push_back({"fin misalignment", fmt::format("+{:g} deg", deg), true,
                   [deg](Airframe& a, FlightSet&, SilOptions&) {
                     for (FinParams& f : a.fin_sets) f.cant_deg += deg;
                   }});
  for (double rps : {1.0, 2.0, 3.0})
    out.push_back({"roll rate", fmt::format("{:g} rev/s", rps), true,
                   [rps](Airframe&, FlightSet& s, SilOptions&) {
                     for (Disturbances& d : s.draws)
                       d.vehicle.held_roll_rate_radps = 2.0 * kPi * rps;
                   }});
  return out;
}

double RobustnessRow::difference_percent() const {
  return 100.0 * (a.tilt_rms_deg.mean / b.tilt_rms_deg.mean - 1.0);
}

bool RobustnessRow::worse() const {
  return difference_percent() > kRobustnessTolerancePercent || a.failures > b.failures;
}

std::vector<RobustnessRow> FlyRobustness(const Airframe& airframe, const fw::Config& a,
                                         const fw::Config& b, const FlightSet& base_set,
                                         const SilOptions& base_options, int threads) {
  std::vector<RobustnessRow> rows;
  for (const PlantChange& change : PlantChanges()) {
    Airframe changed = airframe;
    FlightSet set = base_set;
    SilOptions options = base_options;
    change.apply(changed, set, options);
    RobustnessRow r;
    r.group = change.group;
    r.label = change.label;
    r.roll = change.roll;
    r.a = Evaluate(FlyAll(changed, a, set, options, threads));
    r.b = Evaluate(FlyAll(changed, b, set, options, threads));
    rows.push_back(std::move(r));
  }
  return rows;
}

bool ScenarioDrawsRoll(const Scenario& scenario) {
  if (scenario.nominal) return false;
  const auto drawn = [](const Spread& s) {
    return (s.kind == Spread::Kind::kUniform && (s.lo != 0.0 || s.hi != 0.0)) ||
           (s.kind == Spread::Kind::kNormal && s.sigma != 0.0);
  };
  const RollScenario& r = scenario.roll;
  return drawn(r.fin_misalignment_deg) || drawn(r.motor_torque_nm) ||
         r.motor_torque_noise_nm != 0.0 || drawn(r.rate_rps);
}

}  // namespace tvc::tuner
