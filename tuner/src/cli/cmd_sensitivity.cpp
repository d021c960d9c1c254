// tvc-tune sensitivity: which of the scenario's draws drives the tilt, the gimbal's saturation
// and the landing distance, ranked by first-order variance share (campaign/sensitivity.hpp) over
// the flights of one Monte Carlo run (the flights evaluate flies with the same seed).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/campaign/sensitivity.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

namespace {

// Flights per batch, as evaluate flies them: only the draws' scalars and the figures are kept.
constexpr int kBatchFlights = 1000;
// Enough flights for bins of about 15 and a stable bootstrap.
constexpr int kMinFlights = 200;

struct RankedFigure {
  const char* key;
  const char* label;
  const char* unit;
  // The figure of a flight; NaN where it has none.
  double (*of)(const FlightMetrics& m);
};

constexpr RankedFigure kRankedFigures[] = {
    {"tilt_rms_deg", "tilt RMS (powered)", "deg",
     [](const FlightMetrics& m) { return m.finite ? m.tilt_rms_deg : std::nan(""); }},
    {"gimbal_saturated_time_s", "gimbal saturated", "s",
     [](const FlightMetrics& m) { return m.finite ? m.gimbal_saturated_time_s : std::nan(""); }},
    {"landing_distance_m", "landing distance (pad)", "m",
     [](const FlightMetrics& m) {
       return LandedForDispersion(m) ? std::hypot(m.landing_x_m, m.landing_y_m) : std::nan("");
     }},
};

}  // namespace

int RunSensitivity(const SensitivityArgs& args) {
  if (args.flights < kMinFlights)
    throw std::runtime_error(fmt::format("--flights must be at least {}", kMinFlights));
  if (args.resamples < 2) throw std::runtime_error("--resamples must be at least 2");
  const World world = LoadWorld(args.world);
  const FlownHeader flown = LoadFlownHeader(args.gains, world, true);
  const SilOptions options = MakeSilOptions(args.world, ParseStop(args.stop));
  const std::vector<DrawnInput>& inputs = DrawnInputs();

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<double>> drawn(inputs.size());
  std::vector<std::vector<double>> figures(std::size(kRankedFigures));
  for (int first = 0; first < args.flights; first += kBatchFlights) {
    if (StopRequested()) return 130;
    const FlightSet set =
        MakeFlightSet(world.scenario, args.world.seed, static_cast<uint64_t>(first),
                      std::min(kBatchFlights, args.flights - first));
    const std::vector<FlightMetrics> flights =
        FlyAll(world.airframe, flown.config, set, options, args.threads);
    for (size_t k = 0; k < flights.size(); ++k) {
      for (size_t i = 0; i < inputs.size(); ++i) drawn[i].push_back(inputs[i].value(set.draws[k]));
      for (size_t f = 0; f < std::size(kRankedFigures); ++f)
        figures[f].push_back(kRankedFigures[f].of(flights[k]));
    }
  }
  const double fly_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  SensitivityOptions so;
  so.resamples = args.resamples;
  so.seed = args.world.seed;
  so.threads = args.threads;
  std::vector<FigureSensitivity> ranked;
  for (size_t f = 0; f < std::size(kRankedFigures); ++f) {
    // The flights where the figure exists, and the draws of those flights.
    std::vector<double> y;
    std::vector<std::vector<double>> x(inputs.size());
    for (size_t k = 0; k < figures[f].size(); ++k) {
      if (!std::isfinite(figures[f][k])) continue;
      y.push_back(figures[f][k]);
      for (size_t i = 0; i < inputs.size(); ++i) x[i].push_back(drawn[i][k]);
    }
    FigureSensitivity fs;
    fs.key = kRankedFigures[f].key;
    fs.label = kRankedFigures[f].label;
    fs.unit = kRankedFigures[f].unit;
    fs.flights = y.size();
    if (y.size() < static_cast<size_t>(kMinFlights)) continue;  // e.g. no landing at --stop apogee
    double sum = 0.0, ss = 0.0;
    for (double v : y) sum += v;
    fs.mean = sum / static_cast<double>(y.size());
    for (double v : y) ss += (v - fs.mean) * (v - fs.mean);
    fs.sd = std::sqrt(ss / static_cast<double>(y.size() - 1));
    fs.ranked = RankInputs(x, y, so);
    ranked.push_back(std::move(fs));
  }

  Json report = FlightReport("sensitivity", world, flown);
  report["seed"] = args.world.seed;
  report["stop"] = args.stop;
  report["flights"] = args.flights;
  report["bins"] = SensitivityBins(static_cast<size_t>(args.flights));
  report["resamples"] = args.resamples;
  report["method"] =
      "first-order index S = Var(E[Y|X]) / Var(Y) by binned conditional means (equal-count "
      "bins, sampling noise removed), sigma by bootstrap over the flights";
  report["figures"] = SensitivityJson(ranked);
  report["fly_seconds"] = fly_seconds;
  OutputFiles outputs;
  if (args.report) outputs.Add(*args.report, DumpJson(report));
  if (args.csv) outputs.Add(*args.csv, SensitivityCsv(ranked));
  if (!outputs.Commit()) return 130;

  fmt::print("sensitivity over {} flights of {} | {} | gains {}\n", args.flights,
             world.airframe.name, world.scenario.nominal ? "nominal" : world.scenario.name,
             flown.path);
  for (const FigureSensitivity& fs : ranked) {
    double total = 0.0;
    for (const InputIndex& s : fs.ranked) total += s.index;
    fmt::print(
        "  {} ({} flights, mean {:.3f} {}, sd {:.3f}); first-order share of the variance, "
        "+- 1 sigma:\n",
        fs.label, fs.flights, fs.mean, fs.unit, fs.sd);
    for (size_t r = 0; r < fs.ranked.size() && r < 8; ++r) {
      const InputIndex& s = fs.ranked[r];
      fmt::print("    {:>2}. {:<22} {:>6.1f} % +- {:>4.1f}\n", r + 1, inputs[s.input].name,
                 100.0 * s.index, 100.0 * s.sigma);
    }
    fmt::print(
        "    (sum over the {} inputs: {:.1f} %; the rest: interactions and the flight's "
        "random processes, sensor noise, turbulence, loop jitter)\n",
        fs.ranked.size(), 100.0 * total);
  }
  fmt::print("  {:.1f} s of flights\n", fly_seconds);
  return 0;
}

}  // namespace tvc::tuner
