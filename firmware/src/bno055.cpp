#include "tvc/fw/bno055.hpp"

#include "tvc/fw/units.hpp"

namespace tvc::fw {
namespace {

// Offsets in the block from 0x08 (BNO055 datasheet, register map page 0).
constexpr size_t kAccel = 0x08 - 0x08;
constexpr size_t kGyro = 0x14 - 0x08;
constexpr size_t kQuat = 0x20 - 0x08;  // w, x, y, z
constexpr size_t kLinAccel = 0x28 - 0x08;
constexpr float kAccelLsb = 1.0f / 100.0f;                    // m/s^2
constexpr float kGyroLsb = 1.0f / 16.0f * units::kDegToRadF;  // rad/s
constexpr float kQuatLsb = 1.0f / 16384.0f;

int16_t Le16(const uint8_t* p) {
  return static_cast<int16_t>(static_cast<uint16_t>(p[0] | (static_cast<uint16_t>(p[1]) << 8)));
}

float At(const uint8_t* raw, size_t offset, int axis, float lsb) {
  return static_cast<float>(Le16(raw + offset + 2 * static_cast<size_t>(axis))) * lsb;
}

}  // namespace

ImuSample DecodeBno055(const uint8_t* raw, size_t n, bool transfer_ok) {
  ImuSample s{};
  s.valid = false;
  if (!transfer_ok || raw == nullptr || n < kBno055DataBytes) return s;
  bool quat_zero = true;
  for (size_t i = kQuat; i < kQuat + 8; ++i) quat_zero = quat_zero && raw[i] == 0;
  for (int i = 0; i < 3; ++i) {
    s.accel_mps2[i] = At(raw, kAccel, i, kAccelLsb);
    s.gyro_radps[i] = At(raw, kGyro, i, kGyroLsb);
    s.lin_accel_mps2[i] = At(raw, kLinAccel, i, kAccelLsb);
  }
  for (int i = 0; i < 4; ++i) s.quat_wxyz[i] = At(raw, kQuat, i, kQuatLsb);
  s.valid = !quat_zero;
  return s;
}

}  // namespace tvc::fw
