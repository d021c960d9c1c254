// The BNO055 register block to a sample: scaling, and that a failed read is never a valid sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "firmware_test_util.hpp"
#include "tvc/fw/bno055.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/units.hpp"

namespace tvc::fw {
namespace {

void Put(uint8_t* raw, size_t offset, int16_t v) {
  raw[offset] = static_cast<uint8_t>(static_cast<uint16_t>(v) & 0xFFu);
  raw[offset + 1] = static_cast<uint8_t>(static_cast<uint16_t>(v) >> 8);
}

// The block the chip would hold for this sample (LSB sizes of the datasheet).
void Encode(const ImuSample& s, uint8_t* raw) {
  for (size_t i = 0; i < kBno055DataBytes; ++i) raw[i] = 0;
  for (int i = 0; i < 3; ++i) {
    Put(raw, 0x00 + 2 * i, static_cast<int16_t>(std::lround(s.accel_mps2[i] * 100.0)));
    Put(raw, 0x0C + 2 * i,
        static_cast<int16_t>(std::lround(s.gyro_radps[i] / units::kDegToRad * 16.0)));
    Put(raw, 0x20 + 2 * i, static_cast<int16_t>(std::lround(s.lin_accel_mps2[i] * 100.0)));
  }
  for (int i = 0; i < 4; ++i)
    Put(raw, 0x18 + 2 * i, static_cast<int16_t>(std::lround(s.quat_wxyz[i] * 16384.0)));
}

TEST(Bno055, DecodesTheDatasheetScaling) {
  uint8_t raw[kBno055DataBytes] = {};
  Put(raw, 0x00, 981);    // accel x: 9.81 m/s^2
  Put(raw, 0x04, -200);   // accel z: -2 m/s^2
  Put(raw, 0x0C, 160);    // gyro x: 10 deg/s
  Put(raw, 0x10, -16);    // gyro z: -1 deg/s
  Put(raw, 0x18, 16384);  // quaternion w = 1
  Put(raw, 0x1E, -8192);  // z = -0.5
  Put(raw, 0x22, 50);     // linear accel y: 0.5 m/s^2
  const ImuSample s = DecodeBno055(raw, sizeof(raw), true);
  ASSERT_TRUE(s.valid);
  EXPECT_FLOAT_EQ(s.accel_mps2[0], 9.81f);
  EXPECT_FLOAT_EQ(s.accel_mps2[2], -2.0f);
  EXPECT_NEAR(s.gyro_radps[0], 10.0 * units::kDegToRad, 1e-6);
  EXPECT_NEAR(s.gyro_radps[2], -1.0 * units::kDegToRad, 1e-7);
  EXPECT_FLOAT_EQ(s.quat_wxyz[0], 1.0f);
  EXPECT_FLOAT_EQ(s.quat_wxyz[3], -0.5f);
  EXPECT_FLOAT_EQ(s.lin_accel_mps2[1], 0.5f);
}

TEST(Bno055, AFailedShortOrUnfusedReadIsNeverValid) {
  uint8_t raw[kBno055DataBytes];
  Encode(test::StillImu(), raw);
  EXPECT_TRUE(DecodeBno055(raw, sizeof(raw), true).valid);
  EXPECT_FALSE(DecodeBno055(raw, sizeof(raw), false).valid);     // bus error
  EXPECT_FALSE(DecodeBno055(raw, sizeof(raw) - 1, true).valid);  // short transfer
  EXPECT_FALSE(DecodeBno055(nullptr, sizeof(raw), true).valid);
  uint8_t zeros[kBno055DataBytes] = {};  // what the driver's zeroed buffer holds after a failure,
  EXPECT_FALSE(DecodeBno055(zeros, sizeof(zeros), true).valid);  // or a chip in CONFIG mode
}

// On the pad the flight computer averages the gyro into its bias estimate. With a third of the
// reads failing, the estimate must still be the true bias; the same failures passed as valid
// zeros (the old glue's valid = true) would pull it to two thirds of it, but the flight
// computer's own health check refuses them too (a zero quaternion is not a unit one), and a
// valid-flagged zero sample with a unit quaternion still gets through.
float PadGyroBias(bool zeros_as_valid, float* encoded, bool unit_quaternion = false) {
  const Config c = DefaultConfig();
  FlightComputer fc(c);
  ImuSample truth = test::StillImu();
  truth.gyro_radps[0] = 0.02f;  // rad/s about x, 1.1 deg/s
  uint8_t raw[kBno055DataBytes];
  Encode(truth, raw);
  *encoded = DecodeBno055(raw, sizeof(raw), true).gyro_radps[0];  // in 1/16 deg/s steps
  Inputs in{};
  const int ticks = 3 * static_cast<int>(c.gyro_bias_samples);
  for (int k = 0; k < ticks; ++k, in.time_us += 10000) {
    const bool fail = k % 3 == 1;
    uint8_t block[kBno055DataBytes];
    for (size_t i = 0; i < sizeof(block); ++i) block[i] = fail ? 0 : raw[i];
    in.imu = DecodeBno055(block, fail ? 0 : sizeof(block), !fail);
    if (fail && zeros_as_valid) {
      in.imu = ImuSample{};
      in.imu.valid = true;
      if (unit_quaternion) in.imu.quat_wxyz[0] = 1.0f;
    }
    EXPECT_EQ(fc.Update(in, nullptr).state, FlightState::kInitial);
  }
  return fc.gyro_bias().x;
}

TEST(Bno055, FailedReadsDoNotReachTheFlightComputerAsZeros) {
  float encoded = 0.0f;
  const float rejected = PadGyroBias(false, &encoded);
  EXPECT_NEAR(rejected, encoded, 1e-6f);
  // All-zero blocks flagged valid: refused by the flight computer's quaternion check.
  EXPECT_NEAR(PadGyroBias(true, &encoded), encoded, 1e-6f);
  // Zeros with a unit quaternion pass every check: the moving average over the last
  // gyro_bias_samples ticks, two thirds of which were the reading.
  const float taken = PadGyroBias(true, &encoded, true);
  EXPECT_NEAR(taken, encoded * 2.0f / 3.0f, 0.02f * encoded);
}

}  // namespace
}  // namespace tvc::fw
