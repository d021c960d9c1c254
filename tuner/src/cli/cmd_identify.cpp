// tvc-tune identify: reads the flight computer's log, identifies the loop's plant
// (identify.hpp), prints a summary, writes the JSON report and, on request, the scenario centred
// on the identified hardware.
#include <fmt/core.h>
#include <glog/logging.h>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/json_writer.hpp"
#include "tvc/tuner/identify/identify.hpp"

namespace tvc::tuner {

namespace fs = std::filesystem;

int RunIdentify(const IdentifyArgs& args) {
  const fs::path airframe_path =
      AirframePathOrDefault(args.airframe ? std::optional<fs::path>(*args.airframe) : std::nullopt);
  const Airframe airframe = LoadAirframe(
      airframe_path, args.sets, args.motor ? std::optional<fs::path>(*args.motor) : std::nullopt);
  const LoggedFlight log = ReadFlightLog(args.log);
  // Ceres reports through glog: its messages on a bad log are not the user's.
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("tvc-tune");
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_FATAL;
  IdentifyResult r;
  try {
    r = IdentifyFlight(airframe, log);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.starts_with(args.log)) throw;
    throw std::runtime_error(args.log + ": " + what);
  }
  // Build every output before writing any.
  const std::string report = DumpJson(IdentifyReportJson(r, args.log, airframe_path.string()));
  std::string scenario;
  if (args.write_scenario) {
    const fs::path base_path = ScenarioPathOrDefault(
        args.scenario ? std::optional<fs::path>(*args.scenario) : std::nullopt);
    const Scenario base = LoadScenario(base_path);
    scenario = IdentifiedScenarioToml(r, airframe, base, ReadFile(base_path), args.log);
    // The written file must load as it is: check a staged copy beside the target first.
    const fs::path target = *args.write_scenario == "-" ? fs::path("stdout-scenario.toml")
                                                        : fs::path(*args.write_scenario);
    OutputFiles check;
    check.Add(fs::path(target).concat(".check"), scenario);
    check.Stage();
    try {
      if (!check.StagedPath(0).empty()) LoadScenario(check.StagedPath(0));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(target.string() +
                               ": the identified scenario does not load: " + e.what());
    }
  }
  if (!args.quiet) {
    fmt::print("identify of {} (window {:.2f}-{:.2f} s, {:.0f} Hz, {} segments)\n", args.log,
               r.t_start_s, r.t_end_s, r.control_rate_hz, r.segments);
    for (const IdentifiedParameter& p : r.parameters) {
      if (!p.fitted) {
        fmt::print("  {:<28} {:>12.6g}  (the firmware's schedule)\n", p.name, p.value);
        continue;
      }
      fmt::print("  {:<28} {:>12.6g} +- {:<10.3g} {}{}\n", p.name, p.value, p.sigma, p.unit,
                 p.nuisance ? "  (nuisance)" : (p.identifiable ? "" : "  NOT IDENTIFIABLE"));
    }
    for (const IdentifyAxis& a : r.axes) {
      fmt::print(
          "  axis {}: residual rms {:.4g} rad/s (gyro noise {:.3g}, lag-one correlation {:.2f}, "
          "{} samples), command {:.3g} deg RMS\n",
          a.name, a.rms, a.noise_sigma, a.lag_one_correlation, a.samples, a.command_rms_deg);
    }
    fmt::print("  {} iterations, {:.3f} s, {}\n", r.iterations, r.solve_time_s,
               r.converged ? "converged" : "NOT converged");
    for (const std::string& n : r.notes) fmt::print("  note: {}\n", n);
  }
  OutputFiles outputs;
  if (args.report) outputs.Add(*args.report, report);
  if (args.write_scenario) outputs.Add(*args.write_scenario, scenario);
  if (!outputs.Commit()) return 130;
  if (args.write_scenario && !args.quiet && *args.write_scenario != "-")
    fmt::print("wrote {}\n", *args.write_scenario);
  return 0;
}

}  // namespace tvc::tuner
