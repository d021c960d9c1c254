// Hardware in the loop: the flight software on a board at the other end of a serial line (a
// Teensy's USB serial, /dev/ttyACM0; QEMU's emulated UART on a pty), stepped in lockstep with the
// simulator. HilTarget opens the device raw (8N1, no echo, 115200 baud where a rate applies),
// starts a session on the board (a fresh flight computer) and exchanges one request and one
// reply per control tick in the frames of tvc/fw/hil_link.hpp, resending a request (the same
// sequence number: the board answers a repeat from its stored reply, never stepping twice) when
// no correct reply has come within the timeout.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tvc/fw/hal.hpp"
#include "tvc/fw/hil_link.hpp"
#include "tvc/fw/pil_frame.hpp"
#include "tvc/fw/serial_frame.hpp"

namespace tvc::tuner {

struct HilOptions {
  double timeout_s = 0.2;  // per request, before it is sent again
  int max_tries = 20;      // per request; then the board is taken for gone
  // The session's start: a board that has just been plugged in or a QEMU whose pty was just
  // opened (QEMU looks for a reader once a second) may miss the first requests.
  double start_timeout_s = 0.5;
  int start_tries = 20;
};

class HilTarget {
 public:
  // Opens the device and starts a session; throws std::runtime_error naming what failed (no
  // such device, not a terminal, no answer).
  explicit HilTarget(const std::string& device, const HilOptions& options = {});
  ~HilTarget();
  HilTarget(const HilTarget&) = delete;
  HilTarget& operator=(const HilTarget&) = delete;

  // One control tick; `internals` (nullable) receives the state the outputs rest on.
  fw::Outputs Update(const fw::Inputs& in, fw::PilInternals* internals = nullptr);
  // Ends the session (the board closes its log and drops its pyro gates) and the device. False
  // if the board did not confirm the end.
  bool Finish();

  const fw::HilHello& hello() const { return hello_; }
  const fw::HilEnd& end() const { return end_; }  // the board's counts, after Finish
  // Instructions per counter count (the board's calibration loop of 2^21 instructions).
  double instructions_per_count() const;
  // Per tick: the board's counts for the tick (its counter_hz clock), the wall time from the
  // request's first sending to its reply, whether it had to be sent again.
  const std::vector<uint32_t>& counts() const { return counts_; }
  const std::vector<double>& round_trip_s() const { return round_trip_s_; }
  const std::vector<bool>& retried() const { return retried_; }
  long retries() const { return retries_; }         // tick requests sent again
  int start_tries() const { return start_tries_; }  // sendings of the session's start
  // Frames dropped as damaged, bytes outside frames, replies with another sequence number.
  uint32_t dropped_frames() const { return decoder_.dropped(); }
  uint32_t outside_bytes() const { return decoder_.outside(); }
  long stale_replies() const { return stale_; }
  // Lines of text the board sent outside frames (its console), printable ASCII only.
  const std::vector<std::string>& board_lines() const { return board_lines_; }

 private:
  // Sends `payload` as request number seq_ until the reply of that number and kind comes.
  // Returns the sendings it took.
  int Exchange(const uint8_t* payload, char reply_kind, double timeout_s, int tries,
               uint8_t reply[fw::kHilReplyBytes]);
  void Send(const uint8_t* frame, size_t n);
  void Close();

  std::string device_;
  int fd_ = -1;
  HilOptions options_;
  fw::FrameDecoder decoder_{fw::kHilReplyBytes};
  uint8_t seq_ = 0;
  fw::HilHello hello_;
  fw::HilEnd end_;
  std::vector<uint32_t> counts_;
  std::vector<double> round_trip_s_;
  std::vector<bool> retried_;
  long retries_ = 0;
  int start_tries_ = 0;
  long stale_ = 0;
  std::string line_;
  bool line_printable_ = true;
  std::vector<std::string> board_lines_;
};

}  // namespace tvc::tuner
