// Frames over a byte stream (a UART, USB serial, a pty), for hardware in the loop (hil_link.hpp):
// SLIP/HDLC-style byte stuffing around a length, a sequence number, the payload and a CRC.
//
//   0xC0 | len | seq | payload (len bytes) | crc_hi | crc_lo | 0xC1
//
// 0xC0 opens a frame, 0xC1 closes it. Between them every 0xC0, 0xC1 or 0xDB is sent as 0xDB
// followed by the byte XOR 0x20, so a marker on the line is always a frame boundary: an opening
// marker starts a new frame wherever it comes (what came before it in an unclosed frame is
// dropped), and a receiver that lost its place (a dropped, changed or added byte) is back in step
// at the next opening marker: the frame after a damaged one is always decoded. The markers are
// never in ASCII or UTF-8 text, so text outside frames (the Teensy's bench console shares its
// USB serial with the frames) never opens one. The CRC is CRC-16/CCITT-FALSE (polynomial 0x1021,
// initial value 0xFFFF, no reflection; check value 0x29B1 for "123456789") over len, seq and the
// payload, sent high byte first. A frame is accepted on its closing marker when the bytes since
// its opening marker are exactly len + 4, every escape is a stuffed marker or escape, and the
// CRC matches. A single damaged byte is then always caught: a changed byte by the CRC (it
// detects every error burst of up to 16 bits), a dropped or added one by the count (a dropped
// escape leaves a changed byte, caught by the CRC), a lost marker by the next opening marker, a
// byte turned into a marker splits the frame into two shorter pieces, which the count or, with an
// expected length (FrameDecoder's constructor), the length rejects. Bytes outside any frame
// (before an opening marker, after a closing one) are handed back to the caller.
// Header-only, no heap: the same code runs on the host, the emulated and the real Cortex-M7.
#pragma once

#include <cstddef>
#include <cstdint>

namespace tvc::fw {

inline constexpr uint8_t kFrameOpen = 0xC0;
inline constexpr uint8_t kFrameClose = 0xC1;
inline constexpr uint8_t kFrameEscape = 0xDB;
inline constexpr uint8_t kFrameEscapeXor = 0x20;
inline constexpr size_t kFrameMaxPayload = 255;  // the length is one byte
// len, seq and the two CRC bytes.
inline constexpr size_t kFrameOverhead = 4;

// Bytes EncodeFrame writes at most for an n-byte payload: two markers and every byte escaped.
constexpr size_t MaxEncodedFrameBytes(size_t n) { return 2 + 2 * (n + kFrameOverhead); }

// CRC-16/CCITT-FALSE, continued from `crc` (0xFFFF to start).
inline uint16_t Crc16Ccitt(const uint8_t* data, size_t n, uint16_t crc = 0xFFFFu) {
  for (size_t i = 0; i < n; ++i) {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(data[i]) << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000u) != 0 ? static_cast<uint16_t>((crc << 1) ^ 0x1021u)
                                 : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

namespace frame_detail {
inline bool Special(uint8_t b) { return b == kFrameOpen || b == kFrameClose || b == kFrameEscape; }
inline void Put(uint8_t b, uint8_t* out, size_t* n) {
  if (Special(b)) {
    out[(*n)++] = kFrameEscape;
    out[(*n)++] = static_cast<uint8_t>(b ^ kFrameEscapeXor);
  } else {
    out[(*n)++] = b;
  }
}
}  // namespace frame_detail

// Writes the frame of `payload` (n <= kFrameMaxPayload bytes) with sequence number `seq` into
// `out` (room for MaxEncodedFrameBytes(n)); returns the bytes written, 0 if n is too long.
inline size_t EncodeFrame(uint8_t seq, const uint8_t* payload, size_t n, uint8_t* out) {
  if (n > kFrameMaxPayload) return 0;
  const uint8_t head[2] = {static_cast<uint8_t>(n), seq};
  const uint16_t crc = Crc16Ccitt(payload, n, Crc16Ccitt(head, 2));
  size_t k = 0;
  out[k++] = kFrameOpen;
  frame_detail::Put(head[0], out, &k);
  frame_detail::Put(head[1], out, &k);
  for (size_t i = 0; i < n; ++i) frame_detail::Put(payload[i], out, &k);
  frame_detail::Put(static_cast<uint8_t>(crc >> 8), out, &k);
  frame_detail::Put(static_cast<uint8_t>(crc & 0xFFu), out, &k);
  out[k++] = kFrameClose;
  return k;
}

// Fed one received byte at a time. A frame is handed out (kFrame; payload(), length() and
// sequence() hold it until the next Feed) on its closing marker; a damaged one is counted in
// dropped().
class FrameDecoder {
 public:
  enum class Result : uint8_t {
    kNone,     // part of a frame, or a marker
    kFrame,    // a frame is complete and correct
    kOutside,  // the byte lies outside any frame: the caller's (e.g. console text)
  };

  // expected_length > 0: only frames with a payload of exactly that many bytes are accepted
  // (every frame of a link has one size: a piece of a frame can never pass for a whole one).
  explicit FrameDecoder(size_t expected_length = 0) : expected_(expected_length) {}

  Result Feed(uint8_t byte) {
    if (byte == kFrameOpen) {
      if (state_ != State::kOutside) ++dropped_;  // an unclosed frame
      state_ = State::kBody;
      n_ = 0;
      bad_ = false;
      return Result::kNone;
    }
    if (byte == kFrameClose) {
      if (state_ == State::kOutside) return Result::kNone;  // the end of a frame not seen
      const bool ok = state_ == State::kBody && Complete();
      state_ = State::kOutside;
      if (!ok) {
        ++dropped_;
        return Result::kNone;
      }
      ++frames_;
      return Result::kFrame;
    }
    if (state_ == State::kOutside) {
      ++outside_;
      return Result::kOutside;
    }
    if (state_ == State::kEscape) {
      byte = static_cast<uint8_t>(byte ^ kFrameEscapeXor);
      if (!frame_detail::Special(byte)) bad_ = true;  // not a stuffed byte
      state_ = State::kBody;
    } else if (byte == kFrameEscape) {
      state_ = State::kEscape;
      return Result::kNone;
    }
    if (n_ == sizeof(buf_)) {  // longer than any frame: not one
      bad_ = true;
      return Result::kNone;
    }
    buf_[n_++] = byte;
    return Result::kNone;
  }

  const uint8_t* payload() const { return buf_ + 2; }
  size_t length() const { return buf_[0]; }
  uint8_t sequence() const { return buf_[1]; }
  // Frames accepted, frames dropped as damaged, bytes seen outside frames.
  uint32_t frames() const { return frames_; }
  uint32_t dropped() const { return dropped_; }
  uint32_t outside() const { return outside_; }

 private:
  enum class State : uint8_t { kOutside, kBody, kEscape };

  bool Complete() const {
    if (bad_ || n_ < kFrameOverhead || buf_[0] != n_ - kFrameOverhead) return false;
    if (expected_ != 0 && buf_[0] != expected_) return false;
    const uint16_t crc = Crc16Ccitt(buf_, n_ - 2);
    return buf_[n_ - 2] == (crc >> 8) && buf_[n_ - 1] == (crc & 0xFFu);
  }

  uint8_t buf_[kFrameMaxPayload + kFrameOverhead] = {};
  size_t n_ = 0;
  size_t expected_;
  State state_ = State::kOutside;
  bool bad_ = false;
  uint32_t frames_ = 0, dropped_ = 0, outside_ = 0;
};

}  // namespace tvc::fw
