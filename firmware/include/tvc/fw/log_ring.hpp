// The flight log's path to a slow, stalling medium (the SD card): the control tick writes rows
// into a fixed ring buffer (never blocks, never allocates); between ticks Drain() moves whole
// 512-byte sectors to the storage only when it is not busy, and makes the written data durable
// (a sync: the file's size in its directory entry) at most sync_interval_us apart and at once
// when the flight computer asks (on a state change). The file is pre-allocated by the glue, so a
// sector write never has to search for free clusters.
//
// What a crash (power loss, reset) may lose: the rows since the last sync, i.e. at most
// sync_interval_us plus the time the card was busy, plus what overflowed the ring (counted in
// dropped_bytes(), never silently: the ring keeps the oldest data and refuses the newest).
#pragma once

#include <cstddef>
#include <cstdint>

#include "tvc/fw/hal.hpp"

namespace tvc::fw {

// The medium under the ring: an SD-card file on the Teensy, memory in the tests.
class LogStorage {
 public:
  virtual bool Busy() = 0;                               // a write now would wait
  virtual size_t Write(const char* data, size_t n) = 0;  // bytes written (n, or fewer on error)
  virtual bool Sync() = 0;                               // make everything written durable

 protected:
  LogStorage() = default;
  LogStorage(const LogStorage&) = default;
  LogStorage& operator=(const LogStorage&) = default;
  ~LogStorage() = default;
};

class LogRing final : public LogSink {
 public:
  static constexpr size_t kSector = 512;

  // buffer: capacity bytes owned by the caller (a static array; DMAMEM on the Teensy).
  LogRing(char* buffer, size_t capacity, uint32_t sync_interval_us);

  void Write(const char* data, size_t n) override;
  void Flush() override { sync_requested_ = true; }

  // Between ticks: writes whole sectors while the storage is free, then a sync when one is due
  // (the interval has passed since the last, or Flush() asked): the partial sector goes out
  // first, so a sync covers every byte written before it. Returns the bytes written.
  size_t Drain(LogStorage& storage, uint32_t now_us);
  // Everything, now (before closing the file): waits on nothing, writes all, syncs.
  size_t DrainAll(LogStorage& storage);

  size_t used() const { return used_; }
  size_t capacity() const { return capacity_; }
  uint64_t dropped_bytes() const { return dropped_; }
  uint64_t written_bytes() const { return written_; }
  uint64_t synced_bytes() const { return synced_; }  // durable: what a crash now would keep
  uint32_t write_errors() const { return write_errors_; }
  uint32_t last_sync_us() const { return last_sync_us_; }

 private:
  size_t WriteOut(LogStorage& storage, size_t n);  // n bytes from the tail, contiguous pieces

  char* buffer_;
  size_t capacity_;
  uint32_t sync_interval_us_;
  size_t head_ = 0;  // next byte written
  size_t used_ = 0;
  bool sync_requested_ = false;
  bool synced_once_ = false;
  uint32_t last_sync_us_ = 0;
  uint64_t dropped_ = 0, written_ = 0, synced_ = 0;
  uint32_t write_errors_ = 0;
};

}  // namespace tvc::fw
