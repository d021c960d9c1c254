// Cost of one flight-computer tick (FlightComputer::Update) on the host.
//   BM_FlightComputerTick/log: a scripted vertical flight, 2 s on the pad, a 7 g boost with the
//     accelerometer clipped at 4 g for 1.5 s, a 40 N sustain to 8 s, then coast; 1200 ticks per
//     iteration through a fresh FlightComputer (its construction included, about one tick's
//     worth); log 0: no sink, log 1: every row formatted into a sink that drops it.
//   Time per tick = the reported time / 1200 (items_per_second counts ticks).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "tvc/fw/config.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/units.hpp"

namespace {

using namespace tvc::fw;

class DropSink : public LogSink {
 public:
  void Write(const char* data, size_t n) override {
    benchmark::DoNotOptimize(data);
    bytes += n;
  }
  size_t bytes = 0;
};

std::vector<Inputs> ScriptedFlight() {
  constexpr int kTicks = 1200;
  constexpr double kG = tvc::units::kG0, kMass = 2.387, kPad = 2.0;
  std::vector<Inputs> out;
  double h = 0.0, v = 0.0;
  for (int k = 0; k < kTicks; ++k) {
    const double t = 0.01 * k - kPad;  // since ignition
    const double thrust = t < 0.0 ? 0.0 : (t < 1.5 ? 165.0 : (t < 8.0 ? 40.0 : 0.0));
    const double drag = 0.5 * 1.225 * v * std::fabs(v) * 0.45 * 0.00456;
    double a = t < 0.0 ? 0.0 : (thrust - drag) / kMass - kG;
    if (h <= 0.0 && a < 0.0) a = 0.0;
    v += a * 0.01;
    h += v * 0.01;
    // A small coning motion so the attitude and controller paths do real work.
    const double wx = 0.02 * std::sin(3.0 * t), wy = 0.02 * std::cos(2.0 * t);
    const double f = std::fmin(a + kG, 4.0 * kG);
    Inputs in{};
    in.time_us = static_cast<uint32_t>(k) * 10000u;
    in.imu = {{0.05f, -0.03f, static_cast<float>(f)},
              {0.05f, -0.03f, static_cast<float>(f - kG)},
              {static_cast<float>(wx), static_cast<float>(wy), 0.01f},
              {1.0f, 0.0f, 0.0f, 0.0f},
              true};
    in.baro = {static_cast<float>(100.0 + h), k % 2 == 0, true};
    out.push_back(in);
  }
  return out;
}

void BM_FlightComputerTick(benchmark::State& state) {
  const Config c = DefaultConfig();
  const std::vector<Inputs> flight = ScriptedFlight();
  DropSink sink;
  LogSink* log = state.range(0) != 0 ? &sink : nullptr;
  for (auto _ : state) {
    FlightComputer fc(c);
    for (const Inputs& in : flight) {
      const Outputs out = fc.Update(in, log);
      benchmark::DoNotOptimize(out);
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(flight.size()));
}
BENCHMARK(BM_FlightComputerTick)->ArgName("log")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
