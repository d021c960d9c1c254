#include "tvc/fw/log_ring.hpp"

namespace tvc::fw {

LogRing::LogRing(char* buffer, size_t capacity, uint32_t sync_interval_us)
    : buffer_(buffer),
      capacity_(buffer != nullptr ? capacity : 0),
      sync_interval_us_(sync_interval_us) {}

void LogRing::Write(const char* data, size_t n) {
  // All or nothing: a row cut in half would be a malformed line in the log.
  if (n > capacity_ - used_) {
    dropped_ += n;
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    buffer_[head_] = data[i];
    head_ = head_ + 1 == capacity_ ? 0 : head_ + 1;
  }
  used_ += n;
}

size_t LogRing::WriteOut(LogStorage& storage, size_t n) {
  size_t done = 0;
  while (done < n) {
    const size_t tail = (head_ + capacity_ - used_) % capacity_;
    const size_t run = capacity_ - tail < n - done ? capacity_ - tail : n - done;
    const size_t w = storage.Write(buffer_ + tail, run);
    used_ -= w;
    done += w;
    written_ += w;
    if (w < run) {
      ++write_errors_;
      break;
    }
  }
  return done;
}

size_t LogRing::Drain(LogStorage& storage, uint32_t now_us) {
  size_t done = 0;
  while (used_ >= kSector && !storage.Busy()) {
    const size_t w = WriteOut(storage, kSector);
    done += w;
    if (w < kSector) return done;
  }
  const bool due = !synced_once_ || now_us - last_sync_us_ >= sync_interval_us_;
  if ((due || sync_requested_) && !storage.Busy()) {
    if (used_ == 0 && written_ == synced_) {  // nothing new: no card operation
      sync_requested_ = false;
      synced_once_ = true;
      last_sync_us_ = now_us;
      return done;
    }
    if (used_ > 0) {
      const size_t n = used_;
      const size_t w = WriteOut(storage, n);
      done += w;
      if (w < n) return done;
    }
    if (storage.Sync()) {
      synced_ = written_;
    } else {
      ++write_errors_;
    }
    sync_requested_ = false;
    synced_once_ = true;
    last_sync_us_ = now_us;
  }
  return done;
}

size_t LogRing::DrainAll(LogStorage& storage) {
  const size_t done = used_ > 0 ? WriteOut(storage, used_) : 0;
  if (storage.Sync()) {
    synced_ = written_;
  } else {
    ++write_errors_;
  }
  sync_requested_ = false;
  return done;
}

}  // namespace tvc::fw
