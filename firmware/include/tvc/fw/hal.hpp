// Hardware boundary of the flight software: what the sensors hand in, what the app hands out, and
// where the log goes. The Teensy glue (firmware/teensy) and the SIL harness (core/) fill these
// plain structs once per control tick; the app never touches a driver.
//
// Conventions (docs/DESIGN.md, "Frames"): body frame B, z along the rocket axis tail -> nose;
// launch frame W, z up. The BNO055 reports in body axes: accel_mps2 is specific force (reads +9.81
// on z at rest pointing up), lin_accel_mps2 = accel - gravity as its fusion estimates it, quat_wxyz
// the fused q_WB (Hamilton, scalar first). Gimbal angles rotate the motor about body x and body y.
#pragma once

#include <cstddef>
#include <cstdint>

namespace tvc::fw {

enum class FlightState : uint8_t { kInitial, kAscent, kCruise, kDrogue, kMain, kGround };

// The state's name as the flight log writes it: INITIAL, ASCENT, CRUISE, DROGUE, MAIN, GROUND.
const char* StateName(FlightState state);

struct ImuSample {
  float accel_mps2[3];
  float lin_accel_mps2[3];
  float gyro_radps[3];
  float quat_wxyz[4];
  bool valid;
};

struct BaroSample {
  float altitude_m;  // pressure altitude above sea level
  bool fresh;        // a new reading this tick
  bool valid;
};

struct Inputs {
  uint32_t time_us;  // free-running clock; wraps after 71.6 min, differences stay correct
  ImuSample imu;
  BaroSample baro;
};

struct Outputs {
  float gimbal_x_rad;
  float gimbal_y_rad;
  bool pyro_drogue;
  bool pyro_main;
  FlightState state;
};

// Where the flight log goes (SD card on the target, a file or memory in SIL). The destructor is
// protected and not virtual: the app never owns or deletes a sink, and a virtual destructor would
// pull operator delete into the heap-free image.
class LogSink {
 public:
  virtual void Write(const char* data, size_t n) = 0;
  virtual void Flush() {}
  // False once a write has failed (card removed, full, or erroring): the flight computer then
  // stops sending rows for a second and tries again; flying never depends on the log.
  virtual bool ok() const { return true; }

 protected:
  LogSink() = default;
  LogSink(const LogSink&) = default;
  LogSink& operator=(const LogSink&) = default;
  ~LogSink() = default;
};

}  // namespace tvc::fw
