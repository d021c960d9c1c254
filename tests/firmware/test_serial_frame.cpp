// Frames over a byte stream (serial_frame.hpp) and the HIL link's target end (hil_link.hpp): the
// round trip, every single-byte corruption, drop and insertion of a frame caught with the next
// frame decoded, garbage between frames skipped, repeated requests answered from the stored
// reply, and a lossy line on which every tick is handled exactly once.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "tvc/fw/hil_link.hpp"
#include "tvc/fw/serial_frame.hpp"

namespace tvc::fw {
namespace {

using Bytes = std::vector<uint8_t>;

struct Decoded {
  uint8_t seq;
  Bytes payload;
  bool operator==(const Decoded& o) const { return seq == o.seq && payload == o.payload; }
};

Bytes Encode(uint8_t seq, const Bytes& payload) {
  Bytes out(MaxEncodedFrameBytes(payload.size()));
  out.resize(EncodeFrame(seq, payload.data(), payload.size(), out.data()));
  return out;
}

std::vector<Decoded> DecodeAll(FrameDecoder& d, const Bytes& stream, Bytes* outside = nullptr) {
  std::vector<Decoded> frames;
  for (uint8_t b : stream) {
    const FrameDecoder::Result r = d.Feed(b);
    if (r == FrameDecoder::Result::kFrame)
      frames.push_back({d.sequence(), Bytes(d.payload(), d.payload() + d.length())});
    if (r == FrameDecoder::Result::kOutside && outside) outside->push_back(b);
  }
  return frames;
}

// A payload of `n` bytes rich in flags and escapes.
Bytes Payload(size_t n, int salt) {
  Bytes p(n);
  for (size_t i = 0; i < n; ++i) {
    const int k = static_cast<int>(i) * 37 + salt;
    p[i] = k % 5 == 0   ? kFrameOpen
           : k % 7 == 0 ? kFrameEscape
           : k % 9 == 0 ? kFrameClose
                        : static_cast<uint8_t>(k * 11);
  }
  return p;
}

// A small deterministic generator (the tests must not depend on the library's).
struct Lcg {
  uint32_t s;
  uint32_t Next() {
    s = s * 1664525u + 1013904223u;
    return s >> 8;
  }
};

TEST(SerialFrame, Crc16CcittFalseCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(Crc16Ccitt(reinterpret_cast<const uint8_t*>(text), 9), 0x29B1u);
}

TEST(SerialFrame, RoundTripEveryLengthAndSequenceNumber) {
  FrameDecoder d;
  Bytes stream;
  std::vector<Decoded> sent;
  for (size_t n = 0; n <= kFrameMaxPayload; ++n) {
    const uint8_t seq = static_cast<uint8_t>(n * 7 + 3);
    const Bytes p = Payload(n, static_cast<int>(n));
    const Bytes f = Encode(seq, p);
    EXPECT_LE(f.size(), MaxEncodedFrameBytes(n));
    // The markers only at the ends.
    for (size_t i = 1; i + 1 < f.size(); ++i) {
      ASSERT_NE(f[i], kFrameOpen);
      ASSERT_NE(f[i], kFrameClose);
    }
    stream.insert(stream.end(), f.begin(), f.end());
    sent.push_back({seq, p});
  }
  EXPECT_EQ(DecodeAll(d, stream), sent);
  EXPECT_EQ(d.dropped(), 0u);
  EXPECT_EQ(d.outside(), 0u);
  Bytes too_long(kFrameMaxPayload + 1);
  Bytes out(MaxEncodedFrameBytes(too_long.size()));
  EXPECT_EQ(EncodeFrame(0, too_long.data(), too_long.size(), out.data()), 0u);
}

TEST(SerialFrame, WorstCaseSizeIsEveryByteEscaped) {
  const Bytes p(kHilRequestBytes, kFrameOpen);
  // The length (64) and sequence number are plain; the CRC may or may not need escaping.
  const Bytes f = Encode(1, p);
  EXPECT_GE(f.size(), 2 + 2 + 2 * p.size() + 2);
  EXPECT_LE(f.size(), MaxEncodedFrameBytes(p.size()));
}

// The frame F, damaged, followed by a good frame G: G and nothing else is decoded, or, when the
// fault left F's bytes whole (`intact`: a byte added before its opening marker, a second opening
// marker), F unchanged and then G.
void ExpectNext(const Bytes& damaged, const Decoded& f, const Bytes& next, const Decoded& g,
                size_t expected_length, bool intact, const std::string& what) {
  FrameDecoder d(expected_length);
  Bytes stream = damaged;
  stream.insert(stream.end(), next.begin(), next.end());
  const std::vector<Decoded> got = DecodeAll(d, stream);
  const std::vector<Decoded> want = intact ? std::vector<Decoded>{f, g} : std::vector<Decoded>{g};
  ASSERT_EQ(got, want) << what;
}

class EverySingleByteFault : public ::testing::TestWithParam<size_t> {};

TEST_P(EverySingleByteFault, IsCaughtAndTheNextFrameDecoded) {
  const size_t expected = GetParam();                            // 0: any length accepted
  const Decoded fd{kFrameEscape, Payload(kHilRequestBytes, 1)};  // a number escaped too
  const Bytes f = Encode(fd.seq, fd.payload);
  const Decoded want{kFrameOpen, Payload(kHilRequestBytes, 2)};
  const Bytes g = Encode(want.seq, want.payload);
  for (size_t i = 0; i < f.size(); ++i) {
    for (int v = 0; v < 256; ++v) {
      if (v == f[i]) continue;
      Bytes changed = f;
      changed[i] = static_cast<uint8_t>(v);
      ExpectNext(changed, fd, g, want, expected, false,
                 "byte " + std::to_string(i) + " changed to " + std::to_string(v));
      Bytes added = f;
      added.insert(added.begin() + static_cast<long>(i), static_cast<uint8_t>(v));
      const bool intact = i == 0 || (i == 1 && v == kFrameOpen);
      ExpectNext(added, fd, g, want, expected, intact,
                 "byte " + std::to_string(v) + " added at " + std::to_string(i));
    }
    Bytes dropped = f;
    dropped.erase(dropped.begin() + static_cast<long>(i));
    ExpectNext(dropped, fd, g, want, expected, false, "byte " + std::to_string(i) + " dropped");
  }
}

INSTANTIATE_TEST_SUITE_P(AnyOrExpectedLength, EverySingleByteFault,
                         ::testing::Values(size_t{0}, kHilRequestBytes));

TEST(SerialFrame, GarbageBetweenFramesIsSkipped) {
  Lcg rng{12345u};
  FrameDecoder d(kHilReplyBytes);
  Bytes stream;
  std::vector<Decoded> sent;
  for (int k = 0; k < 200; ++k) {
    const size_t junk = rng.Next() % 300;  // up to 300 bytes, half of them markers or escapes
    for (size_t i = 0; i < junk; ++i) {
      const uint32_t r = rng.Next();
      stream.push_back(r % 6 == 0   ? kFrameOpen
                       : r % 6 == 1 ? kFrameClose
                       : r % 6 == 2 ? kFrameEscape
                                    : static_cast<uint8_t>(r >> 8));
    }
    const Decoded f{static_cast<uint8_t>(k), Payload(kHilReplyBytes, k)};
    const Bytes e = Encode(f.seq, f.payload);
    stream.insert(stream.end(), e.begin(), e.end());
    sent.push_back(f);
  }
  EXPECT_EQ(DecodeAll(d, stream), sent);
  EXPECT_GT(d.dropped(), 0u);
}

TEST(SerialFrame, TextOutsideFramesIsHandedBack) {
  FrameDecoder d;
  const std::string before = "status\r\n", after = "arm confirm\n";
  Bytes stream(before.begin(), before.end());
  const Bytes f = Encode(9, Payload(20, 3));
  stream.insert(stream.end(), f.begin(), f.end());
  stream.insert(stream.end(), after.begin(), after.end());
  Bytes outside;
  const std::vector<Decoded> got = DecodeAll(d, stream, &outside);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(std::string(outside.begin(), outside.end()), before + after);
}

TEST(SerialFrame, AnOverlongRunIsNotAFrame) {
  FrameDecoder d;
  Bytes stream(1 + 2 * kFrameMaxPayload, 'x');
  stream[0] = kFrameOpen;
  const Decoded want{4, Payload(10, 4)};
  const Bytes f = Encode(want.seq, want.payload);
  stream.insert(stream.end(), f.begin(), f.end());
  const std::vector<Decoded> got = DecodeAll(d, stream);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], want);
  EXPECT_EQ(d.dropped(), 1u);
}

Bytes Request(char kind, int salt) {
  Bytes p = Payload(kHilRequestBytes, salt);
  p[0] = static_cast<uint8_t>(kind);
  return p;
}

// Feeds a frame to the link; the last event.
HilLink::Event FeedFrame(HilLink& link, const Bytes& frame) {
  HilLink::Event last = HilLink::Event::kNone;
  for (uint8_t b : frame) {
    const HilLink::Event e = link.Feed(b);
    if (e != HilLink::Event::kNone) last = e;
  }
  return last;
}

TEST(HilLink, ARepeatedRequestIsAnsweredFromTheStoredReply) {
  HilLink link;
  const Bytes a = Request('I', 1);
  ASSERT_EQ(FeedFrame(link, Encode(10, a)), HilLink::Event::kRequest);
  EXPECT_EQ(Bytes(link.request(), link.request() + kHilRequestBytes), a);
  Bytes reply(kHilReplyBytes, 0);
  reply[0] = 'O';
  reply[5] = kFrameClose;
  size_t n = 0;
  const uint8_t* r = link.Reply(reply.data(), &n);
  const Bytes sent(r, r + n);
  // The host resends the same request: the stored reply again, not a second request.
  EXPECT_EQ(FeedFrame(link, Encode(10, a)), HilLink::Event::kRepeat);
  size_t m = 0;
  const uint8_t* again = link.reply(&m);
  EXPECT_EQ(Bytes(again, again + m), sent);
  EXPECT_EQ(link.repeats(), 1u);
  // The reply decodes with the request's sequence number.
  FrameDecoder host(kHilReplyBytes);
  const std::vector<Decoded> got = DecodeAll(host, sent);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], (Decoded{10, reply}));
  // The next sequence number is a new request even with the same payload, and so is the same
  // number with another payload (a new session's start after the host was restarted).
  EXPECT_EQ(FeedFrame(link, Encode(11, a)), HilLink::Event::kRequest);
  link.Reply(reply.data(), &n);
  EXPECT_EQ(FeedFrame(link, Encode(11, Request('S', 0))), HilLink::Event::kRequest);
  EXPECT_EQ(link.request_kind(), 'S');
}

TEST(HilLink, AFrameOfAnotherLengthIsNotARequest) {
  HilLink link;
  EXPECT_EQ(FeedFrame(link, Encode(1, Bytes(kHilRequestBytes - 1, 'I'))), HilLink::Event::kNone);
  EXPECT_EQ(FeedFrame(link, Encode(1, Bytes(kHilRequestBytes + 1, 'I'))), HilLink::Event::kNone);
  EXPECT_EQ(link.decoder().dropped(), 2u);
}

TEST(HilLink, HelloRoundTrip) {
  const HilHello h{0x10110221u, 600000000u, 1048600u};
  uint8_t buf[kHilReplyBytes];
  PackHilHello(h, buf);
  HilHello back;
  ASSERT_TRUE(UnpackHilHello(buf, &back));
  EXPECT_EQ(back.mvfr0, h.mvfr0);
  EXPECT_EQ(back.counter_hz, h.counter_hz);
  EXPECT_EQ(back.calibration_counts, h.calibration_counts);
  PackHilKind('F', buf, sizeof(buf));
  EXPECT_FALSE(UnpackHilHello(buf, &back));
}

// A line that damages one byte in every `every` (dropped, flipped or doubled in turn), both
// ways. The host resends a request until it gets the reply with its number; the target counts
// the ticks it handles. Every tick is handled exactly once and every reply is the right one.
TEST(HilLink, ALossyLineHandlesEveryTickExactlyOnce) {
  struct Line {
    int every, count = 0, faults = 0;
    Bytes Carry(const Bytes& in) {
      Bytes out;
      for (uint8_t b : in) {
        if (++count % every != 0) {
          out.push_back(b);
          continue;
        }
        switch (faults++ % 3) {
          case 0:
            break;  // dropped
          case 1:
            out.push_back(static_cast<uint8_t>(b ^ 0x10));
            break;
          default:
            out.push_back(b);
            out.push_back(b);
        }
      }
      return out;
    }
  };
  for (int every : {151, 211, 401, 997}) {  // longer than a frame, or nothing gets through
    Line up{every}, down{every + 3};
    HilLink link;
    FrameDecoder host(kHilReplyBytes);
    int handled = 0, retries = 0;
    std::vector<int> handled_tick;
    for (int tick = 0; tick < 300; ++tick) {
      const uint8_t seq = static_cast<uint8_t>(tick);
      Bytes req = Request('I', tick);
      req[1] = static_cast<uint8_t>(tick);
      bool answered = false;
      for (int attempt = 0; attempt < 50 && !answered; ++attempt) {
        if (attempt > 0) ++retries;
        Bytes replies;
        for (uint8_t b : up.Carry(Encode(seq, req))) {
          const HilLink::Event e = link.Feed(b);
          size_t n = 0;
          const uint8_t* r = nullptr;
          if (e == HilLink::Event::kRequest) {
            ++handled;
            handled_tick.push_back(link.request()[1]);
            Bytes reply(kHilReplyBytes, 0);
            reply[0] = 'O';
            reply[1] = link.request()[1];
            r = link.Reply(reply.data(), &n);
          } else if (e == HilLink::Event::kRepeat) {
            r = link.reply(&n);
          }
          if (r) replies.insert(replies.end(), r, r + n);
        }
        for (const Decoded& d : DecodeAll(host, down.Carry(replies))) {
          if (d.seq == seq) {
            EXPECT_EQ(d.payload[1], seq);
            answered = true;
          }
        }
      }
      ASSERT_TRUE(answered) << "tick " << tick << ", a fault every " << every;
    }
    EXPECT_EQ(handled, 300) << "a fault every " << every;
    for (int i = 0; i < static_cast<int>(handled_tick.size()); ++i)
      EXPECT_EQ(handled_tick[static_cast<size_t>(i)], i % 256);
    EXPECT_GT(retries, 0) << "a fault every " << every;
  }
}

}  // namespace
}  // namespace tvc::fw
