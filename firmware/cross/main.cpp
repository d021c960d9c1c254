// Bare-metal main of the cross-build image: flies a synthetic vertical profile (pad, boost,
// coast, descent) through the FlightComputer at 100 Hz, logging into a static ring buffer. It
// exercises every code path the Teensy build uses (estimator, controller, filters, state machine,
// log formatting) so the linker keeps them, and the result is kept in a volatile so nothing is
// optimised away.
#include <cstddef>
#include <cstdint>

#include "tvc/fw/config.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/fw/units.hpp"

namespace {

constexpr size_t kLogBufferSize = 16384;
char g_log_buffer[kLogBufferSize];  // in .bss

// The SD card's stand-in: a fixed ring buffer.
class RingSink final : public tvc::fw::LogSink {
 public:
  void Write(const char* data, size_t n) override {
    for (size_t i = 0; i < n; ++i) g_log_buffer[head_++ % kLogBufferSize] = data[i];
  }
  void Flush() override { ++flushes_; }
  size_t head() const { return head_; }

 private:
  size_t head_ = 0;
  uint32_t flushes_ = 0;
};

RingSink g_sink;
volatile uint32_t g_result;

}  // namespace

extern "C" int TvcMain() {
  const tvc::fw::Config config = tvc::fw::DefaultConfig();
  tvc::fw::FlightComputer fc(config);
  float h = 0.0f, v = 0.0f;
  const float dt = 0.01f;
  uint32_t pyros = 0;
  for (uint32_t k = 0; k < 20000u; ++k) {
    const float t = static_cast<float>(k) * dt;
    const float thrust_accel = (t > 2.0f && t < 9.5f) ? 30.0f : 0.0f;
    const float a =
        t > 2.0f ? thrust_accel - tvc::units::kG0F - 0.002f * v * (v > 0.0f ? v : -v) : 0.0f;
    v += a * dt;
    h += v * dt;
    if (h < 0.0f) h = v = 0.0f;
    tvc::fw::Inputs in{};
    in.time_us = k * 10000u;
    in.imu.accel_mps2[2] = a + tvc::units::kG0F;
    in.imu.lin_accel_mps2[2] = a;
    in.imu.gyro_radps[0] = 0.001f;
    in.imu.quat_wxyz[0] = 1.0f;
    in.imu.valid = true;
    in.baro = {100.0f + h, (k & 1u) == 0u, true};
    const tvc::fw::Outputs out = fc.Update(in, &g_sink);
    pyros += (out.pyro_drogue ? 1u : 0u) + (out.pyro_main ? 2u : 0u);
  }
  uint32_t checksum = 0;  // read the log back so the buffer and its writes are kept
  for (size_t i = 0; i < kLogBufferSize; ++i)
    checksum = checksum * 31u + static_cast<uint8_t>(g_log_buffer[i]);
  g_result =
      pyros + checksum + static_cast<uint32_t>(g_sink.head()) + static_cast<uint32_t>(fc.state());
  return 0;
}
