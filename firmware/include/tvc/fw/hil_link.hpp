// Hardware in the loop: the processor-in-the-loop frames (pil_frame.hpp) carried over a byte
// stream in the frames of serial_frame.hpp, one request and one reply per exchange, and the
// target's end of it (HilLink), which the QEMU image (firmware/hil) and the Teensy's HIL image
// (firmware/teensy/hil) share. The host's end is tuner/src/campaign/hil.cpp.
//
// Every request payload is kHilRequestBytes long, every reply kHilReplyBytes (shorter messages
// padded with zeros), so that a piece of a damaged frame can never pass for a whole one:
//   host -> target  'S' start a session: a fresh flight computer on the pad, disarmed
//                   'I' one control tick's inputs: the PIL input frame
//                   'E' end the session (the Teensy closes its log, drops the pyro gates)
//   target -> host  'H' to 'S': kHilHello (the FPU, the tick counter's rate and a calibration)
//                   'O' to 'I': the PIL output frame (outputs, the tick's counter counts, the
//                       state inside)
//                   'F' to 'E': kHilEnd (what the board's end of the link counted)
// The host numbers its requests (the frame's sequence number, one more per request, wrapping)
// and resends a request, with the same number, when no correct reply has come within its
// timeout. The target answers a repeated request (the same number and payload as the last one
// it handled: its reply was lost or late) with the reply it stored, without handling it again:
// the flight software is never stepped twice for one tick. The host ignores replies whose
// number is not its request's (a late copy of an earlier one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "tvc/fw/pil_frame.hpp"
#include "tvc/fw/serial_frame.hpp"

namespace tvc::fw {

inline constexpr size_t kHilRequestBytes = kPilInputBytes;
inline constexpr size_t kHilReplyBytes = kPilOutputBytes;
inline constexpr size_t kHilRequestFrameMax = MaxEncodedFrameBytes(kHilRequestBytes);
inline constexpr size_t kHilReplyFrameMax = MaxEncodedFrameBytes(kHilReplyBytes);

// The target's answer to 'S'.
struct HilHello {
  uint32_t mvfr0 = 0;               // the FPU's media and FP feature register 0
  uint32_t counter_hz = 0;          // the rate of the counter the 'O' frames' counts are in
  uint32_t calibration_counts = 0;  // the counter's counts for a loop of 2^21 instructions
};

inline void PackHilHello(const HilHello& h, uint8_t out[kHilReplyBytes]) {
  std::memset(out, 0, kHilReplyBytes);
  uint8_t* p = out;
  *p++ = 'H';
  pil_detail::PutU32(p, h.mvfr0);
  pil_detail::PutU32(p, h.counter_hz);
  pil_detail::PutU32(p, h.calibration_counts);
}

inline bool UnpackHilHello(const uint8_t in[kHilReplyBytes], HilHello* h) {
  const uint8_t* p = in;
  if (*p++ != 'H') return false;
  h->mvfr0 = pil_detail::GetU32(p);
  h->counter_hz = pil_detail::GetU32(p);
  h->calibration_counts = pil_detail::GetU32(p);
  return true;
}

// The target's answer to 'E': its end of the link's counts over the session.
struct HilEnd {
  uint32_t ticks = 0;    // 'I' requests handled (Updates run)
  uint32_t repeats = 0;  // repeated requests answered from the stored reply
  uint32_t dropped = 0;  // damaged frames its decoder dropped
};

inline void PackHilEnd(const HilEnd& e, uint8_t out[kHilReplyBytes]) {
  std::memset(out, 0, kHilReplyBytes);
  uint8_t* p = out;
  *p++ = 'F';
  pil_detail::PutU32(p, e.ticks);
  pil_detail::PutU32(p, e.repeats);
  pil_detail::PutU32(p, e.dropped);
}

inline bool UnpackHilEnd(const uint8_t in[kHilReplyBytes], HilEnd* e) {
  const uint8_t* p = in;
  if (*p++ != 'F') return false;
  e->ticks = pil_detail::GetU32(p);
  e->repeats = pil_detail::GetU32(p);
  e->dropped = pil_detail::GetU32(p);
  return true;
}

// A request or reply that is only its kind: the kind, then zeros.
inline void PackHilKind(char kind, uint8_t* out, size_t n) {
  std::memset(out, 0, n);
  out[0] = static_cast<uint8_t>(kind);
}

// The target's end: fed every received byte; hands out each new request once and answers
// repeats itself.
class HilLink {
 public:
  enum class Event : uint8_t {
    kNone,     // nothing to do
    kRequest,  // a new request: request() holds it; handle it, then send Reply(...)'s bytes
    kRepeat,   // a repeated request: send reply() again
    kOutside,  // a byte outside any frame (the console's): outside_byte()
  };

  HilLink() : decoder_(kHilRequestBytes) {}

  Event Feed(uint8_t byte) {
    const FrameDecoder::Result r = decoder_.Feed(byte);
    if (r == FrameDecoder::Result::kOutside) {
      outside_byte_ = byte;
      return Event::kOutside;
    }
    if (r != FrameDecoder::Result::kFrame) return Event::kNone;
    const uint8_t seq = decoder_.sequence();
    if (reply_length_ > 0 && seq == seq_ &&
        std::memcmp(decoder_.payload(), request_, kHilRequestBytes) == 0) {
      ++repeats_;
      return Event::kRepeat;
    }
    seq_ = seq;
    std::memcpy(request_, decoder_.payload(), kHilRequestBytes);
    reply_length_ = 0;
    return Event::kRequest;
  }

  const uint8_t* request() const { return request_; }
  char request_kind() const { return static_cast<char>(request_[0]); }
  uint8_t outside_byte() const { return outside_byte_; }

  // The reply to the last request (kHilReplyBytes of payload), framed with its sequence number
  // and kept for a repeat; returns the frame's bytes, *n their count.
  const uint8_t* Reply(const uint8_t payload[kHilReplyBytes], size_t* n) {
    reply_length_ = EncodeFrame(seq_, payload, kHilReplyBytes, reply_);
    *n = reply_length_;
    return reply_;
  }
  const uint8_t* reply(size_t* n) const {
    *n = reply_length_;
    return reply_;
  }

  uint32_t repeats() const { return repeats_; }
  const FrameDecoder& decoder() const { return decoder_; }

 private:
  FrameDecoder decoder_;
  uint8_t request_[kHilRequestBytes] = {};
  uint8_t seq_ = 0;
  uint8_t reply_[kHilReplyFrameMax] = {};
  size_t reply_length_ = 0;  // 0: no reply stored (nothing to repeat)
  uint8_t outside_byte_ = 0;
  uint32_t repeats_ = 0;
};

}  // namespace tvc::fw
