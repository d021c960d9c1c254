// Throughput per core of an evaluation and the cost of streaming it.
//   BM_FlightsPerCore/stop: 32 flights of the default scenario as evaluate flies them, on one
//     thread, to apogee (0) and to landing (1); flights per CPU second.
//   BM_FoldAndCsv: what the streamed evaluation adds per flight (the fold into the summary and
//     the flight's CSV row), on 1 000 flights of figures; ns per flight (against about 1.6 ms of
//     CPU for the flight itself).
#include <benchmark/benchmark.h>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/campaign/summary.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/report/report.hpp"

namespace {

using namespace tvc;

void BM_FlightsPerCore(benchmark::State& state) {
  const Airframe a = tuner::LoadAirframe(TVC_DATA_DIR "/airframes/default.toml");
  const Scenario s = tuner::LoadScenario(TVC_DATA_DIR "/scenarios/default.toml");
  const fw::Config c =
      tuner::ConfigFromHeader(tuner::ReadGainsHeader(tuner::ReferenceGainsHeaderPath()));
  const tuner::FlightSet set = tuner::MakeFlightSet(s, 1, 0, 32);
  SilOptions o;
  o.stop = state.range(0) == 0 ? StopAt::kApogee : StopAt::kLanding;
  long flights = 0;
  for (auto _ : state) {
    const std::vector<FlightMetrics> m = tuner::FlyAll(a, c, set, o, 1);
    benchmark::DoNotOptimize(m.data());
    flights += static_cast<long>(m.size());
  }
  state.counters["flights_per_cpu_s"] =
      benchmark::Counter(static_cast<double>(flights), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FlightsPerCore)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_FoldAndCsv(benchmark::State& state) {
  tuner::FlightSet set;
  std::vector<FlightMetrics> flights(1000);
  for (size_t k = 0; k < flights.size(); ++k) {
    set.indices.push_back(k);
    FlightMetrics& m = flights[k];
    m.tilt_rms_deg = 1.0 + 1e-3 * static_cast<double>(k % 97);
    m.tilt_max_deg = 2.0 * m.tilt_rms_deg;
    m.gimbal_saturated_time_s = 1e-2 * static_cast<double>(k % 13);
    m.gimbal_rate_rms_dps = 50.0 + static_cast<double>(k % 7);
    m.drift_at_apogee_m = static_cast<double>(k % 101);
    m.apogee_m = 1100.0 + static_cast<double>(k % 89);
    m.landed = true;
    m.landing_x_m = static_cast<double>(k % 211) - 100.0;
    m.landing_y_m = static_cast<double>(k % 307) - 150.0;
  }
  long folded = 0;
  for (auto _ : state) {
    tuner::EvaluationSummary summary;
    tuner::FlightsCsvStream csv;
    for (const FlightMetrics& m : flights) summary.Add(m);
    csv.Add(set, flights);
    benchmark::DoNotOptimize(csv.Take());
    folded += static_cast<long>(flights.size());
  }
  state.SetItemsProcessed(folded);
}
BENCHMARK(BM_FoldAndCsv)->Unit(benchmark::kMicrosecond);

}  // namespace
