// The Teensy 4.1 board as the glue drives it: pins, the servo linkage and pulse figures, the
// tick, the continuity threshold, the log's ring and file, the EEPROM layout. One place for the
// flight image (main.cpp) and the hardware-in-the-loop image (../hil/main.cpp), so the servos
// and pyro gates a bench test drives are the ones the rocket flies with.
#pragma once

#include <Arduino.h>

#include <cstddef>
#include <cstdint>

namespace tvc::teensy {

inline constexpr int kServoXPin = 2;
inline constexpr int kServoYPin = 3;
inline constexpr int kPyroDroguePin = 5;
inline constexpr int kPyroMainPin = 6;
inline constexpr int kSenseDroguePin = 14;  // A0
inline constexpr int kSenseMainPin = 15;    // A1
inline constexpr int kLedPin = LED_BUILTIN;
// Servo horn degrees per gimbal degree (the linkage ratio), pulse width at centre and per horn
// degree for a standard 1000-2000 us, 120-degree servo.
inline constexpr float kLinkageRatio = 4.0f;
inline constexpr float kServoCentre_us = 1500.0f;
inline constexpr float kServoUsPerDeg = 500.0f / 60.0f;
inline constexpr int kPwmBits = 15;
inline constexpr uint32_t kTick_us = 10000;  // 100 Hz
// Continuity: the sense divider reads the pyro battery through an intact igniter (10-bit ADC).
inline constexpr int kContinuityMinCounts = 200;
// Log: a 64 kB ring (2.6 s of 250-byte rows at 100 Hz: a card stall that long is absorbed), a
// file pre-allocated for 60 min, a sync at most 250 ms apart.
inline constexpr size_t kRingBytes = 65536;
inline constexpr uint64_t kPreallocateBytes = 90ull * 1024 * 1024;
inline constexpr uint32_t kSyncInterval_us = 250000;
inline constexpr uint32_t kEepromMagic = 0x54564331u;  // servo settings in EEPROM from address 0

}  // namespace tvc::teensy
