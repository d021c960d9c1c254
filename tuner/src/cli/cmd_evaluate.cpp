// tvc-tune evaluate: N Monte Carlo SIL flights of one gains header, with statistics.
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/campaign/objective.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

namespace {
void PrintStat(const char* name, const Stat& s, const char* unit) {
  fmt::print("  {:<24} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f}  {}\n", name, s.mean, s.median, s.p95,
             s.max, unit);
}
void PrintOutcomes(const std::string& name, const FaultOutcomes& o) {
  if (o.flights == 0) return;
  auto d = [](const std::array<int, 5>& a, Deployment k) { return a[static_cast<size_t>(k)]; };
  fmt::print("  {:<16} {:>7} | {:>5} {:>5} {:>5} {:>6} | {:>5} {:>5} {:>5} {:>6} | {:>5} {:>4}\n",
             name, o.flights, d(o.drogue, Deployment::kOnTime), d(o.drogue, Deployment::kEarly),
             d(o.drogue, Deployment::kLate), d(o.drogue, Deployment::kMissed),
             d(o.main, Deployment::kOnTime), d(o.main, Deployment::kEarly),
             d(o.main, Deployment::kLate), d(o.main, Deployment::kMissed), o.loss_of_control,
             o.pyro_on_pad);
}

void PrintFaultStatistics(const FaultStatistics& fs) {
  fmt::print("  {:<16} {:>7} | {:^24} | {:^24} | {:>5} {:>4}\n", "faults", "flights", "drogue",
             "main", "loss", "pad");
  fmt::print("  {:<16} {:>7} | {:>5} {:>5} {:>5} {:>6} | {:>5} {:>5} {:>5} {:>6} | {:>5} {:>4}\n",
             "", "", "ok", "early", "late", "missed", "ok", "early", "late", "missed", "ctrl",
             "pyro");
  for (int k = 0; k < kFaultKindCount; ++k)
    PrintOutcomes(FaultName(static_cast<FaultKind>(k)), fs.kinds[static_cast<size_t>(k)]);
  PrintOutcomes("baro only", fs.baro_only);
  PrintOutcomes("imu only", fs.imu_only);
  PrintOutcomes("any fault", fs.faulted);
  PrintOutcomes("no fault", fs.clean);
}

}  // namespace

int RunEvaluate(const EvaluateArgs& args) {
  if (args.flights <= 0) throw std::runtime_error("--flights must be at least 1");
  const World world = LoadWorld(args.world);
  const FlownHeader flown = LoadFlownHeader(args.gains, world, args.control);
  const fw::Config& config = flown.config;
  std::vector<FaultKind> kinds;
  if (args.faults) kinds = ParseFaultKinds(*args.faults);
  const bool faulted = !kinds.empty() || world.scenario.faults.any();
  const std::string stop = args.stop.value_or(faulted ? "landing" : "apogee");
  const SilOptions options = MakeSilOptions(args.world, ParseStop(stop));

  const auto t0 = std::chrono::steady_clock::now();
  FlightSet set = MakeFlightSet(world.scenario, args.world.seed, 0, args.flights);
  if (!kinds.empty()) AssignFaults(world.scenario, kinds, set);
  const std::vector<FlightMetrics> flights =
      FlyAll(world.airframe, config, set, options, args.threads);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Evaluation e = Evaluate(flights);

  Json report = FlightReport("evaluate", world, flown);
  report["seed"] = args.world.seed;
  report["stop"] = stop;
  if (args.faults) report["faults_forced"] = *args.faults;
  Json objectives = Json::object();
  std::string objectives_line;
  for (ObjectiveKind k : {ObjectiveKind::kTiltRms, ObjectiveKind::kTiltMax, ObjectiveKind::kTiltP95,
                          ObjectiveKind::kTiltEffort}) {
    Objective o;
    o.kind = k;
    const double score = Score(o, flights);
    objectives[ObjectiveName(k)] = score;
    objectives_line +=
        fmt::format("{}{} {:.4f}", objectives_line.empty() ? "" : ", ", ObjectiveName(k), score);
  }
  report["objectives"] = std::move(objectives);
  report["evaluation"] = EvaluationJson(e);
  const MarginReport margins =
      MarginsAtKeyConditions(world.airframe, world.scenario, config, args.world.step_s);
  report["margins"] = MarginsJson(margins, world.airframe.margin_limits);
  const FaultStatistics fs = SummariseFaults(flights);
  if (faulted) report["faults"] = FaultStatisticsJson(fs);
  report["seconds"] = seconds;
  report["flights_per_s"] = static_cast<double>(args.flights) / seconds;
  const std::string report_text = DumpJson(report);
  const std::string csv_text = args.flights_csv ? FlightsCsv(set, flights) : std::string();
  OutputFiles outputs;
  if (args.report) outputs.Add(*args.report, report_text);
  if (args.flights_csv) outputs.Add(*args.flights_csv, csv_text);
  if (!outputs.Commit()) return 130;

  fmt::print(
      "{} flights of {} | {} | gains {} (Kp {:.4g}, Ki {:.4g}, Kd {:.4g}, cutoff {:.4g} Hz)\n",
      e.flights, world.airframe.name, world.scenario.nominal ? "nominal" : world.scenario.name,
      flown.path, config.kp_per_s2, config.ki_per_s3, config.kd_per_s, config.cutoff_hz);
  fmt::print("  {:<24} {:>9} {:>9} {:>9} {:>9}\n", "", "mean", "median", "p95", "max");
  for (const SummarisedFigure& f : kSummarisedFigures) PrintStat(f.label, e.*f.stat, f.unit);
  const LandingDispersion& l = e.landing;
  if (l.count > 0) {
    PrintStat("landing distance (pad)", l.distance_m, "m");
    fmt::print(
        "  landing: {} landed, mean {:+.1f} m East {:+.1f} m North ({:.1f} m at bearing "
        "{:.0f} deg)\n",
        l.count, l.mean_x_m, l.mean_y_m, std::hypot(l.mean_x_m, l.mean_y_m),
        BearingDeg(l.mean_x_m, l.mean_y_m));
    for (int k = 1; k <= 3; ++k) {
      fmt::print(
          "    {}-sigma ellipse: semi-axes {:.1f} x {:.1f} m, major axis at {:.0f} deg, "
          "{:.1f} % of landings inside (normal: {:.1f} %)\n",
          k, k * l.major_sigma_m, k * l.minor_sigma_m, l.azimuth_deg,
          100.0 * l.inside_fraction[static_cast<size_t>(k - 1)],
          100.0 * (1.0 - std::exp(-0.5 * k * k)));
    }
  } else if (stop == "landing") {
    fmt::print("  landing: no flight landed\n");
  }
  fmt::print("  failures {} of {} (loss of control {}, non-finite {}, pyro {}, no liftoff {})\n",
             e.failures, e.flights, e.loss_of_control, e.non_finite, e.pyro_faults, e.no_liftoff);
  fmt::print("  objectives (deg, lower is better): {}\n", objectives_line);
  fmt::print("  stability margins (nominal flight, limits {}):\n",
             margins.meets(world.airframe.margin_limits) ? "met" : "NOT met");
  for (const std::string& line : MarginLines(margins)) fmt::print("    {}\n", line);
  if (faulted) PrintFaultStatistics(fs);
  fmt::print("  {:.2f} s, {:.0f} flights/s\n", seconds,
             static_cast<double>(args.flights) / seconds);
  return 0;
}

}  // namespace tvc::tuner
