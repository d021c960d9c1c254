// The JSON reports (report.hpp).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tvc/core/math.hpp"
#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

double BearingDeg(double x_east_m, double y_north_m) {
  if (x_east_m == 0.0 && y_north_m == 0.0) return 0.0;
  const double deg = std::atan2(x_east_m, y_north_m) * 180.0 / kPi;
  return deg < 0.0 ? deg + 360.0 : deg;
}

namespace {

// A point on the ground: East and North of the pad, and its distance and bearing from the pad.
Json GroundPointJson(double x_east_m, double y_north_m) {
  Json p = Json::object();
  p["x_m"] = x_east_m;
  p["y_m"] = y_north_m;
  p["distance_m"] = std::hypot(x_east_m, y_north_m);
  p["bearing_deg"] = BearingDeg(x_east_m, y_north_m);
  return p;
}

}  // namespace

void AddMetricsJson(Json& j, const FlightMetrics& m) {
  j["apogee_m"] = m.apogee_m;
  j["t_apogee_s"] = m.t_apogee_s;
  j["max_speed_mps"] = m.max_speed_mps;
  j["burnout_speed_mps"] = m.burnout_speed_mps;
  j["rail_exit_speed_mps"] = m.rail_exit_speed_mps;
  j["max_mach"] = m.max_mach;
  j["max_dynamic_pressure_pa"] = m.max_dynamic_pressure_pa;
  Json margin = Json::object();
  margin["liftoff"] = m.static_margin_liftoff_cal;
  margin["burnout"] = m.static_margin_burnout_cal;
  j["static_margin_cal"] = std::move(margin);
  j["tilt_rms_deg"] = m.tilt_rms_deg;
  j["tilt_max_deg"] = m.tilt_max_deg;
  j["gimbal_saturated_fraction"] = m.gimbal_saturated_fraction;
  j["gimbal_saturated_time_s"] = m.gimbal_saturated_time_s;
  j["gimbal_rate_rms_dps"] = m.gimbal_rate_rms_dps;
  j["drift_at_apogee_m"] = m.drift_at_apogee_m;
  j["landing_speed_mps"] = m.landed ? Json(m.landing_speed_mps) : Json();
  j["landing"] = m.landed ? GroundPointJson(m.landing_x_m, m.landing_y_m) : Json();
  j["flight_time_s"] = m.flight_time_s;
  j["finite"] = m.finite;
  j["loss_of_control"] = m.loss_of_control;
  j["pyro_fault"] = m.pyro_fault;
  j["no_liftoff"] = m.no_liftoff;
  j["failed"] = m.failed();
  Json events = Json::array();
  for (int i = 0; i < m.event_count; ++i) {
    const FlightEvent& e = m.events[static_cast<size_t>(i)];
    Json ev = Json::object();
    ev["state"] = e.name;
    ev["t_s"] = e.t_s;
    ev["altitude_m"] = e.altitude_m;
    events.push_back(std::move(ev));
  }
  j["events"] = std::move(events);
}

Json StatJson(const Stat& s) {
  Json j = Json::object();
  j["mean"] = s.mean;
  j["median"] = s.median;
  j["p95"] = s.p95;
  j["max"] = s.max;
  return j;
}

Json LandingJson(const LandingDispersion& d) {
  if (d.count == 0) return nullptr;
  Json j = Json::object();
  j["landed"] = d.count;
  j["mean"] = GroundPointJson(d.mean_x_m, d.mean_y_m);
  j["sigma_x_m"] = d.sigma_x_m;
  j["sigma_y_m"] = d.sigma_y_m;
  j["correlation"] = d.correlation;
  Json ellipses = Json::array();
  for (int k = 1; k <= 3; ++k) {
    Json el = Json::object();
    el["sigma"] = k;
    el["semi_major_m"] = k * d.major_sigma_m;
    el["semi_minor_m"] = k * d.minor_sigma_m;
    el["azimuth_deg"] = d.azimuth_deg;
    el["normal_fraction"] = 1.0 - std::exp(-0.5 * k * k);
    el["inside_fraction"] = d.inside_fraction[static_cast<size_t>(k - 1)];
    ellipses.push_back(std::move(el));
  }
  j["ellipses"] = std::move(ellipses);
  j["distance_from_pad_m"] = StatJson(d.distance_m);
  return j;
}

Json EvaluationJson(const Evaluation& e) {
  Json j = Json::object();
  j["flights"] = e.flights;
  j["failures"] = e.failures;
  j["loss_of_control"] = e.loss_of_control;
  j["non_finite"] = e.non_finite;
  j["no_liftoff"] = e.no_liftoff;
  j["pyro_faults"] = e.pyro_faults;
  for (const SummarisedFigure& f : kSummarisedFigures) j[f.key] = StatJson(e.*f.stat);
  j["landing"] = LandingJson(e.landing);
  return j;
}

namespace {

Json IntervalJson(const Interval& i) {
  Json j = Json::object();
  j["lo"] = i.lo;
  j["hi"] = i.hi;
  j["half_width"] = i.half_width();
  return j;
}

}  // namespace

Json ConfidenceJson(const EvaluationSummary& s) {
  Json j = Json::object();
  j["level"] = kConfidenceLevel;
  j["mean"] = "normal: mean +- 1.96 s / sqrt(n)";
  j["quantiles"] = "order statistics: ranks n p -+ 1.96 sqrt(n p (1 - p)), distribution-free";
  Json figures = Json::object();
  for (size_t i = 0; i <= kSummarisedFigures.size(); ++i) {
    const FigureIntervals fi = s.Intervals(i);
    Json f = Json::object();
    f["mean"] = IntervalJson(fi.mean);
    f["median"] = IntervalJson(fi.median);
    f["p95"] = IntervalJson(fi.p95);
    figures[i < kSummarisedFigures.size() ? kSummarisedFigures[i].key : kLandingDistanceKey] =
        std::move(f);
  }
  j["figures"] = std::move(figures);
  Json objectives = Json::object();
  for (ObjectiveKind k : kReportedObjectives)
    objectives[ObjectiveName(k)] = IntervalJson(s.ObjectiveInterval(k));
  j["objectives"] = std::move(objectives);
  return j;
}

Json FaultOutcomesJson(const FaultOutcomes& o) {
  Json j = Json::object();
  j["flights"] = o.flights;
  for (const char* which : {"drogue", "main"}) {
    const std::array<int, 5>& a = std::string(which) == "drogue" ? o.drogue : o.main;
    Json d = Json::object();
    for (Deployment k : {Deployment::kOnTime, Deployment::kEarly, Deployment::kLate,
                         Deployment::kMissed, Deployment::kNotJudged})
      d[DeploymentName(k)] = a[static_cast<size_t>(k)];
    j[which] = std::move(d);
  }
  j["loss_of_control"] = o.loss_of_control;
  j["pyro_on_pad"] = o.pyro_on_pad;
  j["non_finite"] = o.non_finite;
  return j;
}

Json FaultStatisticsJson(const FaultStatistics& s) {
  Json kinds = Json::object();
  for (int k = 0; k < kFaultKindCount; ++k) {
    const FaultOutcomes& o = s.kinds[static_cast<size_t>(k)];
    if (o.flights > 0) kinds[FaultName(static_cast<FaultKind>(k))] = FaultOutcomesJson(o);
  }
  Json j = Json::object();
  j["kinds"] = std::move(kinds);
  j["baro_only"] = FaultOutcomesJson(s.baro_only);
  j["imu_only"] = FaultOutcomesJson(s.imu_only);
  j["any_fault"] = FaultOutcomesJson(s.faulted);
  j["no_fault"] = FaultOutcomesJson(s.clean);
  return j;
}

Json GainsJson(const Gains& g) {
  // As the header carries them: an optional figure at its fallback is left out.
  Json j = Json::object();
  for (std::size_t i = 0; i < kTunedFigureCount; ++i) {
    const TunedFigure& t = kTunedFigures[i];
    if (!t.figure.optional || g.*t.gain != t.figure.fallback) j[t.figure.member] = g.*t.gain;
  }
  return j;
}

Json HardwareJson(const Airframe& airframe, const Disturbances& d) {
  const GimbalParams& g = airframe.gimbal;
  const GimbalVariation& v = d.gimbal;
  const bool latency = d.sensors.imu_latency;
  Json j = Json::object();
  j["servo_time_constant_s"] = g.time_constant_s * v.time_constant_scale;
  j["servo_rate_dps"] = g.rate_limit_dps * v.rate_limit_scale;
  j["servo_deadband_deg"] = std::max(0.0, g.deadband_deg + v.extra_deadband_deg);
  j["servo_backlash_deg"] = v.backlash_deg;
  j["servo_update_hz"] = v.update_hz > 0.0 ? v.update_hz : g.update_hz;
  j["linkage_gain_x"] = v.linkage_gain[0];
  j["linkage_gain_y"] = v.linkage_gain[1];
  j["gimbal_zero_x_deg"] = d.gimbal_zero_offset_rad[0] * kRadToDeg;
  j["gimbal_zero_y_deg"] = d.gimbal_zero_offset_rad[1] * kRadToDeg;
  j["pivot_shift_m"] = d.vehicle.pivot_shift_m;
  j["imu_latency_s"] = latency ? d.imu_timing.latency_s + 0.5 * d.imu_timing.latency_jitter_s : 0.0;
  j["imu_latency_jitter_s"] = latency ? d.imu_timing.latency_jitter_s : 0.0;
  j["loop_jitter_s"] = d.loop_jitter_s;
  const Eigen::Vector3d mount = d.imu_mounting_rotvec_rad * kRadToDeg;
  j["imu_mounting_error_deg"] = Json(std::vector<double>{mount.x(), mount.y(), mount.z()});
  j["vibration_scale"] = d.vibration.scale;
  // The gyro's bias as drawn for the flight (the IMU model's own draw, in the sensor's axes: what
  // the logged rates carry).
  const Eigen::Vector3d bias = MakeImu(d).gyro_bias();
  j["gyro_bias_x_radps"] = bias.x();
  j["gyro_bias_y_radps"] = bias.y();
  j["gyro_bias_z_radps"] = bias.z();
  return j;
}

namespace {

Json ConditionJson(const FlightCondition& c) {
  Json j = Json::object();
  j["name"] = c.name;
  j["t_s"] = c.t_s;
  j["speed_mps"] = c.speed_mps;
  j["thrust_n"] = c.thrust_n;
  j["drag_n"] = c.drag_n;
  j["mass_kg"] = c.mass_kg;
  j["cg_m"] = c.cg_m;
  j["inertia_kgm2"] = c.inertia_kgm2;
  j["dynamic_pressure_pa"] = c.dynamic_pressure_pa;
  j["aero_stiffness_per_s2"] = c.aero_stiffness_per_s2;
  j["aero_damping_per_s"] = c.aero_damping_per_s;
  j["control_per_s2"] = c.control_per_s2;
  j["moment_arm_m"] = c.moment_arm_m;
  return j;
}

}  // namespace

Json MarginsJson(const MarginReport& report, const MarginLimits& limits) {
  Json out = Json::object();
  Json lim = Json::object();
  lim["min_gain_margin_db"] = limits.gain_margin_db();
  lim["min_phase_margin_deg"] = limits.phase_margin_deg();
  lim["min_delay_margin_ticks"] = limits.delay_margin_ticks();
  out["limits"] = std::move(lim);
  out["meets_limits"] = report.meets(limits);
  out["lowest_demanded_hz"] = report.timing.lowest_demanded_hz;
  Json conds = Json::array();
  for (size_t i = 0; i < report.conditions.size(); ++i) {
    const Margins& m = report.margins[i];
    Json j = ConditionJson(report.conditions[i]);
    j["stable"] = m.stable;
    j["spectral_radius"] = m.spectral_radius;
    j["gain_margin_db"] = m.gain_margin_db;
    j["gain_margin_low_db"] = m.gain_margin_low_db;
    j["phase_margin_deg"] = m.phase_margin_deg;
    j["delay_margin_ms"] = 1e3 * m.delay_margin_s;
    j["delay_margin_ticks"] = m.delay_margin_s * report.timing.control_rate_hz;
    j["crossover_hz"] = m.crossover_hz;
    j["phase_crossover_hz"] = m.phase_crossover_hz;
    j["rate_limit_amplitude_deg"] = m.rate_limit_amplitude_deg;
    j["crossovers_left_out"] = m.left_out;
    conds.push_back(std::move(j));
  }
  out["conditions"] = std::move(conds);
  return out;
}

}  // namespace tvc::tuner
