// tvc-tune sim --pil IMAGE: the flight flown twice with the same draw, by the host's flight
// software (SIL) and by the cross-built image on QEMU's Cortex-M7 (PIL), compared tick by tick.
//
// The two are not bit for bit the same: GCC contracts a * b + c into one fused multiply-add
// (vfma, one rounding) on the Cortex-M7's FPv5 and not on x86-64 without FMA, and newlib's
// sinf/cosf/sqrtf/asinf are not glibc's; each is a last-bit difference, and the flight
// computer's filters and integrators carry them on. The gimbal commands are compared against
// kCommandTolerance_rad, the events (names and ticks) must be identical.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/campaign/pil.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"

namespace tvc::tuner {
namespace {

// 1e-4 rad (0.006 deg): a hundredth of the gimbal's 1 deg/10 ms slew, far below any servo's
// resolution (a 0.85 us PWM step is 0.025 deg of nozzle); float rounding differences grown
// through the filters stay orders of magnitude below it.
constexpr double kCommandTolerance_rad = 1e-4;
constexpr double kBudgetInstructions = 600e6 * 0.01;  // 600 MHz for one 10 ms tick

}  // namespace

int RunSimPil(const SimArgs& args) {
  const World world = LoadWorld(args.world);
  const fw::Config config = LoadFlownConfig(args.gains, args.control);
  SilOptions options = MakeSilOptions(args.world, ParseStop(args.stop));
  options.record_truth = true;
  const Disturbances draw = SampleDisturbances(world.scenario, args.world.seed, args.flight_index);

  const FlightRecord sil = FlySil(world.airframe, config, draw, options);
  PilTarget target(*args.pil);
  SilOptions pil_options = options;
  pil_options.flight_software = [&target](const fw::Inputs& in) { return target.Update(in); };
  const FlightRecord pil = FlySil(world.airframe, config, draw, pil_options);
  target.Finish();

  double max_diff = 0.0;
  size_t worst = 0;
  const size_t n = std::min(sil.truth.size(), pil.truth.size());
  for (size_t i = 0; i < n; ++i) {
    const double d =
        std::max(std::fabs(sil.truth[i].gimbal_cmd_x_rad - pil.truth[i].gimbal_cmd_x_rad),
                 std::fabs(sil.truth[i].gimbal_cmd_y_rad - pil.truth[i].gimbal_cmd_y_rad));
    if (d > max_diff) {
      max_diff = d;
      worst = i;
    }
  }
  bool same_events =
      sil.metrics.event_count == pil.metrics.event_count && sil.truth.size() == pil.truth.size();
  for (int i = 0; same_events && i < sil.metrics.event_count; ++i) {
    const FlightEvent& a = sil.metrics.events[static_cast<size_t>(i)];
    const FlightEvent& b = pil.metrics.events[static_cast<size_t>(i)];
    same_events = std::strcmp(a.name, b.name) == 0 && a.t_s == b.t_s;
  }
  const std::vector<double>& ins = target.instructions();
  const double max_ins = ins.empty() ? 0.0 : *std::max_element(ins.begin(), ins.end());
  const double mean_ins =
      ins.empty() ? 0.0
                  : std::accumulate(ins.begin(), ins.end(), 0.0) / static_cast<double>(ins.size());
  const uint32_t mvfr0 = target.mvfr0();
  const bool sp = ((mvfr0 >> 4) & 0xFu) == 2u, dp = ((mvfr0 >> 8) & 0xFu) == 2u;

  fmt::print(
      "{} | {} | seed {} flight {}: SIL and PIL (qemu-system-arm -M mps2-an500, Cortex-M7)\n",
      world.airframe.name, world.scenario.nominal ? "nominal" : world.scenario.name,
      args.world.seed, args.flight_index);
  fmt::print(
      "  emulated FPU: MVFR0 {:#010x} ({}{})\n", mvfr0, sp ? "single" : "no single",
      dp ? " and double precision, FPv5-D16 as on the i.MX RT1062" : ", no double precision");
  fmt::print("  {} control ticks; events {} ({} each)\n", ins.size(),
             same_events ? "identical" : "DIFFER", sil.metrics.event_count);
  for (int i = 0; i < pil.metrics.event_count; ++i) {
    const FlightEvent& e = pil.metrics.events[static_cast<size_t>(i)];
    fmt::print("  {:>8.2f} s  {}\n", e.t_s, e.name);
  }
  fmt::print(
      "  largest gimbal-command difference {:.3g} rad ({:.3g} deg) at t = {:.2f} s "
      "(tolerance {:.0e} rad)\n",
      max_diff, max_diff * 180.0 / kPi, n > 0 ? sil.truth[worst].t_s : 0.0, kCommandTolerance_rad);
  fmt::print(
      "  instructions per control tick (Update + log formatting and ring, -icount): max {:.0f}, "
      "mean {:.0f}; {:.2f} % and {:.2f} % of the 600 MHz x 10 ms budget (one instruction "
      "per cycle)\n",
      max_ins, mean_ins, 100.0 * max_ins / kBudgetInstructions,
      100.0 * mean_ins / kBudgetInstructions);
  return same_events && max_diff <= kCommandTolerance_rad ? 0 : 1;
}

}  // namespace tvc::tuner
