// RunBench: the console's bench sequence through the firmware, the gimbal and the IMU on it
// (bench_sil.hpp).
#include "tvc/core/bench_sil.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "firmware_imu.hpp"
#include "tvc/core/gimbal_actuator.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/sensors.hpp"
#include "tvc/fw/console.hpp"
#include "tvc/fw/flight_computer.hpp"

namespace tvc {

namespace {

// The console's hardware on the bench: nothing printed, no pyro, no SD card to list.
class BenchHardware final : public fw::ConsoleHardware {
 public:
  void Print(const char*) override {}
  void ReadSensors(fw::ImuSample* imu, fw::BaroSample* baro) override {
    *imu = fw::ImuSample{};
    *baro = fw::BaroSample{};
  }
  bool PyroContinuity(int) override { return false; }
  void ListLogs() override {}
  bool DumpLog(uint32_t) override { return false; }
  void SaveServoSettings(const fw::ServoSettings&) override {}
  void PrintHardwareStatus() override {}
};

class StringSink final : public fw::LogSink {
 public:
  explicit StringSink(std::string& out) : out_(out) {}
  void Write(const char* data, size_t n) override { out_.append(data, n); }

 private:
  std::string& out_;
};

// The ring's attitude and body rate for gimbal angles (x, y) and their rates.
ImuTruth RingTruth(double t, double x, double y, double x_rate, double y_rate) {
  ImuTruth truth;
  truth.t = t;
  truth.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(x, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(y, Eigen::Vector3d::UnitY()));
  truth.specific_force_B = truth.q_WB.conjugate() * Eigen::Vector3d(0.0, 0.0, kG0);
  truth.w_B = Eigen::Vector3d(std::cos(y) * x_rate, y_rate, std::sin(y) * x_rate);
  return truth;
}

}  // namespace

BenchRecord RunBench(const Airframe& airframe, const fw::Config& config, const Disturbances& d,
                     const BenchOptions& options) {
  if (!(options.pad_s >= 0.0) || !(options.tail_s >= 0.0))
    throw std::runtime_error("bench: pad_s and tail_s must be >= 0");
  BenchRecord rec;
  StringSink sink(rec.log);
  fw::FlightComputer fc(config);
  BenchHardware hw;
  fw::ServoSettings servo;
  fw::Console console(hw, fc, servo);
  ImuModel imu = MakeImu(d);
  Barometer baro = MakeBarometer(d, airframe.site.elevation_m);
  GimbalActuator gimbal = MakeGimbalActuator(airframe.gimbal, d);

  const double tick = 1.0 / static_cast<double>(config.control_rate_hz);
  constexpr int kSubsteps = 10;
  const double h = tick / kSubsteps;
  const long start_tick = std::lround(options.pad_s / tick);
  long end_tick = -1;
  std::array<double, 2> rate{0.0, 0.0};
  const double limit = config.max_gimbal_rad;
  for (long k = 0; end_tick < 0 || k <= end_tick; ++k) {
    const double t = static_cast<double>(k) * tick;
    const auto now_us = static_cast<uint32_t>(std::llround(t * 1e6));
    if (k == start_tick)
      console.Execute(options.mode == BenchMode::kStep ? "step" : "sweep", now_us);
    const ImuTruth truth =
        RingTruth(t, gimbal.angle_x_rad(), gimbal.angle_y_rad(), rate[0], rate[1]);
    const ImuReading imu_r = imu.Sample(truth, t);
    const BaroReading baro_r = baro.Sample(t, 0.0, 0.0);
    fw::Inputs in{};
    in.time_us = now_us;
    in.imu = ToFirmware(imu_r);
    in.baro = {static_cast<float>(baro_r.altitude_m), baro_r.fresh, baro_r.valid};
    float bx = 0.0f, by = 0.0f;
    const bool bench = console.BenchGimbal(now_us, &bx, &by);
    fc.SetBenchCommand(bench && console.BenchRecording(), bx, by);
    const fw::Outputs out = fc.Update(in, &sink);
    if (out.state != fw::FlightState::kInitial)
      throw std::runtime_error("bench: the flight computer left the pad state on the bench");
    const float x = bench ? bx : out.gimbal_x_rad, y = bench ? by : out.gimbal_y_rad;
    gimbal.Command(fw::ServoAngle(servo, 0, x, static_cast<float>(limit)),
                   fw::ServoAngle(servo, 1, y, static_cast<float>(limit)), t);
    for (int j = 0; j < kSubsteps; ++j) {
      const std::array<double, 2> before = gimbal.angles_rad();
      gimbal.Step(h, t + j * h);
      rate = {(gimbal.angle_x_rad() - before[0]) / h, (gimbal.angle_y_rad() - before[1]) / h};
    }
    if (k > start_tick && end_tick < 0 && !console.BenchRecording())
      end_tick = k + std::lround(options.tail_s / tick);
  }
  rec.duration_s = static_cast<double>(end_tick) * tick;
  return rec;
}

}  // namespace tvc
