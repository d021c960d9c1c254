// The bench console: ground operations over the USB serial port, one command per line. Parsing
// and every decision live here (portable, no heap, tested on the host); the Teensy glue only
// hands over characters and implements ConsoleHardware.
//
//   help                      the commands
//   status                    state, arming, gains provenance, servo settings, hardware status
//   sensors                   one IMU and barometer reading
//   centre | center           gimbal to centre (held until another servo command)
//   servo x|y DEG             one axis to DEG (gimbal degrees, within the gimbal limit)
//   sweep                     x then y: 0 -> +max -> -max -> 0 over 2 s each, then centre
//   trim x|y DEG              servo trim, gimbal degrees (within a quarter of the limit)
//   reverse x|y               flip that servo's direction
//   save                      keep trim and reverse (the glue writes them to EEPROM)
//   pyro                      continuity of the drogue and main igniters
//   arm                       checks (pad, sensors, both igniters); then within 10 s:
//   arm confirm               armed: the pyro gates follow the flight computer
//   disarm                    on the pad only
//   logs | dump N             list the flight logs | print FLIGHTnnn.CSV number N
//
// Once armed, only help, status and disarm are accepted; in flight (from the launch run-up on)
// only help and status, whatever the arming. The servo commands act only on the pad, disarmed:
// BenchGimbal() then gives the angles the glue drives instead of the flight computer's.
#pragma once

#include <cstddef>
#include <cstdint>

#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/hal.hpp"

namespace tvc::fw {

// Per servo (0: about body x, 1: about body y): gimbal radians added after the direction.
struct ServoSettings {
  float trim_rad[2] = {0.0f, 0.0f};
  bool reversed[2] = {false, false};
};

// The angle servo `axis` is driven to for a gimbal command: reversed if set, plus the trim,
// clamped to +-limit_rad (a trim never pushes the nozzle past the gimbal's stops).
float ServoAngle(const ServoSettings& s, int axis, float gimbal_rad, float limit_rad);

class ConsoleHardware {
 public:
  virtual void Print(const char* text) = 0;  // as is, no newline added
  // One fresh reading of both sensors (valid flags as the drivers report them).
  virtual void ReadSensors(ImuSample* imu, BaroSample* baro) = 0;
  virtual bool PyroContinuity(int channel) = 0;  // 0 drogue, 1 main: igniter circuit closed
  virtual void ListLogs() = 0;
  virtual bool DumpLog(uint32_t number) = 0;  // false: no such log
  virtual void SaveServoSettings(const ServoSettings& s) = 0;
  virtual void PrintHardwareStatus() = 0;  // sensors and SD card up, log file, ring figures

 protected:
  ConsoleHardware() = default;
  ConsoleHardware(const ConsoleHardware&) = default;
  ConsoleHardware& operator=(const ConsoleHardware&) = default;
  ~ConsoleHardware() = default;
};

class Console {
 public:
  static constexpr size_t kLineCapacity = 64;
  static constexpr uint32_t kArmConfirm_us = 10000000u;  // 10 s to confirm
  static constexpr uint32_t kSweepAxis_us = 2000000u;    // 2 s per axis

  Console(ConsoleHardware& hw, FlightComputer& fc, ServoSettings& servo);

  // One received character: a line runs on '\n' or '\r'; an over-long line is refused whole.
  void Feed(char c, uint32_t now_us);
  void Execute(const char* line, uint32_t now_us);
  // True while a bench command drives the gimbal (pad, disarmed): the angles to drive (before
  // trim and reverse, which the glue applies with ServoAngle as in flight).
  bool BenchGimbal(uint32_t now_us, float* x_rad, float* y_rad);
  // The boot banner: what this is and which gains it flies.
  void PrintBanner();

 private:
  enum class Bench : uint8_t { kOff, kHold, kSweep };

  void Status();
  void Sensors();
  void Pyro();
  void Arm(const char* arg, uint32_t now_us);
  void Say(const char* a, const char* b = nullptr, const char* c = nullptr);
  // "; header=<hash>" of the gains header the configuration came from (empty when unknown), in
  // `text` of `size` bytes.
  const char* HeaderHashText(char* text, size_t size) const;
  bool OnPad() const;

  ConsoleHardware& hw_;
  FlightComputer& fc_;
  ServoSettings& servo_;
  char line_[kLineCapacity] = {};
  size_t length_ = 0;
  bool overlong_ = false;
  Bench bench_ = Bench::kOff;
  float bench_x_ = 0.0f, bench_y_ = 0.0f;
  uint32_t sweep_start_us_ = 0;
  bool arm_pending_ = false;
  uint32_t arm_request_us_ = 0;
};

// Parses a decimal number ("-1.25", "3", ".5"); false on anything else (no exponent).
bool ParseDecimal(const char* text, float* value);

}  // namespace tvc::fw
