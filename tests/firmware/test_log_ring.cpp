// The log ring: whole sectors only while the card is free, a bounded sync interval, nothing lost
// or reordered, overflow counted in whole rows.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware_test_util.hpp"
#include "tvc/fw/log_ring.hpp"

namespace tvc::fw {
namespace {

// A card that is busy in given windows, keeps what it got and what a sync made durable.
class FakeCard final : public LogStorage {
 public:
  bool Busy() override { return busy; }
  size_t Write(const char* data, size_t n) override {
    EXPECT_FALSE(busy) << "written while busy";
    ++writes;
    text.append(data, n);
    return n;
  }
  bool Sync() override {
    EXPECT_FALSE(busy) << "synced while busy";
    durable = text.size();
    return true;
  }
  bool busy = false;
  int writes = 0;
  std::string text;
  size_t durable = 0;
};

std::string Row(int k) {
  std::string r = std::to_string(k) + ",";
  r.resize(250, 'x');  // a flight-log row is about 250 characters
  r.back() = '\n';
  return r;
}

TEST(LogRing, SectorsWhileFreeSyncsBoundedEverythingInOrder) {
  static char buffer[16384];
  const uint32_t interval_us = 250000;
  LogRing ring(buffer, sizeof(buffer), interval_us);
  FakeCard card;
  test::TestRng rng(3);
  std::string sent;
  uint32_t busy_until = 0;
  uint32_t worst_lag_us = 0;
  std::vector<uint32_t> row_time;   // when each byte range was written: per row
  for (int k = 0; k < 3000; ++k) {  // 30 s at 100 Hz
    const uint32_t now = static_cast<uint32_t>(k) * 10000u;
    // A stall of 20 to 120 ms now and then (SdFat's example warns of them).
    if (now >= busy_until && rng.Uniform() < 0.02)
      busy_until = now + 20000u + static_cast<uint32_t>(rng.Uniform() * 100000.0);
    card.busy = now < busy_until;
    const std::string r = Row(k);
    ring.Write(r.data(), r.size());
    sent += r;
    row_time.push_back(now);
    if (k % 700 == 0) ring.Flush();  // a state change
    ring.Drain(card, now + 5000u);
    // What a crash now would lose: the rows after the durable bytes.
    const size_t durable_rows = card.durable / r.size();
    if (durable_rows < row_time.size()) {
      const uint32_t lag = now - row_time[durable_rows];
      if (lag > worst_lag_us) worst_lag_us = lag;
    }
  }
  EXPECT_EQ(ring.dropped_bytes(), 0u);
  card.busy = false;
  ring.DrainAll(card);
  EXPECT_EQ(card.text, sent);
  EXPECT_EQ(card.durable, sent.size());
  // Bounded: the sync interval plus the longest stall (120 ms) plus a tick.
  EXPECT_LE(worst_lag_us, interval_us + 120000u + 10000u);
  EXPECT_GT(worst_lag_us, interval_us);  // the stalls did delay syncs (the bound is reached)
}

TEST(LogRing, WritesWholeSectorsBetweenSyncs) {
  static char buffer[4096];
  LogRing ring(buffer, sizeof(buffer), 1000000000u);
  FakeCard card;
  ring.Drain(card, 0);  // the first drain syncs (nothing yet)
  const std::string r = Row(1);
  for (int i = 0; i < 5; ++i) ring.Write(r.data(), r.size());  // 1250 bytes
  ring.Drain(card, 10);
  EXPECT_EQ(card.text.size(), 1024u);  // two sectors, the rest waits
  EXPECT_EQ(ring.used(), 1250u - 1024u);
  ring.Flush();
  ring.Drain(card, 20);
  EXPECT_EQ(card.text.size(), 1250u);
  EXPECT_EQ(card.durable, 1250u);
}

TEST(LogRing, OverflowDropsWholeRowsAndCountsThem) {
  static char buffer[900];
  LogRing ring(buffer, sizeof(buffer), 250000u);
  FakeCard card;
  card.busy = true;
  const std::string r = Row(7);
  for (int i = 0; i < 5; ++i) ring.Write(r.data(), r.size());
  EXPECT_EQ(ring.used(), 750u);
  EXPECT_EQ(ring.dropped_bytes(), 500u);
  card.busy = false;
  ring.DrainAll(card);
  EXPECT_EQ(card.text, r + r + r);
}

}  // namespace
}  // namespace tvc::fw
