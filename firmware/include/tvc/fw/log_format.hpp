// The flight log record (docs/DESIGN.md, "Contracts between firmware, core and tuner"): CSV, a
// version line, the column names, one row per control tick. Written without printf (newlib's float
// printf pulls in malloc): a small fixed-point formatter into caller-provided buffers.
//
//   # tvc-flight-log 1
//   time_s,state,accel_x_mps2,...,pyro_main
//
// The columns (kLogColumns) are a contract with the log reader of tvc-tune fit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "tvc/fw/hal.hpp"

namespace tvc::fw {

inline constexpr char kLogVersionLine[] = "# tvc-flight-log 1\n";
inline constexpr char kLogColumns[] =
    "time_s,state,accel_x_mps2,accel_y_mps2,accel_z_mps2,lin_accel_x_mps2,lin_accel_y_mps2,"
    "lin_accel_z_mps2,gyro_x_radps,gyro_y_radps,gyro_z_radps,q_w,q_x,q_y,q_z,baro_altitude_m,"
    "altitude_agl_m,vertical_speed_mps,thrust_n,mass_kg,vel_x_mps,vel_y_mps,vel_z_mps,gimbal_x_rad,"
    "gimbal_y_rad,pyro_drogue,pyro_main\n";
inline constexpr int kLogColumnCount = 27;
// Starts each of the console's recorded bench sequences (sweep, step): the rows after it, on the
// pad, hold the bench's gimbal angles (FlightComputer::SetBenchCommand).
inline constexpr char kLogBenchLine[] = "# bench\n";
// Ends it: the first row after the sequence (the gimbal then held where the console left it).
inline constexpr char kLogBenchEndLine[] = "# bench end\n";
// The longest row: 27 fields of at most 24 characters each, separators and newline.
inline constexpr size_t kLogRowCapacity = 27 * 25 + 2;

// Appends text to a fixed buffer; drops what does not fit (and remembers that it did).
class TextBuffer {
 public:
  TextBuffer(char* data, size_t capacity) : data_(data), capacity_(capacity) {}
  void Append(const char* text);
  void Append(char ch);
  // v rounded to `decimals` places (0 to 9), "nan", "inf" or "-inf"; magnitudes beyond 1e15 are
  // written as +-1e15's digits (a log value that large is a fault, and the row stays parseable).
  void AppendFixed(float v, int decimals);
  void AppendUnsigned(uint64_t v);
  // Microseconds as seconds with three decimals, exactly (no float rounding of the clock).
  void AppendMicrosAsSeconds(uint32_t time_us);
  size_t size() const { return size_; }
  bool overflowed() const { return overflowed_; }
  const char* data() const { return data_; }

 private:
  char* data_;
  size_t capacity_;
  size_t size_ = 0;
  bool overflowed_ = false;
};

// What one row holds besides the raw sensor sample.
struct LogRow {
  uint32_t time_us;
  FlightState state;
  const ImuSample* imu;
  float baro_altitude_m;
  float altitude_agl_m;
  float vertical_speed_mps;
  float thrust_n;
  float mass_kg;
  float vel_W[3];
  float gimbal_x_rad;
  float gimbal_y_rad;
  bool pyro_drogue;
  bool pyro_main;
};

// Formats one row (with its newline) into out; returns its length.
size_t FormatLogRow(const LogRow& row, char* out, size_t capacity);

}  // namespace tvc::fw
