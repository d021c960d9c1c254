// tvc-tune sim --hil DEVICE: one SIL flight on which the host's flight software and the flight
// software on a board at the other end of a serial line (a Teensy 4.1 running its HIL image on
// USB serial, or firmware/hil on QEMU's UART) run in lockstep exactly as sim --pil does
// (cli/lockstep.hpp), over the framed, numbered, retried link of campaign/hil.hpp. Prints the
// comparison, the line's retries and round-trip times and the board's own time per tick.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <thread>
#include <vector>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/campaign/hil.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/lockstep.hpp"

namespace tvc::tuner {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  return v[mid];
}

}  // namespace

int RunSimHil(const SimArgs& args) {
  LockstepFlight flight = PrepareLockstep(args);
  if (args.hil_pad_s > 0.0) flight.options.pad_time_s = args.hil_pad_s;
  HilOptions hil_options;
  hil_options.timeout_s = 1e-3 * args.hil_timeout_ms;
  hil_options.start_timeout_s = std::max(hil_options.start_timeout_s, hil_options.timeout_s);
  HilTarget target(*args.hil, hil_options);

  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration<double>(1.0 / flight.config.control_rate_hz);
  const Clock::time_point start = Clock::now();
  long tick = 0;
  FlyLockstep(flight, [&](const fw::Inputs& in, fw::PilInternals* k) {
    if (args.hil_realtime) {
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<Clock::duration>(period * static_cast<double>(tick)));
    }
    ++tick;
    return target.Update(in, k);
  });
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  const bool ended = target.Finish();
  const Verdict verdict = Judge(flight.agree, flight.config);

  const fw::HilHello& hello = target.hello();
  const bool sp = ((hello.mvfr0 >> 4) & 0xFu) == 2u, dp = ((hello.mvfr0 >> 8) & 0xFu) == 2u;
  const World& world = flight.world;
  fmt::print(
      "{} | {} | seed {} flight {}: the host's flight software (SIL) and the board on {} (HIL) "
      "in lockstep, the host driving the plant\n",
      world.airframe.name, world.scenario.nominal ? "nominal" : world.scenario.name,
      args.world.seed, args.flight_index, *args.hil);
  fmt::print(
      "  board: FPU MVFR0 {:#010x} ({}{}); its tick counter at {:g} MHz, {:.3g} instructions "
      "per count by its calibration loop\n",
      hello.mvfr0, sp ? "single" : "no single",
      dp ? " and double precision" : ", no double precision", 1e-6 * hello.counter_hz,
      target.instructions_per_count());
  PrintAgreement(flight, verdict);

  // The line: retries, and the round trip of the ticks answered at the first try.
  const std::vector<double>& rtt = target.round_trip_s();
  const std::vector<bool>& retried = target.retried();
  std::vector<double> clean;
  double worst_retried = 0.0;
  long ticks_retried = 0;
  for (size_t i = 0; i < rtt.size(); ++i) {
    if (retried[i]) {
      ++ticks_retried;
      worst_retried = std::max(worst_retried, rtt[i]);
    } else {
      clean.push_back(rtt[i]);
    }
  }
  fmt::print(
      "  line: {} retries ({} ticks sent again, the longest took {:.1f} ms), {} damaged frames "
      "dropped, {} late replies ignored, {} bytes outside frames; timeout {:g} ms; the "
      "session's start sent {} time{}\n",
      target.retries(), ticks_retried, 1e3 * worst_retried, target.dropped_frames(),
      target.stale_replies(), target.outside_bytes(), args.hil_timeout_ms, target.start_tries(),
      target.start_tries() == 1 ? "" : "s");
  if (!clean.empty()) {
    fmt::print(
        "  round trip per tick (request out to reply in, {} ticks answered at the first try): "
        "min {:.3f} ms, median {:.3f} ms, max {:.3f} ms; the flight took {:.1f} s of wall time "
        "for {:.1f} s of flight{}\n",
        clean.size(), 1e3 * *std::min_element(clean.begin(), clean.end()), 1e3 * Median(clean),
        1e3 * *std::max_element(clean.begin(), clean.end()), wall_s,
        static_cast<double>(flight.agree.ticks) / flight.config.control_rate_hz,
        args.hil_realtime ? " (paced in real time)" : "");
  }
  const std::vector<uint32_t>& counts = target.counts();
  if (!counts.empty()) {
    const double per_us = 1e-6 * hello.counter_hz;
    const double max_c = *std::max_element(counts.begin(), counts.end());
    const double mean_c =
        std::accumulate(counts.begin(), counts.end(), 0.0) / static_cast<double>(counts.size());
    const double tick_us = 1e6 / flight.config.control_rate_hz;
    fmt::print(
        "  the board's own time per tick (Update, log ring and outputs, by its counter): max "
        "{:.1f} us, mean {:.1f} us ({:.2f} % and {:.2f} % of the {:.0f} ms tick); {:.0f} and "
        "{:.0f} instructions by its calibration\n",
        max_c / per_us, mean_c / per_us, 100.0 * max_c / per_us / tick_us,
        100.0 * mean_c / per_us / tick_us, 1e-3 * tick_us, max_c * target.instructions_per_count(),
        mean_c * target.instructions_per_count());
  }
  if (ended) {
    const fw::HilEnd& e = target.end();
    fmt::print(
        "  the board's end: {} ticks stepped, {} repeated requests answered from the stored reply "
        "(never stepped again), {} damaged frames dropped\n",
        e.ticks, e.repeats, e.dropped);
  }
  for (const std::string& line : target.board_lines()) fmt::print("  board says: {}\n", line);
  if (args.write_scenario) {
    std::vector<double> seconds;
    for (const uint32_t c : counts) seconds.push_back(static_cast<double>(c) / hello.counter_hz);
    WriteFileAtomic(
        *args.write_scenario,
        ScenarioWithMeasuredTiming(flight, args, seconds, "the board's own counter, per tick"));
    fmt::print("  wrote {} (the scenario with this timing)\n", *args.write_scenario);
  }
  if (!ended)
    std::fprintf(stderr, "tvc-tune: warning: %s: the board did not confirm the session's end\n",
                 args.hil->c_str());
  return verdict.agrees ? 0 : 1;
}

}  // namespace tvc::tuner
