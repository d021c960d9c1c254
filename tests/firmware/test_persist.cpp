// The saved flight: four words that round-trip, and that nothing else passes for.
#include <gtest/gtest.h>

#include "tvc/fw/persist.hpp"

namespace tvc::fw {
namespace {

TEST(Persist, RoundTripsAndRejectsWhatIsNotARecord) {
  PersistedFlight p;
  p.state = FlightState::kCruise;
  p.armed = true;
  p.drogue_fired = false;
  p.main_fired = false;
  p.since_launch_ms = 9876;
  p.burnout_cs = 812;
  p.drogue_cs = kNoTime;
  p.pad_altitude_m = 1234.5f;
  p.baro_sigma_m = 0.23f;  // kept in 0.1 m steps, rounded up
  uint32_t w[kPersistWords];
  PackFlight(p, w);
  PersistedFlight q;
  ASSERT_TRUE(UnpackFlight(w, &q));
  EXPECT_EQ(q.state, p.state);
  EXPECT_TRUE(q.armed);
  EXPECT_EQ(q.since_launch_ms, 9876u);
  EXPECT_EQ(q.burnout_cs, 812u);
  EXPECT_EQ(q.drogue_cs, kNoTime);
  EXPECT_EQ(q.pad_altitude_m, 1234.5f);
  EXPECT_NEAR(q.baro_sigma_m, 0.3f, 1e-6f);
  p.baro_sigma_m = 40.0f;          // beyond the byte: 25.5 m
  p.since_launch_ms = 0x1234567u;  // beyond 24 bits: held at the largest
  PackFlight(p, w);
  ASSERT_TRUE(UnpackFlight(w, &q));
  EXPECT_NEAR(q.baro_sigma_m, 25.5f, 1e-5f);
  EXPECT_EQ(q.since_launch_ms, 0xFFFFFFu);
  p.baro_sigma_m = 0.23f;
  p.since_launch_ms = 9876;
  PackFlight(p, w);

  const uint32_t zeros[kPersistWords] = {};
  EXPECT_FALSE(UnpackFlight(zeros, &q));  // cleared registers (a cold start)
  // Any single flipped bit outside the check byte is caught (the hash mixes every bit).
  int caught = 0, flips = 0;
  for (int i = 0; i < kPersistWords; ++i) {
    for (int b = i == 0 ? 8 : 0; b < 32; ++b) {
      uint32_t c[kPersistWords] = {w[0], w[1], w[2], w[3]};
      c[i] ^= 1u << b;
      ++flips;
      caught += UnpackFlight(c, &q) ? 0 : 1;
    }
  }
  EXPECT_GE(caught, flips - 1);  // an 8-bit check: at most a rare collision
}

TEST(Persist, MemoryStoreKeepsTheLastSave) {
  MemoryFlightStore s;
  uint32_t w[kPersistWords] = {1, 2, 3, 4};
  uint32_t r[kPersistWords] = {};
  EXPECT_FALSE(s.Load(r));
  s.Save(w);
  ASSERT_TRUE(s.Load(r));
  EXPECT_EQ(r[3], 4u);
  s.Clear();
  EXPECT_FALSE(s.Load(r));
}

}  // namespace
}  // namespace tvc::fw
