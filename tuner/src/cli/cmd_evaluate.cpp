// tvc-tune evaluate: N Monte Carlo SIL flights of one gains header, with statistics.
//
// The flights are flown in batches of kBatchFlights: each batch's flights are folded into the
// summary in flight order and its rows appended to the flights CSV, then dropped, so the memory
// is the summary's (summary.hpp) and one batch, whatever N. The batches are the same for any
// thread or process count, and so is where --until stops.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/campaign/objective.hpp"
#include "tvc/tuner/campaign/summary.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

namespace {

// Flights per batch: their draws and metrics in flight (about 1.5 MB) stay small against the
// summary of a long run, and a batch is long against a thread's last flight (the threads idle
// for under 0.5 % of a batch at its end).
constexpr int kBatchFlights = 1000;
// --until's flight cap when --flights is not given.
constexpr int kUntilDefaultCap = 100000;

struct UntilRule {
  std::string figure;
  FigureRef ref;
  double half_width = 0.0;
};

UntilRule ParseUntil(const std::string& text) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos)
    throw std::runtime_error("--until: expected FIGURE:HALF_WIDTH (e.g. tilt_p95:0.02), got '" +
                             Excerpt(text) + "'");
  UntilRule rule;
  rule.figure = text.substr(0, colon);
  try {
    rule.ref = ParseFigure(rule.figure);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("--until: ") + e.what());
  }
  const std::string width = text.substr(colon + 1);
  if (!ParseDouble(width, rule.half_width) || !std::isfinite(rule.half_width) ||
      rule.half_width <= 0.0)
    throw std::runtime_error("--until: the half width must be a positive number, got '" +
                             Excerpt(width) + "'");
  return rule;
}

void PrintInterval(const Interval& i) {
  if (i.bounded()) {
    fmt::print(" [{:>8.3f}, {:>8.3f}]", i.lo, i.hi);
  } else {
    fmt::print(" {:>20}", "(too few flights)");
  }
}

void PrintIntervals(const EvaluationSummary& s) {
  fmt::print("  {:<24} {:>21} {:>21} {:>21}\n", "95 % intervals", "mean", "median", "p95");
  for (size_t i = 0; i <= kSummarisedFigures.size(); ++i) {
    const bool landing = i == kSummarisedFigures.size();
    const FigureIntervals fi = s.Intervals(i);
    if (landing && !fi.mean.bounded()) continue;
    fmt::print("  {:<24}", landing ? "landing distance (pad)" : kSummarisedFigures[i].label);
    for (const Interval& iv : {fi.mean, fi.median, fi.p95}) PrintInterval(iv);
    fmt::print("\n");
  }
}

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

  std::optional<UntilRule> until;
  if (args.until) until = ParseUntil(*args.until);
  // A figure the flights cannot give would fly to the cap.
  if (until && !until->ref.objective && until->ref.figure == kSummarisedFigures.size() &&
      stop != "landing")
    throw std::runtime_error("--until: " + until->figure +
                             " needs --stop landing (flights to apogee do not land)");
  const int cap = until && !args.flights_given ? kUntilDefaultCap : args.flights;

  OutputFiles outputs;
  std::optional<size_t> csv_output;
  if (args.flights_csv) csv_output = outputs.AddStreamed(*args.flights_csv);
  FlightsCsvStream csv;
  // The header row at once: a CSV that cannot be written fails before the first flight.
  if (csv_output) outputs.Append(*csv_output, csv.Take());
  EvaluationSummary summary;
  Interval until_interval;
  bool until_reached = false;
  const auto t0 = std::chrono::steady_clock::now();
  for (int first = 0; first < cap && !until_reached; first += kBatchFlights) {
    if (StopRequested()) return 130;
    FlightSet set = MakeFlightSet(world.scenario, args.world.seed, static_cast<uint64_t>(first),
                                  std::min(kBatchFlights, cap - first));
    if (!kinds.empty()) AssignFaults(world.scenario, kinds, set);
    const std::vector<FlightMetrics> flights =
        FlyAll(world.airframe, config, set, options, args.threads);
    for (const FlightMetrics& m : flights) summary.Add(m);
    if (csv_output) {
      csv.Add(set, flights);
      outputs.Append(*csv_output, csv.Take());
    }
    if (until) {
      until_interval = summary.IntervalOf(until->ref);
      until_reached = until_interval.bounded() && until_interval.half_width() <= until->half_width;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Evaluation e = summary.Result();
  const int flown_flights = summary.flights();

  Json report = FlightReport("evaluate", world, flown);
  report["seed"] = args.world.seed;
  report["stop"] = stop;
  if (args.faults) report["faults_forced"] = *args.faults;
  Json objectives = Json::object();
  std::string objectives_line;
  for (ObjectiveKind k : kReportedObjectives) {
    const double score = summary.ObjectiveScore(k);
    objectives[ObjectiveName(k)] = score;
    objectives_line +=
        fmt::format("{}{} {:.4f}", objectives_line.empty() ? "" : ", ", ObjectiveName(k), score);
  }
  report["objectives"] = std::move(objectives);
  report["evaluation"] = EvaluationJson(e);
  const MarginReport margins =
      MarginsAtKeyConditions(world.airframe, world.scenario, config, args.world.step_s);
  report["margins"] = MarginsJson(margins, world.airframe.margin_limits);
  const FaultStatistics& fs = summary.faults();
  if (faulted) report["faults"] = FaultStatisticsJson(fs);
  report["confidence"] = ConfidenceJson(summary);
  if (until) {
    Json u = Json::object();
    u["figure"] = until->figure;
    u["half_width"] = until->half_width;
    u["batch_flights"] = kBatchFlights;
    u["cap_flights"] = cap;
    u["reached"] = until_reached;
    u["flights"] = flown_flights;
    u["lo"] = until_interval.lo;
    u["hi"] = until_interval.hi;
    u["achieved_half_width"] = until_interval.half_width();
    report["until"] = std::move(u);
  }
  report["seconds"] = seconds;
  report["flights_per_s"] = static_cast<double>(flown_flights) / seconds;
  if (args.report) outputs.Add(*args.report, DumpJson(report));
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
  PrintIntervals(summary);
  if (until) {
    fmt::print(
        "  until {} within +-{:g}: {} after {} flights (95 % interval [{:.4f}, {:.4f}], "
        "half width {:.4f})\n",
        until->figure, until->half_width, until_reached ? "reached" : "NOT reached (cap)",
        flown_flights, until_interval.lo, until_interval.hi, until_interval.half_width());
  }
  fmt::print("  failures {} of {} (loss of control {}, non-finite {}, pyro {}, no liftoff {})\n",
             e.failures, e.flights, e.loss_of_control, e.non_finite, e.pyro_faults, e.no_liftoff);
  fmt::print("  objectives (deg, lower is better): {}\n", objectives_line);
  fmt::print("  stability margins (nominal flight, limits {}):\n",
             margins.meets(world.airframe.margin_limits) ? "met" : "NOT met");
  for (const std::string& line : MarginLines(margins)) fmt::print("    {}\n", line);
  if (faulted) PrintFaultStatistics(fs);
  fmt::print("  {:.2f} s, {:.0f} flights/s\n", seconds,
             static_cast<double>(flown_flights) / seconds);
  return 0;
}

}  // namespace tvc::tuner
