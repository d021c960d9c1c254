// Teensy 4.1 hardware-in-the-loop glue: the flight software on the real processor, fed by the
// host simulator (tvc-tune sim --hil /dev/ttyACM0) over USB serial in the frames of
// tvc/fw/hil_link.hpp instead of by the sensors, driving the real servos, pyro gates and SD log.
// scripts/teensy_build.sh links it beside the flight image as build-teensy/tvc_teensy41_hil.hex.
//
// Per session ('S' from the host): a fresh flight computer on the pad, disarmed, saving nothing
// to the SNVS registers (a reset on the bench never resumes as a flight), and a new log
// HILnnn.CSV (the flight logs' FLIGHTnnn.CSV stay apart). Per 'I': the simulated sensors' tick
// goes through FlightComputer::Update, the gimbal command to the servos (trim, direction and
// linkage as in flight), the pyro gates follow the flight computer only while armed; the
// processor's cycle counter (DWT CYCCNT at F_CPU_ACTUAL) times that work and the reply carries
// it. A repeated request gets the stored reply and steps nothing. 'E' ends the session: pyro
// gates low, servos centred, the log written out and closed, disarmed.
//
// The bench console (tvc/fw/console.hpp) reads the bytes outside frames on the same USB serial
// and answers on it (the host prints those lines). Arming is the flight's: 'arm' (on the pad,
// both sensors reading, both igniters continuous; the sensors are the simulated ones of the
// latest frame, so only during a session) and 'arm confirm' within 10 s. Between sessions the
// servo commands (centre, servo, sweep) drive the servos as on the pad.
#include <Arduino.h>
#include <SdFat.h>

#include <cmath>
#include <cstring>

#include "../src/board.hpp"
#include "../src/board_io.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/fw/console.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/fw/hil_link.hpp"
#include "tvc/fw/log_ring.hpp"
#include "tvc/fw/pil_frame.hpp"
#include "tvc/fw/units.hpp"

namespace {

using namespace tvc::teensy;  // board.hpp

DMAMEM char ring_buffer[kRingBytes];  // in RAM2 (OCRAM), out of the tightly coupled RAM
tvc::fw::LogRing ring(ring_buffer, kRingBytes, kSyncInterval_us);
SdLog sd_log("HIL");  // HILnnn.CSV, apart from the flight logs
Servos servos;
tvc::fw::ServoSettings servo_settings;

tvc::fw::HilLink hil_link;
tvc::fw::HilHello hello;
tvc::fw::FlightComputer* computer = nullptr;  // the statics in setup()
tvc::fw::Console* console = nullptr;
bool in_session = false;
tvc::fw::Inputs last_inputs{};  // the simulated sensors the console sees
bool have_inputs = false;
tvc::fw::HilEnd session;
uint32_t repeats_at_start = 0, dropped_at_start = 0;

void DriveGimbal(float x_rad, float y_rad) {
  servos.Drive(servo_settings, x_rad, y_rad, computer->config().max_gimbal_rad);
}

void Send(const uint8_t* frame, size_t n) {
  Serial.write(frame, n);
  Serial.send_now();  // out in this USB frame, not when the buffer fills
}

class Hardware final : public tvc::fw::ConsoleHardware {
 public:
  void Print(const char* text) override { SerialPrint(text); }
  // The simulated sensors of the latest frame: none outside a session.
  void ReadSensors(tvc::fw::ImuSample* imu, tvc::fw::BaroSample* baro) override {
    *imu = last_inputs.imu;
    *baro = last_inputs.baro;
    if (!in_session || !have_inputs) {
      imu->valid = false;
      baro->valid = false;
    }
  }
  bool PyroContinuity(int channel) override { return tvc::teensy::PyroContinuity(channel); }
  void ListLogs() override { sd_log.List(); }
  bool DumpLog(uint32_t number) override {
    if (in_session && sd_log.IsOpenLog(number)) return false;  // still being written
    return sd_log.Dump(number);
  }
  void SaveServoSettings(const tvc::fw::ServoSettings& s) override {
    tvc::teensy::SaveServoSettings(s);
  }
  void PrintHardwareStatus() override {
    Serial.printf(
        "HIL image: sensors simulated (frames from the host), session %s, %lu ticks, %lu "
        "repeats, %lu damaged frames; SD %s, log %s; ring %u of %u B, %llu B dropped\n",
        in_session ? "running" : "idle", static_cast<unsigned long>(session.ticks),
        static_cast<unsigned long>(hil_link.repeats() - repeats_at_start),
        static_cast<unsigned long>(hil_link.decoder().dropped() - dropped_at_start),
        sd_log.ok() ? "up" : "DOWN", sd_log.is_open() ? sd_log.name() : "none",
        static_cast<unsigned>(ring.used()), static_cast<unsigned>(ring.capacity()),
        static_cast<unsigned long long>(ring.dropped_bytes()));
  }
};
Hardware hardware;

// 2 instructions per turn (subs, bne), 2^20 turns, in processor cycles.
uint32_t CalibrationCounts() {
  const uint32_t start = ARM_DWT_CYCCNT;
  uint32_t n = 1u << 20;
  asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n) : : "cc");
  return ARM_DWT_CYCCNT - start;
}

// One request; returns false when there is nothing to answer.
bool Handle(uint8_t reply[tvc::fw::kHilReplyBytes]) {
  switch (hil_link.request_kind()) {
    case 'S': {
      sd_log.Close(ring);
      PyrosOff();
      *computer = tvc::fw::FlightComputer(tvc::fw::DefaultConfig());  // disarmed, on the pad
      sd_log.Open();
      in_session = true;
      have_inputs = false;
      session = tvc::fw::HilEnd{};
      repeats_at_start = hil_link.repeats();
      dropped_at_start = hil_link.decoder().dropped();
      tvc::fw::PackHilHello(hello, reply);
      return true;
    }
    case 'I': {
      tvc::fw::Inputs in{};
      tvc::fw::UnpackPilInputs(hil_link.request(), &in);
      const uint32_t start = ARM_DWT_CYCCNT;
      const tvc::fw::Outputs out = computer->Update(in, sd_log.is_open() ? &ring : nullptr);
      float x = out.gimbal_x_rad, y = out.gimbal_y_rad;
      console->BenchGimbal(micros(), &x, &y);  // on the pad, disarmed: the bench commands
      DriveGimbal(x, y);
      const bool armed = computer->armed();
      digitalWrite(kPyroDroguePin, armed && out.pyro_drogue ? HIGH : LOW);
      digitalWrite(kPyroMainPin, armed && out.pyro_main ? HIGH : LOW);
      const uint32_t cycles = ARM_DWT_CYCCNT - start;
      last_inputs = in;
      have_inputs = true;
      ++session.ticks;
      const tvc::fw::PilInternals k{computer->attitude(), computer->estimator().v_W(),
                                    computer->controller().integral()};
      tvc::fw::PackPilOutputs(out, cycles, k, reply);
      return true;
    }
    case 'E':
      PyrosOff();
      DriveGimbal(0.0f, 0.0f);
      computer->SetArmed(false);
      sd_log.Close(ring);
      in_session = false;
      session.repeats = hil_link.repeats() - repeats_at_start;
      session.dropped = hil_link.decoder().dropped() - dropped_at_start;
      tvc::fw::PackHilEnd(session, reply);
      return true;
    default:
      return false;
  }
}

}  // namespace

void setup() {
  PyrosBegin();  // pyros off before anything else
  pinMode(kLedPin, OUTPUT);
  LoadServoSettings(&servo_settings);

  static tvc::fw::FlightComputer fc(tvc::fw::DefaultConfig());  // no saved flight: the bench
  computer = &fc;
  static tvc::fw::Console bench(hardware, fc, servo_settings);
  console = &bench;
  servos.Begin(fc.config().servo_update_hz);
  DriveGimbal(0.0f, 0.0f);

  Serial.begin(115200);  // USB: the rate is ignored
  sd_log.Begin();
  hello.mvfr0 = *reinterpret_cast<volatile uint32_t*>(0xE000EF40u);
  hello.counter_hz = F_CPU_ACTUAL;
  hello.calibration_counts = CalibrationCounts();
  digitalWrite(kLedPin, sd_log.ok() ? HIGH : LOW);
  bench.PrintBanner();
  SerialPrint(
      "HIL image: the sensors are the host's (tvc-tune sim --hil); the pyro gates follow "
      "the flight computer only while armed\n");
}

void loop() {
  static uint32_t next_bench_us = micros();
  uint8_t reply[tvc::fw::kHilReplyBytes];
  while (Serial.available() > 0) {
    const tvc::fw::HilLink::Event event = hil_link.Feed(static_cast<uint8_t>(Serial.read()));
    size_t n = 0;
    if (event == tvc::fw::HilLink::Event::kRequest) {
      if (Handle(reply)) Send(hil_link.Reply(reply, &n), n);
    } else if (event == tvc::fw::HilLink::Event::kRepeat) {
      const uint8_t* again = hil_link.reply(&n);
      Send(again, n);
    } else if (event == tvc::fw::HilLink::Event::kOutside) {
      console->Feed(static_cast<char>(hil_link.outside_byte()), micros());
    }
  }
  // Between frames: the SD card (whole sectors, only while the card is free) and, outside a
  // session, the bench's servo commands at the tick rate.
  if (sd_log.is_open()) ring.Drain(sd_log, micros());
  const uint32_t now = micros();
  if (!in_session && static_cast<int32_t>(now - next_bench_us) >= 0) {
    next_bench_us = now + kTick_us;
    float x = 0.0f, y = 0.0f;
    if (console->BenchGimbal(micros(), &x, &y)) DriveGimbal(x, y);
  }
}
