#include "tvc/fw/persist.hpp"

#include <cmath>
#include <cstring>

namespace tvc::fw {
namespace {

constexpr uint32_t kMagic = 0xB7u;  // top byte of word 0
constexpr uint32_t kVersion = 2u;   // 2: the barometer noise in word 1's top byte

// A check byte over the upper three bytes of word 0 and words 1 to 3: a multiplicative hash
// (a few cycles; it runs every tick), folded to 8 bits. A cleared or random register set passes
// with probability 1/256 after the magic and version (12 bits) already matched.
uint8_t Check(const uint32_t words[kPersistWords]) {
  uint32_t h = (words[0] >> 8) * 0x9E3779B1u;
  for (int i = 1; i < kPersistWords; ++i) h = (h ^ words[i]) * 0x85EBCA77u;
  h ^= h >> 16;
  h ^= h >> 8;
  return static_cast<uint8_t>(h & 0xFFu);
}

}  // namespace

void PackFlight(const PersistedFlight& p, uint32_t words[kPersistWords]) {
  uint32_t pad_bits = 0;
  std::memcpy(&pad_bits, &p.pad_altitude_m, sizeof(pad_bits));
  words[0] = (kMagic << 24) | (kVersion << 20) | (static_cast<uint32_t>(p.state) << 16) |
             (p.armed ? 1u << 10 : 0u) | (p.drogue_fired ? 1u << 9 : 0u) |
             (p.main_fired ? 1u << 8 : 0u);
  const uint32_t ms = p.since_launch_ms < 0xFFFFFFu ? p.since_launch_ms : 0xFFFFFFu;
  const float dm = std::ceil(p.baro_sigma_m * 10.0f);
  const uint32_t sigma = dm >= 255.0f ? 255u : dm > 0.0f ? static_cast<uint32_t>(dm) : 0u;
  words[1] = (sigma << 24) | ms;
  words[2] = pad_bits;
  words[3] = ((p.burnout_cs & 0xFFFFu) << 16) | (p.drogue_cs & 0xFFFFu);
  words[0] |= Check(words);
}

bool UnpackFlight(const uint32_t words[kPersistWords], PersistedFlight* p) {
  if ((words[0] >> 24) != kMagic || ((words[0] >> 20) & 0xFu) != kVersion) return false;
  if ((words[0] & 0xFFu) != Check(words)) return false;
  const uint32_t state = (words[0] >> 16) & 0xFu;
  if (state > static_cast<uint32_t>(FlightState::kGround)) return false;
  PersistedFlight r;
  r.state = static_cast<FlightState>(state);
  r.armed = (words[0] & (1u << 10)) != 0;
  r.drogue_fired = (words[0] & (1u << 9)) != 0;
  r.main_fired = (words[0] & (1u << 8)) != 0;
  r.since_launch_ms = words[1] & 0xFFFFFFu;
  r.baro_sigma_m = static_cast<float>(words[1] >> 24) * 0.1f;
  std::memcpy(&r.pad_altitude_m, &words[2], sizeof(r.pad_altitude_m));
  r.burnout_cs = words[3] >> 16;
  r.drogue_cs = words[3] & 0xFFFFu;
  *p = r;
  return true;
}

}  // namespace tvc::fw
