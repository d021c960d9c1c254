// Speed of `tvc-tune fit`: one fit of a SIL flight log of the default airframe to apogee (about
// 21 s at 100 Hz, 3 s of it on the pad), full log and altitude only. The issue asks for under 1 s
// per fit of a 20 s log at 100 Hz; the counters give the log's rows and span and the iterations.
#include <benchmark/benchmark.h>

#include <string>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/fit/fit.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/flight_log.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"

namespace {

using namespace tvc;

// The default airframe flown with C_d 20 % above and v_e 8 % below the file's, sensor noise on.
tuner::LoggedFlight SilLog() {
  const std::string airframe = std::string(TVC_DATA_DIR) + "/airframes/default.toml";
  const Airframe truth =
      tuner::LoadAirframe(airframe, {"aero.cd=0.54", "motor.exhaust_velocity_mps=1646.21"});
  Scenario scenario = tuner::LoadScenario(std::string(TVC_DATA_DIR) + "/scenarios/default.toml");
  scenario.nominal = true;
  const fw::Config config =
      tuner::ConfigFromHeader(tuner::ReadGainsHeader(tuner::ReferenceGainsHeaderPath()));
  SilOptions options;
  options.stop = StopAt::kApogee;
  options.record_log = true;
  const FlightRecord record = FlySil(truth, config, SampleDisturbances(scenario, 4, 0), options);
  return tuner::ParseFlightLog(record.log, "sil");
}

void RunFit(benchmark::State& state, bool use_accel) {
  const tuner::LoggedFlight log = SilLog();
  const Airframe file = tuner::LoadAirframe(std::string(TVC_DATA_DIR) + "/airframes/default.toml");
  tuner::FitOptions options;
  options.use_axial_accel = use_accel;
  int iterations = 0;
  for (auto _ : state) {
    const tuner::FitResult r = tuner::FitFlight(file, log, options);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.parameters.data());
  }
  state.counters["log_rows"] = static_cast<double>(log.time_s.size());
  state.counters["log_span_s"] = log.time_s.back() - log.time_s.front();
  state.counters["ceres_iterations"] = iterations;
}

void BM_FitSilLogFull(benchmark::State& state) { RunFit(state, true); }
void BM_FitSilLogAltitudeOnly(benchmark::State& state) { RunFit(state, false); }

BENCHMARK(BM_FitSilLogFull)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitSilLogAltitudeOnly)->Unit(benchmark::kMillisecond);

}  // namespace
