// Speed of the default tuning run (`tvc-tune --objective tilt_rms` on the default airframe and
// scenario, from the hand-chosen reference header, margins enforced): wall time per run and the
// SIL flights flown per second of wall time (training and validation), on 1 and 2 threads.
#include <benchmark/benchmark.h>

#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/tune/optimize.hpp"

namespace {

using namespace tvc;

void BM_DefaultTuning(benchmark::State& state) {
  const Airframe a = tuner::LoadAirframe(TVC_DATA_DIR "/airframes/default.toml");
  const Scenario s = tuner::LoadScenario(TVC_DATA_DIR "/scenarios/default.toml");
  const tuner::Gains start =
      tuner::GainsFromHeader(tuner::ReadGainsHeader(tuner::ReferenceGainsHeaderPath()));
  tuner::TuneOptions o;  // the CLI's defaults
  o.objective.kind = tuner::ObjectiveKind::kTiltRms;
  o.threads = static_cast<int>(state.range(0));
  o.bounds = s.tuning ? *s.tuning : a.tuning;
  o.margin_limits = a.margin_limits;
  o.sil.stop = StopAt::kApogee;
  double flights = 0.0;
  int evaluations = 0;
  for (auto _ : state) {
    const tuner::TuneResult r = tuner::Tune(a, s, start, o, nullptr, {});
    benchmark::DoNotOptimize(r.best_validation);
    flights += static_cast<double>(r.flights_flown) + 2.0 * o.validation_flights;
    evaluations = r.evaluations;
  }
  state.counters["flights_per_s"] = benchmark::Counter(flights, benchmark::Counter::kIsRate);
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_DefaultTuning)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
