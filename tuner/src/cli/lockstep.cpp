#include "tvc/tuner/cli/lockstep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tvc/core/math.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/toml_edit.hpp"

namespace tvc::tuner {

double FloatUlp(double magnitude) {
  if (!(magnitude > 0.0)) return std::ldexp(1.0, -149);
  return std::ldexp(1.0, std::ilogb(magnitude) - 23);
}

void WorstDifference::Add(double d, double t) {
  if (!(d <= worst)) {
    worst = std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
    t_s = t;
  }
}

void Agreement::Add(uint32_t time_us, const fw::Outputs& h, const fw::Outputs& t,
                    const fw::FlightComputer& host, const fw::PilInternals& k) {
  const double ts = 1e-6 * time_us;
  ++ticks;
  command.Add(std::max(std::fabs(double{h.gimbal_x_rad} - t.gimbal_x_rad),
                       std::fabs(double{h.gimbal_y_rad} - t.gimbal_y_rad)),
              ts);
  // The angle between the two attitude estimates: 2 |vector part of q_h^-1 q_t|, in double (an
  // acos of their dot product would drown it in the norms' own rounding).
  const fw::Quat& q = host.attitude();
  const double hw = q.w, hx = q.x, hy = q.y, hz = q.z;
  const double tw = k.q_WB.w, tx = k.q_WB.x, ty = k.q_WB.y, tz = k.q_WB.z;
  const double vx = hw * tx - tw * hx - (hy * tz - hz * ty);
  const double vy = hw * ty - tw * hy - (hz * tx - hx * tz);
  const double vz = hw * tz - tw * hz - (hx * ty - hy * tx);
  attitude.Add(2.0 * std::sqrt(vx * vx + vy * vy + vz * vz), ts);
  const fw::Vec3& v = host.estimator().v_W();
  velocity_max = std::max(
      {velocity_max, std::fabs(double{v.x}), std::fabs(double{v.y}), std::fabs(double{v.z})});
  velocity.Add(std::max({std::fabs(double{v.x} - k.v_W.x), std::fabs(double{v.y} - k.v_W.y),
                         std::fabs(double{v.z} - k.v_W.z)}),
               ts);
  const fw::Vec3& i = host.controller().integral();
  integral_max = std::max({integral_max, std::fabs(double{i.x}), std::fabs(double{i.y})});
  integral.Add(
      std::max(std::fabs(double{i.x} - k.integral.x), std::fabs(double{i.y} - k.integral.y)), ts);
  if (h.pyro_drogue != t.pyro_drogue || h.pyro_main != t.pyro_main || h.state != t.state) {
    if (discrete_differences == 0) first_discrete_t_s = ts;
    ++discrete_differences;
  }
}

Verdict Judge(const Agreement& a, const fw::Config& config) {
  Verdict v;
  v.same_events = a.discrete_differences == 0;
  v.command_tol = kLockstepUlps * FloatUlp(config.max_gimbal_rad);
  v.attitude_tol = kLockstepUlps * FloatUlp(1.0);
  v.velocity_tol = kLockstepUlps * FloatUlp(a.velocity_max);
  // The integral's range is its clamp, |Ki I| <= integral limit.
  const double integral_range = config.ki_per_s3 > 0.0f
                                    ? double{config.integral_limit_radps2} / config.ki_per_s3
                                    : a.integral_max;
  v.integral_tol = kLockstepUlps * FloatUlp(std::max(integral_range, a.integral_max));
  v.agrees = v.same_events && a.command.worst <= v.command_tol &&
             a.attitude.worst <= v.attitude_tol && a.velocity.worst <= v.velocity_tol &&
             a.integral.worst <= v.integral_tol;
  return v;
}

LockstepFlight PrepareLockstep(const SimArgs& args) {
  LockstepFlight f{LoadWorld(args.world),
                   LoadFlownConfig(args.gains, args.control),
                   MakeSilOptions(args.world, ParseStop(args.stop)),
                   Disturbances{},
                   FlightRecord{},
                   Agreement{}};
  f.options.record_truth = true;
  f.draw = SampleDisturbances(f.world.scenario, args.world.seed, args.flight_index);
  return f;
}

void FlyLockstep(LockstepFlight& flight, const TargetStep& target) {
  // Lockstep on one plant: each tick both instances take the same inputs; the host's outputs
  // drive the plant (the flight is then exactly the SIL flight every other figure of the tool
  // describes, and a difference cannot feed back into the inputs and grow through the loop),
  // the target's are compared with them.
  fw::FlightComputer host(flight.config);
  SilOptions options = flight.options;
  options.flight_software = [&](const fw::Inputs& in) {
    const fw::Outputs h = host.Update(in, nullptr);
    fw::PilInternals k{};
    const fw::Outputs t = target(in, &k);
    flight.agree.Add(in.time_us, h, t, host, k);
    return h;
  };
  flight.sil = FlySil(flight.world.airframe, flight.config, flight.draw, options);
}

void PrintAgreement(const LockstepFlight& flight, const Verdict& verdict) {
  const Agreement& agree = flight.agree;
  fmt::print("  {} control ticks; pyro lines and flight state {}\n", agree.ticks,
             verdict.same_events
                 ? "identical every tick"
                 : fmt::format("DIFFER on {} ticks, first at t = {:.2f} s",
                               agree.discrete_differences, agree.first_discrete_t_s));
  const FlightMetrics& m = flight.sil.metrics;
  for (int i = 0; i < m.event_count; ++i) {
    const FlightEvent& e = m.events[static_cast<size_t>(i)];
    fmt::print("  {:>8.2f} s  {}\n", e.t_s, e.name);
  }
  const auto row = [](const char* what, const WorstDifference& w, double tol, const char* unit) {
    fmt::print("  {:<26} {:9.3g} {} at t = {:7.2f} s (tolerance {:.3g}, {:g} ulp): {}\n", what,
               w.worst, unit, w.t_s, tol, kLockstepUlps, w.worst <= tol ? "ok" : "DIFFER");
  };
  fmt::print("  largest difference, tick by tick:\n");
  row("gimbal command", agree.command, verdict.command_tol, "rad");
  row("attitude estimate", agree.attitude, verdict.attitude_tol, "rad");
  row("velocity estimate", agree.velocity, verdict.velocity_tol, "m/s");
  row("PID integral", agree.integral, verdict.integral_tol, "rad s");
}

std::string ScenarioWithMeasuredTiming(const LockstepFlight& flight, const SimArgs& args,
                                       const std::vector<double>& tick_seconds,
                                       const std::string& measured_by) {
  const double tick_s = 1.0 / flight.config.control_rate_hz;
  long over = 0;
  double longest = 0.0;
  for (const double t : tick_seconds) {
    over += t > tick_s;
    longest = std::max(longest, t);
  }
  const double fraction =
      tick_seconds.empty() ? 0.0
                           : static_cast<double>(over) / static_cast<double>(tick_seconds.size());
  std::vector<std::pair<std::string, std::string>> updates;
  for (const std::string& set : args.world.scenario_sets) {
    const auto eq = set.find('=');
    if (eq != std::string::npos) updates.emplace_back(set.substr(0, eq), set.substr(eq + 1));
  }
  updates.emplace_back("faults.loop_overrun_fraction", fmt::format("{}", fraction));
  const std::string text = UpdateTomlKeys(
      ReadFile(flight.world.scenario_path, kMaxConfigBytes, "a scenario file"), updates);
  return fmt::format(
      "# {}, with the flight computer's own loop timing (tvc-tune sim --write-scenario):\n"
      "# faults.loop_overrun_fraction = {} is the share of the {} ticks measured by\n"
      "# {}\n"
      "# that took longer than the {:g} ms control tick ({} did; the longest took {:.3f} ms).\n{}",
      flight.world.scenario_path, fraction, tick_seconds.size(), measured_by, 1e3 * tick_s, over,
      1e3 * longest, text);
}

}  // namespace tvc::tuner
