// tvc-tune sim: one SIL flight, written as truth.csv, flight.csv and report.json.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

int RunSim(const SimArgs& args) {
  if (args.reset_trials > 0) return RunResetTrials(args);
  if (args.bench) return RunSimBench(args);
  if (args.write_scenario && !args.pil && !args.hil)
    throw std::runtime_error(
        "--write-scenario: needs --pil or --hil (the target's measured timing)");
  if (args.pil) return RunSimPil(args);
  if (args.hil) return RunSimHil(args);
  const World world = LoadWorld(args.world);
  const FlownHeader flown = LoadFlownHeader(args.gains, world, args.control);
  const fw::Config& config = flown.config;
  SilOptions options = MakeSilOptions(args.world, ParseStop(args.stop));
  options.record_truth = true;
  options.record_log = true;
  const Disturbances draw = SampleDisturbances(world.scenario, args.world.seed, args.flight_index);

  const FlightRecord rec = FlySil(world.airframe, config, draw, options);
  const FlightMetrics& m = rec.metrics;

  Json report = FlightReport("sim", world, flown);
  report["gimbal_limit_deg"] = world.airframe.gimbal.max_angle_deg;
  report["nominal"] = world.scenario.nominal;
  report["seed"] = args.world.seed;
  report["flight"] = args.flight_index;
  report["step_s"] = options.step_s;
  report["disturbances"] = DescribeDisturbances(draw);
  report["hardware"] = HardwareJson(world.airframe, draw);
  // The flight's figures at the top level of the report (apogee_m, tilt_rms_deg, events, ...).
  AddMetricsJson(report, m);
  report["max_roll_rate_radps"] = m.max_roll_rate_radps;  // |w_z| at the control ticks
  const std::string report_text = DumpJson(report);
  const std::string truth_text = TruthCsv(rec.truth);

  // Everything is in memory: publish the three files together.
  const std::filesystem::path out = args.out_dir;
  if (args.out_dir == "-" || args.out_dir.empty())
    throw std::runtime_error("--out '" + args.out_dir + "': expected a directory");
  const std::filesystem::path report_path =
      args.report ? std::filesystem::path(*args.report) : out / "report.json";
  OutputFiles outputs;
  outputs.Add(out / "truth.csv", truth_text, true);
  outputs.Add(out / "flight.csv", rec.log, true);
  outputs.Add(report_path, report_text, !args.report);
  if (!outputs.Commit()) return 130;

  if (!args.quiet) {
    fmt::print("{} | {} | control {}{}\n", world.airframe.name,
               world.scenario.nominal ? "nominal" : world.scenario.name,
               args.control ? "on" : "off", m.failed() ? "  ** FAILED **" : "");
    if (m.no_liftoff) fmt::print("  never left the rail\n");
    fmt::print(
        "  apogee {:.1f} m at {:.2f} s, max speed {:.1f} m/s, burnout speed {:.1f} m/s, rail exit "
        "{:.1f} m/s\n",
        m.apogee_m, m.t_apogee_s, m.max_speed_mps, m.burnout_speed_mps, m.rail_exit_speed_mps);
    fmt::print("  static margin {:.2f} cal at liftoff, {:.2f} cal at burnout\n",
               m.static_margin_liftoff_cal, m.static_margin_burnout_cal);
    fmt::print("  powered ascent: tilt RMS {:.3f} deg, max {:.3f} deg, gimbal saturated {:.1f} %\n",
               m.tilt_rms_deg, m.tilt_max_deg, 100.0 * m.gimbal_saturated_fraction);
    if (m.max_roll_rate_radps >= 0.05)  // below: no roll to speak of (round-off, a slow drift)
      fmt::print("  largest roll rate {:.2f} rad/s ({:.2f} rev/s)\n", m.max_roll_rate_radps,
                 m.max_roll_rate_radps / (2.0 * kPi));
    for (int i = 0; i < m.event_count; ++i) {
      const FlightEvent& e = m.events[static_cast<size_t>(i)];
      // Touchdown is interpolated to z = 0 within rounding: print it as 0.0, not -0.0.
      const double altitude = std::abs(e.altitude_m) < 0.05 ? 0.0 : e.altitude_m;
      fmt::print("  {:>8.2f} s  {:<12} {:8.1f} m\n", e.t_s, e.name, altitude);
    }
    if (m.landed) {
      fmt::print("  landed at {:.1f} m/s after {:.1f} s\n", m.landing_speed_mps, m.flight_time_s);
      fmt::print(
          "  landing point {:.1f} m from the pad at bearing {:.0f} deg ({:+.1f} m East, "
          "{:+.1f} m North)\n",
          std::hypot(m.landing_x_m, m.landing_y_m), BearingDeg(m.landing_x_m, m.landing_y_m),
          m.landing_x_m, m.landing_y_m);
    }
    fmt::print("  wrote {}, {}, {}\n", (out / "truth.csv").string(), (out / "flight.csv").string(),
               report_path.string());
  }
  return m.failed() ? 1 : 0;
}

}  // namespace tvc::tuner
