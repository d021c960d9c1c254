#include "tvc/fw/console.hpp"

#include <cmath>

#include "tvc/fw/log_format.hpp"
#include "tvc/fw/units.hpp"

namespace tvc::fw {
namespace {

bool Same(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

// Splits line (modified in place) into at most n space-separated words.
int Split(char* line, const char** words, int n) {
  int count = 0;
  char* p = line;
  while (*p != '\0' && count < n) {
    while (*p == ' ' || *p == '\t') *p++ = '\0';
    if (*p == '\0') break;
    words[count++] = p;
    while (*p != '\0' && *p != ' ' && *p != '\t') ++p;
  }
  return count;
}

int Axis(const char* word) {
  if (Same(word, "x")) return 0;
  if (Same(word, "y")) return 1;
  return -1;
}

}  // namespace

bool ParseDecimal(const char* text, float* value) {
  const char* p = text;
  bool negative = false;
  if (*p == '-' || *p == '+') negative = *p++ == '-';
  double v = 0.0, scale = 1.0;
  int digits = 0;
  bool point = false;
  for (; *p != '\0'; ++p) {
    if (*p == '.' && !point) {
      point = true;
    } else if (*p >= '0' && *p <= '9') {
      if (digits < 12) {
        v = v * 10.0 + (*p - '0');
        if (point) scale *= 10.0;
      } else if (!point) {
        return false;  // too large to mean anything here
      }
      ++digits;
    } else {
      return false;
    }
  }
  if (digits == 0) return false;
  *value = static_cast<float>((negative ? -v : v) / scale);
  return true;
}

float ServoAngle(const ServoSettings& s, int axis, float gimbal_rad, float limit_rad) {
  const int i = axis == 0 ? 0 : 1;
  float a = (s.reversed[i] ? -gimbal_rad : gimbal_rad) + s.trim_rad[i];
  if (!std::isfinite(a)) a = s.trim_rad[i];
  if (a > limit_rad) a = limit_rad;
  if (a < -limit_rad) a = -limit_rad;
  return a;
}

Console::Console(ConsoleHardware& hw, FlightComputer& fc, ServoSettings& servo)
    : hw_(hw), fc_(fc), servo_(servo) {}

void Console::Say(const char* a, const char* b, const char* c) {
  hw_.Print(a);
  if (b != nullptr) hw_.Print(b);
  if (c != nullptr) hw_.Print(c);
  hw_.Print("\n");
}

bool Console::OnPad() const {
  return fc_.state() == FlightState::kInitial && !fc_.state_machine().launch_pending();
}

const char* Console::HeaderHashText(char* text, size_t size) const {
  TextBuffer b(text, size - 1);
  if (fc_.config().header_hash[0] != '\0') {
    b.Append("; header=");
    b.Append(fc_.config().header_hash);
  }
  text[b.size()] = '\0';
  return text;
}

void Console::PrintBanner() {
  char hash[32];
  Say("tvc flight computer; gains: ", fc_.config().provenance, HeaderHashText(hash, sizeof(hash)));
  Say("state ", StateName(fc_.state()), fc_.armed() ? ", ARMED" : ", disarmed");
  if (fc_.resumed()) Say("resumed a flight after a reset");
  Say("type 'help' for the bench commands");
}

void Console::Feed(char c, uint32_t now_us) {
  if (c == '\n' || c == '\r') {
    if (overlong_) {
      Say("refused: line longer than 63 characters");
    } else if (length_ > 0) {
      line_[length_] = '\0';
      Execute(line_, now_us);
    }
    length_ = 0;
    overlong_ = false;
    return;
  }
  if (length_ + 1 < kLineCapacity) {
    line_[length_++] = c;
  } else {
    overlong_ = true;
  }
}

void Console::Execute(const char* text, uint32_t now_us) {
  char line[kLineCapacity];
  size_t n = 0;
  for (; text[n] != '\0' && n + 1 < kLineCapacity; ++n) line[n] = text[n];
  line[n] = '\0';
  const char* w[4] = {"", "", "", ""};
  const int words = Split(line, w, 4);
  if (words == 0) return;
  const char* cmd = w[0];

  if (Same(cmd, "help")) {
    Say("status sensors centre | servo x|y DEG | sweep | trim x|y DEG | reverse x|y | save");
    Say("pyro | arm, then 'arm confirm' within 10 s | disarm | logs | dump N");
    return;
  }
  if (Same(cmd, "status")) {
    Status();
    return;
  }
  if (!OnPad()) {
    Say("refused: in flight (", StateName(fc_.state()), ")");
    return;
  }
  if (Same(cmd, "disarm")) {
    fc_.SetArmed(false);
    arm_pending_ = false;
    Say("disarmed");
    return;
  }
  if (fc_.armed()) {
    Say("refused: armed (disarm first)");
    return;
  }
  const float limit = fc_.config().max_gimbal_rad;
  if (Same(cmd, "sensors")) {
    Sensors();
  } else if (Same(cmd, "centre") || Same(cmd, "center")) {
    bench_ = Bench::kHold;
    bench_x_ = bench_y_ = 0.0f;
    Say("gimbal centred");
  } else if (Same(cmd, "servo") || Same(cmd, "trim")) {
    const bool trim = Same(cmd, "trim");
    const int axis = words >= 3 ? Axis(w[1]) : -1;
    float deg = 0.0f;
    if (axis < 0 || !ParseDecimal(w[2], &deg)) {
      Say("usage: ", cmd, " x|y DEG");
      return;
    }
    const float rad = deg * units::kDegToRadF;
    const float max = trim ? 0.25f * limit : limit;
    if (!(std::fabs(rad) <= max * 1.0001f)) {
      char m[24];
      TextBuffer b(m, sizeof(m) - 1);
      b.AppendFixed(max / units::kDegToRadF, 2);
      m[b.size()] = '\0';
      Say("refused: beyond +-", m, " deg");
      return;
    }
    if (trim) {
      servo_.trim_rad[axis] = rad;
      Say("trim set (not kept until 'save')");
    } else {
      if (bench_ != Bench::kHold) bench_x_ = bench_y_ = 0.0f;
      bench_ = Bench::kHold;
      (axis == 0 ? bench_x_ : bench_y_) = rad;
      Say("servo ", w[1], " moved");
    }
  } else if (Same(cmd, "sweep")) {
    bench_ = Bench::kSweep;
    sweep_start_us_ = now_us;
    Say("sweeping x, then y");
  } else if (Same(cmd, "reverse")) {
    const int axis = words >= 2 ? Axis(w[1]) : -1;
    if (axis < 0) {
      Say("usage: reverse x|y");
      return;
    }
    servo_.reversed[axis] = !servo_.reversed[axis];
    Say("servo ", w[1], servo_.reversed[axis] ? " reversed" : " normal");
  } else if (Same(cmd, "save")) {
    hw_.SaveServoSettings(servo_);
    Say("servo settings saved");
  } else if (Same(cmd, "pyro")) {
    Pyro();
  } else if (Same(cmd, "arm")) {
    Arm(words >= 2 ? w[1] : "", now_us);
  } else if (Same(cmd, "logs")) {
    hw_.ListLogs();
  } else if (Same(cmd, "dump")) {
    float number = 0.0f;
    if (words < 2 || !ParseDecimal(w[1], &number) || number < 0.0f || number > 999.0f ||
        number != std::floor(number)) {
      Say("usage: dump N (0 to 999)");
      return;
    }
    if (!hw_.DumpLog(static_cast<uint32_t>(number))) Say("no such log");
  } else {
    Say("unknown command '", cmd, "' (help)");
  }
}

void Console::Status() {
  Say("state ", StateName(fc_.state()), fc_.armed() ? ", ARMED" : ", disarmed");
  if (fc_.resumed()) Say("resumed a flight after a reset");
  char hash[32];
  Say("gains: ", fc_.config().provenance, HeaderHashText(hash, sizeof(hash)));
  char m[160];
  TextBuffer b(m, sizeof(m) - 1);
  b.Append("servo update ");
  b.AppendFixed(fc_.config().servo_update_hz, 0);
  b.Append(" Hz; trim x ");
  b.AppendFixed(servo_.trim_rad[0] / units::kDegToRadF, 2);
  b.Append(" deg");
  b.Append(servo_.reversed[0] ? " reversed" : "");
  b.Append(", trim y ");
  b.AppendFixed(servo_.trim_rad[1] / units::kDegToRadF, 2);
  b.Append(" deg");
  b.Append(servo_.reversed[1] ? " reversed" : "");
  b.Append("; altitude AGL ");
  b.AppendFixed(fc_.altitude_agl_m(), 2);
  b.Append(" m");
  m[b.size()] = '\0';
  Say(m);
  hw_.PrintHardwareStatus();
}

void Console::Sensors() {
  ImuSample imu{};
  BaroSample baro{};
  hw_.ReadSensors(&imu, &baro);
  char m[200];
  TextBuffer b(m, sizeof(m) - 1);
  const auto vec = [&b](const char* name, const float* v, int n, float scale, int decimals) {
    b.Append(name);
    for (int i = 0; i < n; ++i) {
      b.Append(i == 0 ? ' ' : ',');
      b.AppendFixed(v[i] * scale, decimals);
    }
  };
  if (imu.valid) {
    vec("accel_mps2", imu.accel_mps2, 3, 1.0f, 2);
    vec(" gyro_dps", imu.gyro_radps, 3, 1.0f / units::kDegToRadF, 2);
    vec(" quat_wxyz", imu.quat_wxyz, 4, 1.0f, 4);
  } else {
    b.Append("IMU: no valid reading");
  }
  b.Append(baro.valid ? "; baro_altitude_m " : "; barometer: no valid reading");
  if (baro.valid) b.AppendFixed(baro.altitude_m, 2);
  m[b.size()] = '\0';
  Say(m);
}

void Console::Pyro() {
  Say("drogue ", hw_.PyroContinuity(0) ? "continuity" : "OPEN", "");
  Say("main ", hw_.PyroContinuity(1) ? "continuity" : "OPEN", "");
}

void Console::Arm(const char* arg, uint32_t now_us) {
  if (Same(arg, "confirm")) {
    if (!arm_pending_ || now_us - arm_request_us_ > kArmConfirm_us) {
      arm_pending_ = false;
      Say("refused: 'arm' first, then 'arm confirm' within 10 s");
      return;
    }
    arm_pending_ = false;
    bench_ = Bench::kOff;  // the flight computer has the gimbal again
    fc_.SetArmed(true);
    Say("ARMED: pyro channels live; 'disarm' before handling the rocket");
    return;
  }
  if (arg[0] != '\0') {
    Say("usage: arm, then arm confirm");
    return;
  }
  ImuSample imu{};
  BaroSample baro{};
  hw_.ReadSensors(&imu, &baro);
  const bool drogue = hw_.PyroContinuity(0);
  const bool main = hw_.PyroContinuity(1);
  if (!imu.valid || !baro.valid) {
    Say("refused: ", !imu.valid ? "IMU" : "barometer", " not reading");
    return;
  }
  if (!drogue || !main) {
    Say("refused: no continuity on ", !drogue ? "drogue" : "main");
    return;
  }
  arm_pending_ = true;
  arm_request_us_ = now_us;
  Say("checks passed; type 'arm confirm' within 10 s");
}

bool Console::BenchGimbal(uint32_t now_us, float* x_rad, float* y_rad) {
  if (!OnPad() || fc_.armed()) bench_ = Bench::kOff;
  if (bench_ == Bench::kOff) return false;
  if (bench_ == Bench::kSweep) {
    const uint32_t t = now_us - sweep_start_us_;
    const float max = fc_.config().max_gimbal_rad;
    bench_x_ = bench_y_ = 0.0f;
    if (t < 2u * kSweepAxis_us) {
      const float phase = static_cast<float>(t % kSweepAxis_us) / static_cast<float>(kSweepAxis_us);
      (t < kSweepAxis_us ? bench_x_ : bench_y_) = max * std::sin(2.0f * units::kPiF * phase);
    } else {
      bench_ = Bench::kHold;  // done: centred
    }
  }
  *x_rad = bench_x_;
  *y_rad = bench_y_;
  return true;
}

}  // namespace tvc::fw
