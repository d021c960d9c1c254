// The processor-in-the-loop wire format between the host simulator and the flight software
// running on an emulated Cortex-M7 (firmware/pil, tuner/src/campaign/pil.cpp): fixed-size
// little-endian frames, floats as their IEEE-754 bits, so both ends read exactly the values the
// other wrote.
//   host -> target  kPilInputBytes:  'I', Inputs (time, IMU sample, barometer sample)
//   target -> host  kPilOutputBytes: 'O', Outputs, the SysTick cycles the Update took, then the
//                   state inside that the outputs rest on (PilInternals: the attitude estimate,
//                   the velocity estimate, the PID integral), for the host's tick-by-tick check
//   target -> host  at start: 'H', the MVFR0 register (which FPU the core has), the SysTick
//                   counts of a loop of 2^21 instructions (the counts-to-instructions factor)
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "tvc/fw/hal.hpp"
#include "tvc/fw/math.hpp"

namespace tvc::fw {

inline constexpr size_t kPilInputBytes = 1 + 4 + 13 * 4 + 1 + 4 + 2;
inline constexpr size_t kPilOutputBytes = 1 + 2 * 4 + 3 + 4 + (4 + 3 + 3) * 4;

// What the flight software's outputs rest on inside, sent back with them (cheap: ten floats).
struct PilInternals {
  Quat q_WB;      // the attitude estimate the controller uses
  Vec3 v_W;       // the estimator's velocity
  Vec3 integral;  // the PID's integral of the filtered tilt error
};
inline constexpr size_t kPilHelloBytes = 1 + 4 + 4;  // 'H', MVFR0, calibration counts

namespace pil_detail {
inline void PutU32(uint8_t*& p, uint32_t v) {
  for (int i = 0; i < 4; ++i) *p++ = static_cast<uint8_t>(v >> (8 * i));
}
inline uint32_t GetU32(const uint8_t*& p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(*p++) << (8 * i);
  return v;
}
inline void PutF(uint8_t*& p, float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  PutU32(p, v);
}
inline float GetF(const uint8_t*& p) {
  const uint32_t v = GetU32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}
}  // namespace pil_detail

inline void PackPilInputs(const Inputs& in, uint8_t* out) {
  using namespace pil_detail;
  uint8_t* p = out;
  *p++ = 'I';
  PutU32(p, in.time_us);
  for (float v : in.imu.accel_mps2) PutF(p, v);
  for (float v : in.imu.lin_accel_mps2) PutF(p, v);
  for (float v : in.imu.gyro_radps) PutF(p, v);
  for (float v : in.imu.quat_wxyz) PutF(p, v);
  *p++ = in.imu.valid ? 1 : 0;
  PutF(p, in.baro.altitude_m);
  *p++ = in.baro.fresh ? 1 : 0;
  *p++ = in.baro.valid ? 1 : 0;
}

inline bool UnpackPilInputs(const uint8_t* data, Inputs* in) {
  using namespace pil_detail;
  const uint8_t* p = data;
  if (*p++ != 'I') return false;
  in->time_us = GetU32(p);
  for (float& v : in->imu.accel_mps2) v = GetF(p);
  for (float& v : in->imu.lin_accel_mps2) v = GetF(p);
  for (float& v : in->imu.gyro_radps) v = GetF(p);
  for (float& v : in->imu.quat_wxyz) v = GetF(p);
  in->imu.valid = *p++ != 0;
  in->baro.altitude_m = GetF(p);
  in->baro.fresh = *p++ != 0;
  in->baro.valid = *p++ != 0;
  return true;
}

inline void PackPilOutputs(const Outputs& o, uint32_t cycles, const PilInternals& k, uint8_t* out) {
  using namespace pil_detail;
  uint8_t* p = out;
  *p++ = 'O';
  PutF(p, o.gimbal_x_rad);
  PutF(p, o.gimbal_y_rad);
  *p++ = o.pyro_drogue ? 1 : 0;
  *p++ = o.pyro_main ? 1 : 0;
  *p++ = static_cast<uint8_t>(o.state);
  PutU32(p, cycles);
  const float inside[10] = {k.q_WB.w, k.q_WB.x, k.q_WB.y,     k.q_WB.z,     k.v_W.x,
                            k.v_W.y,  k.v_W.z,  k.integral.x, k.integral.y, k.integral.z};
  for (float v : inside) PutF(p, v);
}

inline bool UnpackPilOutputs(const uint8_t* data, Outputs* o, uint32_t* cycles, PilInternals* k) {
  using namespace pil_detail;
  const uint8_t* p = data;
  if (*p++ != 'O') return false;
  o->gimbal_x_rad = GetF(p);
  o->gimbal_y_rad = GetF(p);
  o->pyro_drogue = *p++ != 0;
  o->pyro_main = *p++ != 0;
  const uint8_t state = *p++;
  if (state > static_cast<uint8_t>(FlightState::kGround)) return false;
  o->state = static_cast<FlightState>(state);
  *cycles = GetU32(p);
  float* const inside[10] = {&k->q_WB.w,     &k->q_WB.x,    &k->q_WB.y, &k->q_WB.z,
                             &k->v_W.x,      &k->v_W.y,     &k->v_W.z,  &k->integral.x,
                             &k->integral.y, &k->integral.z};
  for (float* v : inside) *v = GetF(p);
  return true;
}

}  // namespace tvc::fw
