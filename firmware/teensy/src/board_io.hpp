// The Teensy 4.1's outputs and storage as both images drive them (the flight image, main.cpp, and
// the hardware-in-the-loop image, ../hil/main.cpp): the gimbal servos on FlexPWM, the pyro gates
// and their continuity sense, the numbered log files on the SD card that the log ring drains
// into, and the servo settings in EEPROM. One place, so the servos, gates and logs a bench test
// drives are the ones the rocket flies with. The figures are board.hpp's.
#pragma once

#include <Arduino.h>
#include <SdFat.h>
#include <avr/eeprom.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "board.hpp"
#include "tvc/fw/console.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/fw/log_ring.hpp"
#include "tvc/fw/units.hpp"

namespace tvc::teensy {

inline void SerialPrint(const char* text) {
  if (Serial) Serial.print(text);
}

inline void PyrosOff() {
  digitalWrite(kPyroDroguePin, LOW);
  digitalWrite(kPyroMainPin, LOW);
}

// The pyro gates, off before anything else drives a pin.
inline void PyrosBegin() {
  pinMode(kPyroDroguePin, OUTPUT);
  pinMode(kPyroMainPin, OUTPUT);
  PyrosOff();
}

inline bool PyroContinuity(int channel) {
  return analogRead(channel == 0 ? kSenseDroguePin : kSenseMainPin) >= kContinuityMinCounts;
}

// The two gimbal servos: pulse widths from the servo angles through the linkage ratio.
class Servos {
 public:
  void Begin(float update_hz) {
    if (!(update_hz >= 40.0f && update_hz <= 400.0f)) update_hz = 50.0f;  // a bad header
    period_us_ = 1e6f / update_hz;
    analogWriteResolution(kPwmBits);
    analogWriteFrequency(kServoXPin, update_hz);  // pins 2 and 3 share FlexPWM4.2
    analogWriteFrequency(kServoYPin, update_hz);
  }
  // The gimbal command (rad about body x and y) with the bench's trim, direction and linkage.
  void Drive(const fw::ServoSettings& s, float x_rad, float y_rad, float limit_rad) const {
    Write(kServoXPin, fw::ServoAngle(s, 0, x_rad, limit_rad));
    Write(kServoYPin, fw::ServoAngle(s, 1, y_rad, limit_rad));
  }
  // No pulses: the servos stop holding.
  void Release() const {
    analogWrite(kServoXPin, 0);
    analogWrite(kServoYPin, 0);
  }

 private:
  void Write(int pin, float servo_rad) const {
    float us = kServoCentre_us + servo_rad * units::kRadToDegF * kLinkageRatio * kServoUsPerDeg;
    if (us < 900.0f) us = 900.0f;
    if (us > 2100.0f) us = 2100.0f;
    const float duty = us / period_us_ * static_cast<float>(1 << kPwmBits);
    analogWrite(pin, static_cast<int>(duty + 0.5f));
  }

  float period_us_ = 10000.0f;
};

// The servo settings the bench saved in EEPROM, when there are any and their trims are sane.
inline bool LoadServoSettings(fw::ServoSettings* out) {
  if (eeprom_read_dword(reinterpret_cast<const uint32_t*>(0)) != kEepromMagic) return false;
  fw::ServoSettings s;
  eeprom_read_block(&s, reinterpret_cast<const void*>(4), sizeof(s));
  for (int i = 0; i < 2; ++i) {
    if (!std::isfinite(s.trim_rad[i]) || std::fabs(s.trim_rad[i]) > 0.1f) return false;
  }
  *out = s;
  return true;
}

inline void SaveServoSettings(const fw::ServoSettings& s) {
  eeprom_write_dword(reinterpret_cast<uint32_t*>(0), kEepromMagic);
  eeprom_write_block(&s, reinterpret_cast<void*>(4), sizeof(s));
}

// The logs on the built-in card, PREFIXnnn.CSV (nnn from 000), one open for writing at a time:
// what the log ring drains into.
class SdLog final : public fw::LogStorage {
 public:
  explicit SdLog(const char* prefix) : prefix_(prefix) {}

  bool Begin() { return ok_ = sd_.begin(SdioConfig(FIFO_SDIO)); }
  bool ok() const { return ok_; }
  bool is_open() { return static_cast<bool>(file_); }
  const char* name() const { return name_; }
  bool preallocated() const { return preallocated_; }

  // Opens the first free PREFIXnnn.CSV, pre-allocated so that a sector write never searches the
  // FAT for a free cluster (preallocated() says whether that worked); false when none is free.
  bool Open() {
    name_[0] = '\0';
    if (!ok_) return false;
    char name[sizeof(name_)];
    for (uint32_t i = 0; i < 1000; ++i) {
      NameOf(i, name);
      if (sd_.exists(name)) continue;
      file_ = sd_.open(name, O_RDWR | O_CREAT | O_EXCL);
      if (!file_) return false;
      std::memcpy(name_, name, sizeof(name_));
      preallocated_ = file_.preAllocate(kPreallocateBytes);
      return true;
    }
    return false;
  }
  // Everything the ring holds written out, the pre-allocated rest given back, the file closed.
  void Close(fw::LogRing& ring) {
    if (!file_) return;
    ring.DrainAll(*this);
    file_.truncate();
    file_.close();
  }

  bool IsOpenLog(uint32_t number) {
    char name[sizeof(name_)];
    NameOf(number, name);
    return is_open() && std::strcmp(name, name_) == 0;
  }
  // Each log's name and size, a line each, on USB serial.
  void List() {
    if (!ok_) {
      SerialPrint("no SD card\n");
      return;
    }
    char name[sizeof(name_)];
    for (uint32_t i = 0; i < 1000; ++i) {
      NameOf(i, name);
      if (!sd_.exists(name)) continue;
      FsFile f = sd_.open(name, O_RDONLY);
      Serial.print(name);
      Serial.print(' ');
      Serial.println(static_cast<uint32_t>(f.fileSize()));
      f.close();
    }
  }
  // Log `number` as it is on the card, on USB serial; false when there is no such log.
  bool Dump(uint32_t number) {
    char name[sizeof(name_)];
    NameOf(number, name);
    if (!ok_ || !sd_.exists(name)) return false;
    FsFile f = sd_.open(name, O_RDONLY);
    char buf[512];
    for (int n; (n = f.read(buf, sizeof(buf))) > 0;) Serial.write(buf, static_cast<size_t>(n));
    f.close();
    return true;
  }

  bool Busy() override { return file_.isBusy(); }
  size_t Write(const char* data, size_t n) override { return file_.write(data, n); }
  bool Sync() override { return file_.sync(); }

 private:
  void NameOf(uint32_t number, char (&out)[16]) const {
    snprintf(out, sizeof(out), "%s%03u.CSV", prefix_, static_cast<unsigned>(number));
  }

  const char* prefix_;
  SdFs sd_;
  FsFile file_;
  char name_[16] = "";
  bool ok_ = false;
  bool preallocated_ = false;
};

}  // namespace tvc::teensy
