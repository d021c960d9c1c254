// tvc-tune sim --bench step|sweep: the console's bench sequence on the host, the IMU on the
// gimbal's ring (core bench_sil.hpp), written as bench.csv and report.json with the drawn hardware.
#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

#include "tvc/core/bench_sil.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

int RunSimBench(const SimArgs& args) {
  if (args.pil || args.hil || args.write_scenario)
    throw std::runtime_error("--bench: not with --pil, --hil or --write-scenario");
  const World world = LoadWorld(args.world);
  const FlownHeader flown = LoadFlownHeader(args.gains, world, true);
  const Disturbances draw = SampleDisturbances(world.scenario, args.world.seed, args.flight_index);
  BenchOptions options;
  options.mode = *args.bench == "sweep" ? BenchMode::kSweep : BenchMode::kStep;
  const BenchRecord rec = RunBench(world.airframe, flown.config, draw, options);

  Json report = FlightReport("sim", world, flown);
  report["bench"] = *args.bench;
  report["seed"] = args.world.seed;
  report["flight"] = args.flight_index;
  report["duration_s"] = rec.duration_s;
  report["disturbances"] = DescribeDisturbances(draw);
  report["hardware"] = HardwareJson(world.airframe, draw);
  const std::string report_text = DumpJson(report);

  if (args.out_dir == "-" || args.out_dir.empty())
    throw std::runtime_error("--out '" + args.out_dir + "': expected a directory");
  const std::filesystem::path out = args.out_dir;
  const std::filesystem::path report_path =
      args.report ? std::filesystem::path(*args.report) : out / "report.json";
  OutputFiles outputs;
  outputs.Add(out / "bench.csv", rec.log, true);
  outputs.Add(report_path, report_text, !args.report);
  if (!outputs.Commit()) return 130;
  if (!args.quiet) {
    fmt::print("{} | bench {} | {:.1f} s logged to {}\n", world.airframe.name, *args.bench,
               rec.duration_s, (out / "bench.csv").string());
  }
  return 0;
}

}  // namespace tvc::tuner
