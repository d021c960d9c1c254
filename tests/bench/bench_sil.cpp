// Speed of the software-in-the-loop flight and of the Monte Carlo evaluation.
//   BM_SilFlightToApogee: one nominal flight of the default airframe with sensors, flight software
//     and servo in the loop, pad calibration (2.5 s) to the true apogee; CPU time per flight.
//   BM_MonteCarlo/threads: 64 flights of the default scenario as the tuner flies them (pad
//     calibration, then to apogee until the drogue has fired, at most apogee + 2 s), on 1 and 2
//     threads; flights per second of wall time.
#include <benchmark/benchmark.h>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"

namespace {

using namespace tvc;

void BM_SilFlightToApogee(benchmark::State& state) {
  const Airframe a = tuner::LoadAirframe(TVC_DATA_DIR "/airframes/default.toml");
  const fw::Config c =
      tuner::ConfigFromHeader(tuner::ReadGainsHeader(tuner::ReferenceGainsHeaderPath()));
  Scenario s = tuner::LoadScenario(TVC_DATA_DIR "/scenarios/default.toml");
  s.nominal = true;
  const Disturbances d = SampleDisturbances(s, 1, 0);
  SilOptions o;
  o.stop = StopAt::kApogee;
  o.apogee_grace_s = 0.0;
  double simulated = 0.0;
  for (auto _ : state) {
    const FlightRecord r = FlySil(a, c, d, o);
    benchmark::DoNotOptimize(r.metrics.apogee_m);
    simulated += r.metrics.flight_time_s;
  }
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SilFlightToApogee)->Unit(benchmark::kMicrosecond);

void BM_MonteCarlo(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const Airframe a = tuner::LoadAirframe(TVC_DATA_DIR "/airframes/default.toml");
  const Scenario s = tuner::LoadScenario(TVC_DATA_DIR "/scenarios/default.toml");
  const fw::Config c =
      tuner::ConfigFromHeader(tuner::ReadGainsHeader(tuner::ReferenceGainsHeaderPath()));
  const tuner::FlightSet set = tuner::MakeFlightSet(s, 1, 0, 64);
  SilOptions o;
  o.stop = StopAt::kApogee;
  long flights = 0;
  for (auto _ : state) {
    const std::vector<FlightMetrics> m = tuner::FlyAll(a, c, set, o, threads);
    benchmark::DoNotOptimize(m.data());
    flights += static_cast<long>(m.size());
  }
  state.counters["flights_per_s"] =
      benchmark::Counter(static_cast<double>(flights), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarlo)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
