#include "tvc/core/faults.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tvc/core/math.hpp"

namespace tvc {
namespace {

constexpr const char* kNames[kFaultKindCount] = {
    "baro_dropout", "baro_stuck",   "baro_spike",  "imu_freeze",  "imu_saturation",
    "imu_nan",      "imu_reset",    "i2c_failure", "servo_stuck", "servo_slow",
    "fc_reset",     "loop_overrun", "sd_failure",
};

// Sub-stream tags inside a kind's stream. Never renumber.
enum class Tag : uint64_t { kOccurs = 1, kOnset, kDuration, kAxis, kSigns, kTicks, kResetPoint };

void CheckRange(const std::array<double, 2>& r, const char* kind, const char* what) {
  if (!std::isfinite(r[0]) || !std::isfinite(r[1]) || r[1] < r[0]) {
    throw std::runtime_error(std::string("faults.") + kind + "_" + what +
                             ": expected finite [lo, hi] with lo <= hi");
  }
}

FaultWindow DrawWindow(const FaultSpec& spec, const Rng& kind_rng, FaultKind kind) {
  const char* name = FaultName(kind);
  CheckRange(spec.onset_s, name, "onset_s");
  CheckRange(spec.duration_s, name, "duration_s");
  FaultWindow w;
  w.onset_s =
      kind_rng.Fork(static_cast<uint64_t>(Tag::kOnset)).Uniform(spec.onset_s[0], spec.onset_s[1]);
  const double duration = kind_rng.Fork(static_cast<uint64_t>(Tag::kDuration))
                              .Uniform(spec.duration_s[0], spec.duration_s[1]);
  w.end_s = w.onset_s + std::max(duration, 0.0);
  w.axis = kind_rng.Fork(static_cast<uint64_t>(Tag::kAxis)).Uniform() < 0.5 ? 0 : 1;
  w.signs =
      static_cast<uint32_t>(kind_rng.Fork(static_cast<uint64_t>(Tag::kSigns)).NextU64() & 0x3Fu);
  w.key = kind_rng.ForkKey(static_cast<uint64_t>(Tag::kTicks));
  w.reset_fraction = kind_rng.Fork(static_cast<uint64_t>(Tag::kResetPoint)).Uniform();
  return w;
}

Rng KindRng(uint64_t seed, uint64_t flight_index, FaultKind kind) {
  return Rng(seed, flight_index).Fork(RngStream::kFaults).Fork(static_cast<uint64_t>(kind) + 1);
}

void CopyParameters(const FaultScenario& s, FaultDraw& d) {
  d.baro_spike_m = s.baro_spike_m;
  d.baro_spike_fraction = s.baro_spike_fraction;
  d.i2c_fail_fraction = s.i2c_fail_fraction;
  d.servo_slow_radps = s.servo_slow_dps * kDegToRad;
  d.loop_overrun_fraction = s.loop_overrun_fraction;
  d.accel_range_mps2 = s.accel_range_mps2;
  d.gyro_range_radps = s.gyro_range_radps;
}

}  // namespace

const char* FaultName(FaultKind kind) {
  const int k = static_cast<int>(kind);
  return k >= 0 && k < kFaultKindCount ? kNames[k] : "unknown";
}

bool FaultFromName(const std::string& name, FaultKind* kind) {
  for (int k = 0; k < kFaultKindCount; ++k) {
    if (name == kNames[k]) {
      *kind = static_cast<FaultKind>(k);
      return true;
    }
  }
  return false;
}

bool FaultSupported(FaultKind) { return true; }

FaultSensor FaultSensorOf(FaultKind kind) {
  switch (kind) {
    case FaultKind::kBaroDropout:
    case FaultKind::kBaroStuck:
    case FaultKind::kBaroSpike:
      return FaultSensor::kBaro;
    case FaultKind::kImuFreeze:
    case FaultKind::kImuSaturation:
    case FaultKind::kImuNan:
    case FaultKind::kImuReset:
      return FaultSensor::kImu;
    case FaultKind::kI2cFailure:
      return FaultSensor::kBoth;
    default:
      return FaultSensor::kNone;
  }
}

bool FaultScenario::any() const {
  for (const FaultSpec& k : kinds)
    if (k.probability > 0.0) return true;
  return false;
}

uint32_t FaultDraw::mask() const {
  uint32_t m = 0;
  for (int k = 0; k < kFaultKindCount; ++k)
    if (windows[static_cast<size_t>(k)].active) m |= 1u << k;
  return m;
}

FaultDraw SampleFaults(const FaultScenario& scenario, uint64_t seed, uint64_t flight_index) {
  FaultDraw d;
  CopyParameters(scenario, d);
  for (int k = 0; k < kFaultKindCount; ++k) {
    const FaultKind kind = static_cast<FaultKind>(k);
    const FaultSpec& spec = scenario.kinds[static_cast<size_t>(k)];
    if (!(spec.probability > 0.0)) continue;
    const Rng rng = KindRng(seed, flight_index, kind);
    if (rng.Fork(static_cast<uint64_t>(Tag::kOccurs)).Uniform() >= spec.probability) continue;
    d[kind] = DrawWindow(spec, rng, kind);
    d[kind].active = true;
  }
  return d;
}

void ForceFault(const FaultScenario& scenario, uint64_t seed, uint64_t flight_index, FaultKind kind,
                FaultDraw& draw) {
  CopyParameters(scenario, draw);
  draw[kind] = DrawWindow(scenario.kinds[static_cast<size_t>(kind)],
                          KindRng(seed, flight_index, kind), kind);
  draw[kind].active = true;
}

FaultInjector::FaultInjector(const FaultDraw& draw)
    : draw_(draw),
      spike_rng_(Rng::FromKey(draw[FaultKind::kBaroSpike].key)),
      i2c_rng_(Rng::FromKey(draw[FaultKind::kI2cFailure].key)),
      overrun_rng_(Rng::FromKey(draw[FaultKind::kLoopOverrun].key)) {}

void FaultInjector::Sensors(double t, fw::Inputs& in) {
  constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  fw::ImuSample& imu = in.imu;
  fw::BaroSample& baro = in.baro;
  // Barometer.
  if (draw_[FaultKind::kBaroDropout].At(t)) {
    baro = last_baro_;
    baro.fresh = false;
  }
  if (draw_[FaultKind::kBaroStuck].At(t)) {
    if (!have_baro_hold_) {
      baro_hold_ = last_baro_.valid ? last_baro_ : baro;
      have_baro_hold_ = true;
    }
    baro.altitude_m = baro_hold_.altitude_m;
  }
  if (draw_[FaultKind::kBaroSpike].At(t) && baro.fresh) {
    const double u = spike_rng_.Uniform();
    const double sign = spike_rng_.Uniform() < 0.5 ? -1.0 : 1.0;
    if (u < draw_.baro_spike_fraction)
      baro.altitude_m = static_cast<float>(baro.altitude_m + sign * draw_.baro_spike_m);
  }
  // IMU.
  if (draw_[FaultKind::kImuFreeze].At(t)) {
    if (!have_imu_hold_) {
      imu_hold_ = imu;
      have_imu_hold_ = true;
    }
    imu = imu_hold_;
  }
  if (draw_[FaultKind::kImuSaturation].At(t)) {
    const uint32_t s = draw_[FaultKind::kImuSaturation].signs;
    for (int i = 0; i < 3; ++i) {
      const float a = static_cast<float>(draw_.accel_range_mps2);
      const float w = static_cast<float>(draw_.gyro_range_radps);
      imu.accel_mps2[i] = (s >> i) & 1u ? -a : a;
      imu.lin_accel_mps2[i] = imu.accel_mps2[i];
      imu.gyro_radps[i] = (s >> (i + 3)) & 1u ? -w : w;
    }
  }
  if (draw_[FaultKind::kImuNan].At(t)) {
    for (int i = 0; i < 3; ++i)
      imu.accel_mps2[i] = imu.lin_accel_mps2[i] = imu.gyro_radps[i] = kNan;
    for (float& q : imu.quat_wxyz) q = kNan;
  }
  if (draw_[FaultKind::kImuReset].At(t)) {
    const bool valid = imu.valid;
    imu = fw::ImuSample{};
    imu.valid = valid;
  }
  // The shared bus: each read fails on its own.
  if (draw_[FaultKind::kI2cFailure].At(t)) {
    if (i2c_rng_.Uniform() < draw_.i2c_fail_fraction) imu = fw::ImuSample{};  // valid = false
    if (i2c_rng_.Uniform() < draw_.i2c_fail_fraction) baro = fw::BaroSample{0.0f, false, false};
  }
  if (!draw_[FaultKind::kBaroDropout].At(t)) last_baro_ = in.baro;
}

void FaultInjector::Servo(double t, double dt, double& cmd_x, double& cmd_y) {
  double cmd[2] = {cmd_x, cmd_y};
  if (draw_[FaultKind::kServoStuck].At(t)) {
    if (!have_servo_hold_) {
      servo_hold_[0] = have_servo_out_ ? servo_out_[0] : 0.0;
      servo_hold_[1] = have_servo_out_ ? servo_out_[1] : 0.0;
      have_servo_hold_ = true;
    }
    const int axis = draw_[FaultKind::kServoStuck].axis;
    cmd[axis] = servo_hold_[axis];
  }
  if (draw_[FaultKind::kServoSlow].At(t) && have_servo_out_) {
    const double step = draw_.servo_slow_radps * dt;
    for (int i = 0; i < 2; ++i)
      cmd[i] = servo_out_[i] + std::clamp(cmd[i] - servo_out_[i], -step, step);
  }
  servo_out_[0] = cmd[0];
  servo_out_[1] = cmd[1];
  have_servo_out_ = true;
  cmd_x = cmd[0];
  cmd_y = cmd[1];
}

bool FaultInjector::SkipTick(double t) {
  if (!draw_[FaultKind::kLoopOverrun].At(t)) return false;
  return overrun_rng_.Uniform() < draw_.loop_overrun_fraction;
}

}  // namespace tvc
