// tvc-tune sim --reset-trials N: N flights of the scenario (flight indices 0..N-1, each its own
// disturbance draw), each flown twice: once as it is, to learn its length, and once with the
// flight computer reset at a tick drawn uniformly over that length (pad included; the draw from
// the seed, so the run repeats exactly). Counted by the state the reset hit and by outcome:
//   early drogue   the drogue before the true apogee - 1.5 s (the contract's limit)
//   missed         no drogue, or no main, by the landing
//   late drogue    after the true apogee + 2 s (deployed, but later than the SIL judges good)
//   pyro on pad
// Exit 1 if any flight fired early, missed a deployment or fired on the pad.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"

namespace tvc::tuner {
namespace {

double FirstEvent(const FlightMetrics& m, const char* name) {
  for (int i = 0; i < m.event_count; ++i)
    if (std::strcmp(m.events[static_cast<size_t>(i)].name, name) == 0)
      return m.events[static_cast<size_t>(i)].t_s;
  return -1.0;
}

// The flight computer's state when the reset hit: the last state event before "RESET".
int StateAtReset(const FlightMetrics& m) {
  int state = 0;
  for (int i = 0; i < m.event_count; ++i) {
    const char* name = m.events[static_cast<size_t>(i)].name;
    if (std::strcmp(name, "RESET") == 0) return state;
    for (int s = 0; s <= static_cast<int>(fw::FlightState::kGround); ++s)
      if (std::strcmp(name, fw::StateName(static_cast<fw::FlightState>(s))) == 0) state = s;
  }
  return state;
}

}  // namespace

int RunResetTrials(const SimArgs& args) {
  const World world = LoadWorld(args.world);
  const fw::Config config = LoadFlownConfig(args.gains, args.control);
  SilOptions options = MakeSilOptions(args.world, StopAt::kLanding);
  std::mt19937_64 rng(args.world.seed ^ 0x5245534554ull);  // "RESET"

  constexpr int kStates = static_cast<int>(fw::FlightState::kGround) + 1;
  std::array<int, kStates> by_state{};
  int ok = 0, early = 0, missed_drogue = 0, missed_main = 0, late = 0, on_pad = 0, ref_failed = 0;
  double latest_drogue_s = -1e9;
  for (int i = 0; i < args.reset_trials; ++i) {
    const Disturbances draw =
        SampleDisturbances(world.scenario, args.world.seed, static_cast<uint64_t>(i));
    SilOptions o = options;
    const FlightRecord ref = FlySil(world.airframe, config, draw, o);
    if (ref.metrics.pyro_fault) ++ref_failed;  // the flight fails without a reset too
    const double pad_s = PadTime(config, draw, o);
    const long ticks = std::lround((pad_s + ref.metrics.flight_time_s) * 100.0);
    o.test.reset_at_tick = std::uniform_int_distribution<long>(0, ticks - 1)(rng);
    const FlightRecord r = FlySil(world.airframe, config, draw, o);
    const FlightMetrics& m = r.metrics;
    ++by_state[static_cast<size_t>(StateAtReset(m))];
    const double drogue = FirstEvent(m, "PYRO_DROGUE");
    const double main = FirstEvent(m, "PYRO_MAIN");
    const bool e = drogue >= 0.0 && drogue < m.t_apogee_s - o.drogue_early_s;
    const bool md = drogue < 0.0;
    const bool mm = main < 0.0;
    const bool l = drogue >= 0.0 && drogue > m.t_apogee_s + o.drogue_late_s;
    // The pad check of the SIL (a pyro while the rocket sits on the pad) is in pyro_fault; the
    // other parts of it are counted above.
    const bool pad = m.pyro_fault && !e && !md && !mm && !l;
    early += e;
    missed_drogue += md;
    missed_main += mm;
    late += l;
    on_pad += pad;
    ok += !e && !md && !mm && !l && !pad;
    if (drogue >= 0.0) latest_drogue_s = std::max(latest_drogue_s, drogue - m.t_apogee_s);
  }
  fmt::print(
      "{} | {} | {} flights, each with a reset of the flight computer at a random tick "
      "(down {:.2f} s), seed {}\n",
      world.airframe.name, world.scenario.nominal ? "nominal" : world.scenario.name,
      args.reset_trials, options.test.reset_down_s, args.world.seed);
  fmt::print("  reset hit:");
  for (int s = 0; s < kStates; ++s)
    fmt::print(" {} {}", fw::StateName(static_cast<fw::FlightState>(s)),
               by_state[static_cast<size_t>(s)]);
  fmt::print("\n");
  fmt::print(
      "  outcomes: nominal {}, drogue early (before apogee - {:.1f} s) {}, drogue missed {}, "
      "main missed {}, drogue late (after apogee + {:.1f} s) {}, pyro on the pad {}\n",
      ok, options.drogue_early_s, early, missed_drogue, missed_main, options.drogue_late_s, late,
      on_pad);
  fmt::print("  latest drogue {:.2f} s after the true apogee; flights failing without a reset {}\n",
             latest_drogue_s, ref_failed);
  return early + missed_drogue + missed_main + on_pad > 0 ? 1 : 0;
}

}  // namespace tvc::tuner
