// The simulated IMU's reading as the flight software's driver hands it over (fw::ImuSample, single
// precision), shared by the flight loop (sil.cpp) and the bench sequence (bench_sil.cpp).
#pragma once

#include "tvc/core/sensors.hpp"
#include "tvc/fw/hal.hpp"

namespace tvc {

inline fw::ImuSample ToFirmware(const ImuReading& r) {
  fw::ImuSample s{};
  for (int i = 0; i < 3; ++i) {
    s.accel_mps2[i] = static_cast<float>(r.accel_B[i]);
    s.lin_accel_mps2[i] = static_cast<float>(r.lin_accel_B[i]);
    s.gyro_radps[i] = static_cast<float>(r.gyro_B[i]);
  }
  s.quat_wxyz[0] = static_cast<float>(r.q_fused_WB.w());
  s.quat_wxyz[1] = static_cast<float>(r.q_fused_WB.x());
  s.quat_wxyz[2] = static_cast<float>(r.q_fused_WB.y());
  s.quat_wxyz[3] = static_cast<float>(r.q_fused_WB.z());
  s.valid = r.valid;
  return s;
}

}  // namespace tvc
