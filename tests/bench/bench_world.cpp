// Cost of the simulated world per tick: one IMU sample, one wind/turbulence step and one gimbal
// actuator step (target: together well under 200 ns), and the parts alone.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>

#include "tvc/core/disturbances.hpp"
#include "tvc/tuner/formats/config_files.hpp"

namespace tvc {
namespace {

Disturbances Draw() {
  return SampleDisturbances(tuner::LoadScenario(TVC_DATA_DIR "/scenarios/default.toml"), 1, 0);
}

ImuTruth Truth(double t) {
  ImuTruth x;
  x.t = t;
  x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * std::sin(t), Eigen::Vector3d::UnitX()));
  x.specific_force_B = Eigen::Vector3d(0.1, -0.2, 25.0);
  x.w_B = Eigen::Vector3d(0.05 * std::cos(t), 0.01, 0.0);
  return x;
}

void BM_ImuSample(benchmark::State& state) {
  const Disturbances d = Draw();
  ImuModel imu = MakeImu(d);
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    ImuTruth x = Truth(0.0);
    x.t = t;
    benchmark::DoNotOptimize(imu.Sample(x));
  }
}
BENCHMARK(BM_ImuSample);

void BM_WindStep(benchmark::State& state) {
  Disturbances d = Draw();
  d.wind.speed_mps = 4.0;
  d.wind.turbulence = true;
  WindField wind = MakeWindField(d);
  double h = 0.0;
  for (auto _ : state) {
    h = h > 900.0 ? 0.0 : h + 0.5;
    wind.Step(0.01, h, 60.0);
    benchmark::DoNotOptimize(wind.wind_W());
  }
}
BENCHMARK(BM_WindStep);

void BM_GimbalStep(benchmark::State& state) {
  GimbalActuator g = MakeGimbalActuator(GimbalParams{}, Draw());
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    g.Command(0.03 * std::sin(t), 0.02);
    g.Step(0.01, t);
    benchmark::DoNotOptimize(g.angle_x_rad());
  }
}
BENCHMARK(BM_GimbalStep);

void BM_WorldTick(benchmark::State& state) {
  Disturbances d = Draw();
  d.wind.speed_mps = 4.0;
  d.wind.turbulence = true;
  ImuModel imu = MakeImu(d);
  WindField wind = MakeWindField(d);
  GimbalActuator g = MakeGimbalActuator(GimbalParams{}, d);
  ImuTruth x = Truth(0.0);
  double t = 0.0;
  double h = 0.0;
  for (auto _ : state) {
    t += 0.01;
    h = h > 900.0 ? 0.0 : h + 0.5;
    x.t = t;
    const ImuReading r = imu.Sample(x);
    wind.Step(0.01, h, 60.0);
    g.Command(-0.01 * r.gyro_B.x(), 0.01 * r.gyro_B.y());
    g.Step(0.01, t);
    benchmark::DoNotOptimize(wind.wind_W());
    benchmark::DoNotOptimize(g.angle_x_rad());
  }
}
BENCHMARK(BM_WorldTick);

}  // namespace
}  // namespace tvc
