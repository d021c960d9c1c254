// tvc-tune sim --pil IMAGE: one SIL flight on which the host's flight software and the
// cross-built image on QEMU's Cortex-M7 run in lockstep (cli/lockstep.hpp: the same inputs every
// tick, the host's outputs drive the plant, the target's outputs and internal state compared
// tick by tick within the float tolerance).
#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/campaign/pil.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/lockstep.hpp"

namespace tvc::tuner {
namespace {

constexpr double kBudgetInstructions = 600e6 * 0.01;  // 600 MHz for one 10 ms tick

}  // namespace

int RunSimPil(const SimArgs& args) {
  LockstepFlight flight = PrepareLockstep(args);
  PilTarget target(*args.pil);
  FlyLockstep(flight,
              [&](const fw::Inputs& in, fw::PilInternals* k) { return target.Update(in, k); });
  target.Finish();
  const Verdict verdict = Judge(flight.agree, flight.config);
  const std::vector<double>& ins = target.instructions();
  const double max_ins = ins.empty() ? 0.0 : *std::max_element(ins.begin(), ins.end());
  const double mean_ins =
      ins.empty() ? 0.0
                  : std::accumulate(ins.begin(), ins.end(), 0.0) / static_cast<double>(ins.size());
  const uint32_t mvfr0 = target.mvfr0();
  const bool sp = ((mvfr0 >> 4) & 0xFu) == 2u, dp = ((mvfr0 >> 8) & 0xFu) == 2u;

  const World& world = flight.world;
  fmt::print(
      "{} | {} | seed {} flight {}: the host's flight software (SIL) and the Cortex-M7 image on "
      "qemu-system-arm -M mps2-an500 (PIL) in lockstep, the host driving the plant\n",
      world.airframe.name, world.scenario.nominal ? "nominal" : world.scenario.name,
      args.world.seed, args.flight_index);
  fmt::print(
      "  emulated FPU: MVFR0 {:#010x} ({}{})\n", mvfr0, sp ? "single" : "no single",
      dp ? " and double precision, FPv5-D16 as on the i.MX RT1062" : ", no double precision");
  PrintAgreement(flight, verdict);
  fmt::print(
      "  instructions per control tick (Update + log formatting and ring, -icount): max {:.0f}, "
      "mean {:.0f}; {:.2f} % and {:.2f} % of the 600 MHz x 10 ms budget (one instruction "
      "per cycle)\n",
      max_ins, mean_ins, 100.0 * max_ins / kBudgetInstructions,
      100.0 * mean_ins / kBudgetInstructions);
  if (args.write_scenario) {
    std::vector<double> seconds;
    for (const double i : ins) seconds.push_back(i / 600e6);
    WriteFileAtomic(*args.write_scenario,
                    ScenarioWithMeasuredTiming(
                        flight, args, seconds,
                        "the Cortex-M7 image's instruction counts at 600 MHz, one per cycle"));
    fmt::print("  wrote {} (the scenario with this timing)\n", *args.write_scenario);
  }
  return verdict.agrees ? 0 : 1;
}

}  // namespace tvc::tuner
