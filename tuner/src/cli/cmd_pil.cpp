// tvc-tune sim --pil IMAGE: one SIL flight on which the host's flight software and the
// cross-built image on QEMU's Cortex-M7 run in lockstep: each tick both take the same inputs (one
// sensor frame of one simulated flight), the host's outputs drive the plant, and every output the
// plant sees (gimbal commands, pyro lines, flight state) and the state inside they rest on (the
// attitude and velocity estimates, the PID integral, sent back in the PIL frame) are compared
// tick by tick. Two independent closed loops would compare something else: last-bit differences
// fed back through the plant grow in any loop that rings (a header that rings against the
// gimbal's stops ends a quarter of a degree apart), and the verdict would depend on the gains.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/tuner/campaign/pil.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"

namespace tvc::tuner {
namespace {

// The tolerance, from float rounding: the two instances see the same inputs every tick, so they
// differ only where one operation rounds differently on the two processors: GCC contracts a * b
// + c into one fused multiply-add (vfma, one rounding) on the Cortex-M7's FPv5 and not on x86-64
// without FMA, and newlib's sinf/cosf/asinf/atan2f are not glibc's (each within an ulp or two
// of the exact result). A figure computed through a chain of about thirty such operations that
// does not amplify (normalisation, the Butterworth biquads' unit gain, the PID's sum) then
// differs by some tens of ulps at most: each compared figure must agree within kUlps units in
// the last place of the largest value that figure takes in the flight (the gimbal command: of
// the gimbal's limit; the attitude: of a unit quaternion; the PID integral: of its clamp).
constexpr double kUlps = 64.0;
double Ulp(double magnitude) {  // float's unit in the last place at this magnitude
  if (!(magnitude > 0.0)) return std::ldexp(1.0, -149);
  return std::ldexp(1.0, std::ilogb(magnitude) - 23);
}
constexpr double kBudgetInstructions = 600e6 * 0.01;  // 600 MHz for one 10 ms tick

// The largest difference of one figure over the flight, and when.
struct Worst {
  double worst = 0.0;
  double t_s = 0.0;
  void Add(double d, double t) {
    if (!(d <= worst)) {  // a NaN counts as the worst
      worst = std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
      t_s = t;
    }
  }
};

// The host's and the target's outputs and internal state, tick by tick.
struct Agreement {
  Worst command, attitude, velocity, integral;
  double velocity_max = 0.0, integral_max = 0.0;  // the largest magnitudes, for their ulps
  long ticks = 0;
  long discrete_differences = 0;  // ticks whose pyro lines or flight state differ
  double first_discrete_t_s = -1.0;
  void Add(uint32_t time_us, const fw::Outputs& h, const fw::Outputs& t,
           const fw::FlightComputer& host, const fw::PilInternals& k) {
    const double ts = 1e-6 * time_us;
    ++ticks;
    command.Add(std::max(std::fabs(double{h.gimbal_x_rad} - t.gimbal_x_rad),
                         std::fabs(double{h.gimbal_y_rad} - t.gimbal_y_rad)),
                ts);
    // The angle between the two attitude estimates: 2 |vector part of q_h^-1 q_t|, in double
    // (an acos of their dot product would drown it in the norms' own rounding).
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
};

}  // namespace

int RunSimPil(const SimArgs& args) {
  const World world = LoadWorld(args.world);
  const fw::Config config = LoadFlownConfig(args.gains, args.control);
  SilOptions options = MakeSilOptions(args.world, ParseStop(args.stop));
  options.record_truth = true;
  const Disturbances draw = SampleDisturbances(world.scenario, args.world.seed, args.flight_index);

  // Lockstep on one plant: each tick both instances take the same inputs; the host's outputs
  // drive the plant (the flight is then exactly the SIL flight every other figure of the tool
  // describes, and a difference cannot feed back into the inputs and grow through the loop),
  // the target's are compared with them.
  PilTarget target(*args.pil);
  fw::FlightComputer host(config);
  Agreement agree;
  options.flight_software = [&](const fw::Inputs& in) {
    const fw::Outputs h = host.Update(in, nullptr);
    fw::PilInternals k{};
    const fw::Outputs t = target.Update(in, &k);
    agree.Add(in.time_us, h, t, host, k);
    return h;
  };
  const FlightRecord sil = FlySil(world.airframe, config, draw, options);
  target.Finish();
  const double max_diff = agree.command.worst;
  const bool same_events = agree.discrete_differences == 0;
  const double command_tol = kUlps * Ulp(config.max_gimbal_rad);
  const double attitude_tol = kUlps * Ulp(1.0);
  const double velocity_tol = kUlps * Ulp(agree.velocity_max);
  // The integral's range is its clamp, |Ki I| <= integral limit.
  const double integral_range = config.ki_per_s3 > 0.0f
                                    ? double{config.integral_limit_radps2} / config.ki_per_s3
                                    : agree.integral_max;
  const double integral_tol = kUlps * Ulp(std::max(integral_range, agree.integral_max));
  const bool agrees = same_events && max_diff <= command_tol &&
                      agree.attitude.worst <= attitude_tol &&
                      agree.velocity.worst <= velocity_tol && agree.integral.worst <= integral_tol;
  const std::vector<double>& ins = target.instructions();
  const double max_ins = ins.empty() ? 0.0 : *std::max_element(ins.begin(), ins.end());
  const double mean_ins =
      ins.empty() ? 0.0
                  : std::accumulate(ins.begin(), ins.end(), 0.0) / static_cast<double>(ins.size());
  const uint32_t mvfr0 = target.mvfr0();
  const bool sp = ((mvfr0 >> 4) & 0xFu) == 2u, dp = ((mvfr0 >> 8) & 0xFu) == 2u;

  fmt::print(
      "{} | {} | seed {} flight {}: the host's flight software (SIL) and the Cortex-M7 image on "
      "qemu-system-arm -M mps2-an500 (PIL) in lockstep, the host driving the plant\n",
      world.airframe.name, world.scenario.nominal ? "nominal" : world.scenario.name,
      args.world.seed, args.flight_index);
  fmt::print(
      "  emulated FPU: MVFR0 {:#010x} ({}{})\n", mvfr0, sp ? "single" : "no single",
      dp ? " and double precision, FPv5-D16 as on the i.MX RT1062" : ", no double precision");
  fmt::print("  {} control ticks; pyro lines and flight state {}\n", agree.ticks,
             same_events ? "identical every tick"
                         : fmt::format("DIFFER on {} ticks, first at t = {:.2f} s",
                                       agree.discrete_differences, agree.first_discrete_t_s));
  for (int i = 0; i < sil.metrics.event_count; ++i) {
    const FlightEvent& e = sil.metrics.events[static_cast<size_t>(i)];
    fmt::print("  {:>8.2f} s  {}\n", e.t_s, e.name);
  }
  const auto row = [](const char* what, const Worst& w, double tol, const char* unit) {
    fmt::print("  {:<26} {:9.3g} {} at t = {:7.2f} s (tolerance {:.3g}, {:g} ulp): {}\n", what,
               w.worst, unit, w.t_s, tol, kUlps, w.worst <= tol ? "ok" : "DIFFER");
  };
  fmt::print("  largest difference, tick by tick:\n");
  row("gimbal command", agree.command, command_tol, "rad");
  row("attitude estimate", agree.attitude, attitude_tol, "rad");
  row("velocity estimate", agree.velocity, velocity_tol, "m/s");
  row("PID integral", agree.integral, integral_tol, "rad s");
  fmt::print(
      "  instructions per control tick (Update + log formatting and ring, -icount): max {:.0f}, "
      "mean {:.0f}; {:.2f} % and {:.2f} % of the 600 MHz x 10 ms budget (one instruction "
      "per cycle)\n",
      max_ins, mean_ins, 100.0 * max_ins / kBudgetInstructions,
      100.0 * mean_ins / kBudgetInstructions);
  return agrees ? 0 : 1;
}

}  // namespace tvc::tuner
