// Teensy 4.1 glue for the flight computer: drivers in, FlightComputer::Update at 100 Hz, servos
// and pyro channels out, the log on the built-in SD card, the bench console on USB serial.
// Everything with logic in it lives in the portable sources (firmware/src: the flight computer,
// the BNO055 decoding, the log ring, the console, the saved flight); this file only moves
// numbers between the hardware and them.
//
// Hardware (firmware/README.md has the wiring table): BNO055 on I2C (Wire, 0x28) in NDOF fusion
// mode, mounted with its z axis along the rocket axis toward the nose; BMP390 on the same bus
// (0x77); gimbal servos on pins 2 (about body x) and 3 (about body y), driven by FlexPWM4.2 at
// the header's kServoUpdate_hz; pyro MOSFET gates on pins 5 (drogue) and 6 (main), continuity
// sense on A0 (pin 14) and A1 (pin 15); SD card in the Teensy's own slot (SDIO). The pins and
// the servo and log figures are in board.hpp, the servo, pyro and SD-log glue in board_io.hpp
// (both shared with the HIL image, ../hil/main.cpp).
#include <Arduino.h>
#include <SdFat.h>
#include <Wire.h>
#include <bmp3.h>

#include "board.hpp"
#include "board_io.hpp"
#include "tvc/fw/bno055.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/fw/console.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/fw/log_ring.hpp"
#include "tvc/fw/persist.hpp"
#include "tvc/fw/units.hpp"

namespace {

using namespace tvc::teensy;  // board.hpp: pins, servo figures, tick, log sizes
constexpr uint8_t kBnoAddress = 0x28;
constexpr uint8_t kBmpAddress = 0x77;
constexpr uint32_t kI2cClock_hz = 400000;
constexpr float kSeaLevel_pa = 101325.0f;  // pressure altitude, as the firmware expects

DMAMEM char ring_buffer[kRingBytes];  // in RAM2 (OCRAM), out of the tightly coupled RAM
tvc::fw::LogRing ring(ring_buffer, kRingBytes, kSyncInterval_us);
SdLog sd_log("FLIGHT");
Servos servos;
bool imu_ok = false, baro_ok = false;
bmp3_dev bmp{};
uint8_t bmp_address = kBmpAddress;
bool bmp_converting = false;
tvc::fw::ServoSettings servo_settings;

// The i.MX RT1062's SNVS general-purpose registers: kept across a reset while the SNVS domain
// has power (VBAT or 3.3 V), cleared on a cold start.
class SnvsStore final : public tvc::fw::FlightStore {
 public:
  bool Load(uint32_t w[tvc::fw::kPersistWords]) override {
    w[0] = SNVS_LPGPR0;
    w[1] = SNVS_LPGPR1;
    w[2] = SNVS_LPGPR2;
    w[3] = SNVS_LPGPR3;
    return true;  // UnpackFlight checks the magic and the check byte
  }
  void Save(const uint32_t w[tvc::fw::kPersistWords]) override {
    SNVS_LPGPR0 = w[0];
    SNVS_LPGPR1 = w[1];
    SNVS_LPGPR2 = w[2];
    SNVS_LPGPR3 = w[3];
  }
  void Clear() { SNVS_LPGPR0 = 0; }
};
SnvsStore snvs;

tvc::fw::FlightComputer* computer = nullptr;  // the statics below, built in setup()
tvc::fw::Console* console = nullptr;
bool safe = false;

// I2C for the Bosch BMP3 API (bmp3.c, from the Adafruit library, used without its wrapper: its
// performReading() starts a forced conversion and reads back the previous one, 20 ms old).
BMP3_INTF_RET_TYPE BmpRead(uint8_t reg, uint8_t* data, uint32_t n, void* intf) {
  const uint8_t address = *static_cast<uint8_t*>(intf);
  Wire.beginTransmission(address);
  Wire.write(reg);
  if (Wire.endTransmission(false) != 0) return BMP3_E_COMM_FAIL;
  if (Wire.requestFrom(address, static_cast<uint8_t>(n)) != n) return BMP3_E_COMM_FAIL;
  for (uint32_t i = 0; i < n; ++i) data[i] = static_cast<uint8_t>(Wire.read());
  return BMP3_INTF_RET_SUCCESS;
}
BMP3_INTF_RET_TYPE BmpWrite(uint8_t reg, const uint8_t* data, uint32_t n, void* intf) {
  Wire.beginTransmission(*static_cast<uint8_t*>(intf));
  Wire.write(reg);
  Wire.write(data, n);
  return Wire.endTransmission() == 0 ? BMP3_INTF_RET_SUCCESS : BMP3_E_COMM_FAIL;
}
void BmpDelay(uint32_t us, void*) { delayMicroseconds(us); }

bool BmpBegin() {
  bmp.intf = BMP3_I2C_INTF;
  bmp.intf_ptr = &bmp_address;
  bmp.read = BmpRead;
  bmp.write = BmpWrite;
  bmp.delay_us = BmpDelay;
  if (bmp3_init(&bmp) != BMP3_OK) return false;
  bmp.settings.press_en = BMP3_ENABLE;
  bmp.settings.temp_en = BMP3_ENABLE;
  bmp.settings.odr_filter.press_os = BMP3_OVERSAMPLING_2X;
  bmp.settings.odr_filter.temp_os = BMP3_NO_OVERSAMPLING;
  bmp.settings.odr_filter.iir_filter = BMP3_IIR_FILTER_DISABLE;
  const uint32_t sel = BMP3_SEL_PRESS_EN | BMP3_SEL_TEMP_EN | BMP3_SEL_PRESS_OS | BMP3_SEL_TEMP_OS |
                       BMP3_SEL_IIR_FILTER;
  return bmp3_set_sensor_settings(sel, &bmp) == BMP3_OK;
}

// Starts a forced conversion (about 6.8 ms at 2x pressure, 1x temperature oversampling; the
// chip is back asleep by the next tick, so no wait for it).
bool BmpStart() {
  bmp.settings.op_mode = BMP3_MODE_FORCED;
  return bmp3_set_op_mode(&bmp) == BMP3_OK;
}

// The conversion started one tick (10 ms) ago: its pressure is about 6 ms old when the flight
// computer gets it. False on a failed transfer.
bool BmpRead(float* altitude_m) {
  bmp3_data d{};
  if (bmp3_get_sensor_data(BMP3_ALL, &d, &bmp) != BMP3_OK) return false;
  const float pa = static_cast<float>(d.pressure);
  if (!(pa > 1000.0f && pa < 120000.0f)) return false;
  *altitude_m = 44330.0f * (1.0f - powf(pa / kSeaLevel_pa, 0.190295f));
  return true;
}

// One burst of the BNO055's data registers; a failed transfer is an invalid sample.
tvc::fw::ImuSample ReadImu() {
  uint8_t raw[tvc::fw::kBno055DataBytes] = {};
  Wire.beginTransmission(kBnoAddress);
  Wire.write(tvc::fw::kBno055DataStart);
  bool ok = Wire.endTransmission(false) == 0;
  size_t n = 0;
  if (ok) {
    n = Wire.requestFrom(kBnoAddress, static_cast<uint8_t>(sizeof(raw)));
    for (size_t i = 0; i < n && i < sizeof(raw); ++i) raw[i] = static_cast<uint8_t>(Wire.read());
  }
  return tvc::fw::DecodeBno055(raw, n, ok);
}

void WriteBnoRegister(uint8_t reg, uint8_t value) {
  Wire.beginTransmission(kBnoAddress);
  Wire.write(reg);
  Wire.write(value);
  Wire.endTransmission();
}

uint8_t ReadBnoRegister(uint8_t reg) {
  Wire.beginTransmission(kBnoAddress);
  Wire.write(reg);
  if (Wire.endTransmission(false) != 0 || Wire.requestFrom(kBnoAddress, uint8_t{1}) != 1) return 0;
  return static_cast<uint8_t>(Wire.read());
}

// BNO055 to NDOF fusion with the external crystal. resumed: after a reset of the Teensy alone the
// chip still fuses (its own state is kept): left as it is when it already is in NDOF.
bool BnoBegin(bool resumed) {
  if (ReadBnoRegister(0x00) != 0xA0) {  // CHIP_ID
    delay(700);                         // power-on: the chip boots in 650 ms
    if (ReadBnoRegister(0x00) != 0xA0) return false;
  }
  if (resumed && (ReadBnoRegister(0x3D) & 0x0F) == 0x0C) return true;  // OPR_MODE already NDOF
  WriteBnoRegister(0x3D, 0x00);                                        // CONFIG mode
  delay(25);
  WriteBnoRegister(0x3F, 0x80);  // SYS_TRIGGER: external crystal
  delay(10);
  WriteBnoRegister(0x3D, 0x0C);  // NDOF
  delay(20);
  return true;
}

void DriveGimbal(float x_rad, float y_rad) {
  servos.Drive(servo_settings, x_rad, y_rad, computer->config().max_gimbal_rad);
}

class Hardware final : public tvc::fw::ConsoleHardware {
 public:
  void Print(const char* text) override { SerialPrint(text); }
  void ReadSensors(tvc::fw::ImuSample* imu, tvc::fw::BaroSample* baro) override {
    *imu = ReadImu();
    baro->valid = BmpStart();
    delay(10);
    baro->valid = baro->valid && BmpRead(&baro->altitude_m);
    baro->fresh = baro->valid;
    bmp_converting = false;
  }
  bool PyroContinuity(int channel) override { return tvc::teensy::PyroContinuity(channel); }
  void ListLogs() override { sd_log.List(); }
  bool DumpLog(uint32_t number) override {
    if (sd_log.IsOpenLog(number)) ring.DrainAll(sd_log);  // this boot's log: all of it
    return sd_log.Dump(number);
  }
  void SaveServoSettings(const tvc::fw::ServoSettings& s) override {
    tvc::teensy::SaveServoSettings(s);
  }
  void PrintHardwareStatus() override {
    Serial.printf(
        "IMU %s, barometer %s, SD %s, log %s; ring %u of %u B, %llu B dropped, "
        "%llu B synced, %lu write errors\n",
        imu_ok ? "up" : "DOWN", baro_ok ? "up" : "DOWN", sd_log.ok() ? "up" : "DOWN",
        sd_log.is_open() ? sd_log.name() : "none", static_cast<unsigned>(ring.used()),
        static_cast<unsigned>(ring.capacity()),
        static_cast<unsigned long long>(ring.dropped_bytes()),
        static_cast<unsigned long long>(ring.synced_bytes()),
        static_cast<unsigned long>(ring.write_errors()));
  }
};
Hardware hardware;

void OpenLog() {
  if (sd_log.Open() && !sd_log.preallocated()) {
    SerialPrint("log: pre-allocation failed, logging without it\n");
  }
}

void EnterSafeState() {
  PyrosOff();
  DriveGimbal(0.0f, 0.0f);
  delay(200);  // let the servos reach centre, then stop driving them
  servos.Release();
  sd_log.Close(ring);
  snvs.Clear();  // the flight is over: the next boot starts on the pad
  safe = true;
}

}  // namespace

void setup() {
  PyrosBegin();  // pyros off before anything else
  pinMode(kLedPin, OUTPUT);
  LoadServoSettings(&servo_settings);

  static tvc::fw::Config config = tvc::fw::DefaultConfig();
  static tvc::fw::FlightComputer fc(config, &snvs);  // resumes a saved flight after a reset
  computer = &fc;
  static tvc::fw::Console bench(hardware, fc, servo_settings);
  console = &bench;
  servos.Begin(config.servo_update_hz);
  DriveGimbal(0.0f, 0.0f);

  Serial.begin(115200);  // USB: the rate is ignored
  Wire.begin();
  // 400 kHz after every begin(): Wire.begin() sets 100 kHz (WireIMXRT.cpp).
  Wire.setClock(kI2cClock_hz);
  imu_ok = BnoBegin(fc.resumed());
  baro_ok = BmpBegin();
  Wire.setClock(kI2cClock_hz);
  if (baro_ok) bmp_converting = BmpStart();

  sd_log.Begin();
  OpenLog();
  // LED on: IMU, barometer and log all up. Off: something is missing, do not fly.
  digitalWrite(kLedPin, imu_ok && baro_ok && sd_log.is_open() ? HIGH : LOW);
  bench.PrintBanner();
}

void loop() {
  static uint32_t next_us = micros();
  static uint32_t tick = 0;
  if (safe) return;
  // Between ticks: the console and the SD card (whole sectors, only while the card is free).
  while (static_cast<int32_t>(micros() - next_us) < 0) {
    while (Serial.available() > 0) console->Feed(static_cast<char>(Serial.read()), micros());
    if (sd_log.is_open()) ring.Drain(sd_log, micros());
  }
  next_us += kTick_us;

  tvc::fw::Inputs in{};
  in.time_us = micros();
  in.imu = ReadImu();
  // The barometer on alternate ticks (50 Hz): read the conversion started last tick, start the
  // next one the tick after.
  const bool baro_tick = (tick++ % 2u) == 1u;
  in.baro.fresh = false;
  in.baro.valid = false;
  if (baro_ok && baro_tick && bmp_converting) {
    in.baro.valid = BmpRead(&in.baro.altitude_m);
    in.baro.fresh = true;
    bmp_converting = false;
  } else if (baro_ok && !baro_tick) {
    bmp_converting = BmpStart();
  }

  // On the pad, disarmed: the bench commands, recorded in the log while a sequence runs.
  float bx = 0.0f, by = 0.0f;
  const bool bench = console->BenchGimbal(in.time_us, &bx, &by);
  computer->SetBenchCommand(bench && console->BenchRecording(), bx, by);
  const tvc::fw::Outputs out = computer->Update(in, sd_log.is_open() ? &ring : nullptr);
  float x = out.gimbal_x_rad, y = out.gimbal_y_rad;
  if (bench) {
    x = bx;
    y = by;
  }
  DriveGimbal(x, y);
  const bool armed = computer->armed();
  digitalWrite(kPyroDroguePin, armed && out.pyro_drogue ? HIGH : LOW);
  digitalWrite(kPyroMainPin, armed && out.pyro_main ? HIGH : LOW);
  if (out.state == tvc::fw::FlightState::kGround) EnterSafeState();
}
