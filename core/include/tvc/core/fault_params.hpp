// The fault kinds and a scenario's [faults] table as plain data (faults.hpp says what each kind
// does and how a flight draws them). Kept apart so params.hpp can hold it without the injector.
#pragma once

#include <array>
#include <string>

#include "tvc/fw/units.hpp"

namespace tvc {

enum class FaultKind : int {
  kBaroDropout,
  kBaroStuck,
  kBaroSpike,
  kImuFreeze,
  kImuSaturation,
  kImuNan,
  kImuReset,
  kI2cFailure,
  kServoStuck,
  kServoSlow,
  kFcReset,
  kLoopOverrun,
  kSdFailure,
};
inline constexpr int kFaultKindCount = 13;

// "baro_dropout", ... as the scenario keys spell them.
const char* FaultName(FaultKind kind);
// The kind of a name, false if there is none.
bool FaultFromName(const std::string& name, FaultKind* kind);
// False for a kind the SIL cannot inject yet (its scenario keys are not accepted). Every kind
// is injectable now; kept so a future kind can be listed before the SIL flies it.
bool FaultSupported(FaultKind kind);
// Which sensor a kind takes out: the barometer alone, the IMU alone, both (the shared I2C bus),
// or neither (actuator, computer, log).
enum class FaultSensor { kNone, kBaro, kImu, kBoth };
FaultSensor FaultSensorOf(FaultKind kind);

struct FaultSpec {
  double probability = 0.0;  // per flight
  // fc_reset has no onset or duration of its own: the reset falls at a tick drawn uniformly
  // over the flight (pad included) and is down for SilOptions::test.reset_down_s.
  std::array<double, 2> onset_s{1.0, 20.0};
  std::array<double, 2> duration_s{0.5, 5.0};
};

struct FaultScenario {
  std::array<FaultSpec, kFaultKindCount> kinds{};
  double baro_spike_m = 100.0;
  double baro_spike_fraction = 0.3;
  double i2c_fail_fraction = 0.5;
  double servo_slow_dps = 10.0;
  double loop_overrun_fraction = 0.5;
  double accel_range_mps2 = 4.0 * units::kG0;  // the modelled BNO055's
  double gyro_range_radps = 2000.0 * units::kPi / 180.0;
  bool any() const;
};

}  // namespace tvc
