// tvc-tune preflight: the go/no-go checklist before a header's image goes onto a board
// (cli/preflight.hpp has the checks). Prints one line per check, what to run for each FAIL, and
// GO (exit 0) or NO-GO (exit 3); --report writes the same as JSON.
#include <fmt/format.h>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/preflight.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/gains.hpp"

namespace tvc::tuner {

int RunPreflight(const PreflightArgs& args) {
  if (args.flights <= 0) throw std::runtime_error("--flights must be at least 1");
  PreflightInputs in;
  in.world = LoadWorld(args.world);
  in.gains_path = args.gains ? *args.gains : DefaultGainsHeaderPath();
  in.image = args.image;
  in.robustness_report = args.robustness_report;
  in.against = args.against;
  in.flights = args.flights;
  in.seed = args.world.seed;
  in.threads = args.threads;
  in.sil = MakeSilOptions(args.world, StopAt::kApogee);
  in.step_s = args.world.step_s;
  const PreflightResult r = Preflight(in);

  if (args.report) {
    OutputFiles outputs;
    outputs.Add(*args.report, DumpJson(PreflightReportJson(in, r)));
    if (!outputs.Commit()) return 130;
  }
  fmt::print("preflight of {} (header hash {})\n", in.gains_path, r.header_hash);
  fmt::print("  for {} on {}{}\n", in.world.airframe_path, in.world.scenario_path,
             in.image ? ", image " + *in.image : std::string());
  int failed = 0, warned = 0;
  std::string failed_names;
  for (const PreflightCheck& c : r.checks) {
    fmt::print("  {}  {:<10}  {}\n", CheckStatusName(c.status), c.name, c.summary);
    for (const std::string& d : c.details) fmt::print("{:18}{}\n", "", d);
    if (c.status == CheckStatus::kFail) {
      fmt::print("{:18}fix: {}\n", "", c.fix);
      ++failed;
      failed_names += (failed_names.empty() ? "" : ", ") + c.name;
    }
    if (c.status == CheckStatus::kWarn) ++warned;
  }
  if (r.go()) {
    fmt::print("GO: {} checks passed, {} with a warning; {:.1f} s\n", r.checks.size() - warned,
               warned, r.seconds);
    return 0;
  }
  fmt::print("NO-GO: {} of {} checks failed ({}); {:.1f} s\n", failed, r.checks.size(),
             failed_names, r.seconds);
  return 3;
}

}  // namespace tvc::tuner
