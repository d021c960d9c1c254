// The BNO055's data registers to an ImuSample, without the driver library's conversions: the
// Teensy glue reads the whole block ACC_DATA_X_LSB (0x08) .. LIA_DATA_Z_MSB (0x2D) in one I2C
// transfer and hands the bytes here with the transfer's outcome. A failed or short transfer, or a
// block the sensor's fusion has not filled (an all-zero quaternion: the chip is in CONFIG mode,
// e.g. after its own brown-out or reset), gives valid = false, never a sample of zeros (the
// Adafruit driver's getVector() ignores the I2C result and returns its zeroed buffer).
//
// Units at the power-on UNIT_SEL (0x00): acceleration 100 LSB per m/s^2, angular rate 16 LSB
// per deg/s, quaternion 2^14 LSB per unit; little-endian int16 per axis.
#pragma once

#include <cstddef>
#include <cstdint>

#include "tvc/fw/hal.hpp"

namespace tvc::fw {

inline constexpr uint8_t kBno055DataStart = 0x08;        // ACC_DATA_X_LSB
inline constexpr size_t kBno055DataBytes = 0x2E - 0x08;  // through LIA_DATA_Z_MSB: 38 bytes

// transfer_ok: the bus transaction succeeded (endTransmission() == 0 and the bytes arrived);
// n: the bytes received into raw.
ImuSample DecodeBno055(const uint8_t* raw, size_t n, bool transfer_ok);

}  // namespace tvc::fw
