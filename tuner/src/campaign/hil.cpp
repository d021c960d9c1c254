#include "tvc/tuner/campaign/hil.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace tvc::tuner {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int Millis(double s) { return s <= 0.0 ? 0 : static_cast<int>(s * 1000.0) + 1; }

}  // namespace

HilTarget::HilTarget(const std::string& device, const HilOptions& options)
    : device_(device), options_(options) {
  if (!(options.timeout_s > 0.0) || options.max_tries < 1 || !(options.start_timeout_s > 0.0) ||
      options.start_tries < 1)
    throw std::runtime_error("HIL: the timeout must be positive and at least one try allowed");
  fd_ = open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw std::runtime_error(device + ": cannot open the HIL device (" + std::strerror(errno) +
                             ")");
  termios t{};
  if (!isatty(fd_) || tcgetattr(fd_, &t) != 0) {
    Close();
    throw std::runtime_error(device + ": not a serial device");
  }
  // Raw: no echo, no line editing, no translation of CR or NL, no flow control; 8N1.
  cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, B115200);
  cfsetospeed(&t, B115200);
  if (tcsetattr(fd_, TCSANOW, &t) != 0) {
    Close();
    throw std::runtime_error(device + ": cannot set the line raw (" + std::strerror(errno) + ")");
  }
  tcflush(fd_, TCIOFLUSH);  // what an earlier session left on the line

  // 'S' with a nonce: a new session is never taken for a repeat of an earlier one's start.
  uint8_t start[fw::kHilRequestBytes];
  fw::PackHilKind('S', start, sizeof(start));
  uint8_t* p = start + 1;
  fw::pil_detail::PutU32(p, static_cast<uint32_t>(getpid()));
  fw::pil_detail::PutU32(
      p, static_cast<uint32_t>(Clock::now().time_since_epoch().count() & 0xFFFFFFFFu));
  uint8_t reply[fw::kHilReplyBytes];
  try {
    start_tries_ = Exchange(start, 'H', options.start_timeout_s, options.start_tries, reply);
  } catch (const std::runtime_error&) {
    Close();
    throw;
  }
  fw::UnpackHilHello(reply, &hello_);
  if (hello_.calibration_counts == 0 || hello_.counter_hz == 0) {
    Close();
    throw std::runtime_error("HIL: " + device + ": the board's tick counter does not count");
  }
}

HilTarget::~HilTarget() {
  if (fd_ >= 0) {
    try {
      Finish();
    } catch (const std::exception&) {
      Close();
    }
  }
}

double HilTarget::instructions_per_count() const {
  return hello_.calibration_counts > 0
             ? static_cast<double>(1u << 21) / static_cast<double>(hello_.calibration_counts)
             : 0.0;
}

void HilTarget::Close() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

void HilTarget::Send(const uint8_t* frame, size_t n) {
  const Clock::time_point start = Clock::now();
  while (n > 0) {
    const ssize_t put = write(fd_, frame, n);
    if (put > 0) {
      frame += put;
      n -= static_cast<size_t>(put);
      continue;
    }
    if (put < 0 && errno == EINTR) continue;
    if (put < 0 && errno != EAGAIN && errno != EWOULDBLOCK)
      throw std::runtime_error("HIL: " + device_ + ": write failed (" + std::strerror(errno) + ")");
    // The line is full: wait for room, at most a timeout; the rest is then lost like a damaged
    // frame (the request is sent again).
    const double left = options_.timeout_s - SecondsSince(start);
    if (left <= 0.0) return;
    pollfd pfd{fd_, POLLOUT, 0};
    poll(&pfd, 1, Millis(left));
  }
}

int HilTarget::Exchange(const uint8_t* payload, char reply_kind, double timeout_s, int tries,
                        uint8_t reply[fw::kHilReplyBytes]) {
  uint8_t frame[fw::kHilRequestFrameMax];
  const size_t n = fw::EncodeFrame(seq_, payload, fw::kHilRequestBytes, frame);
  for (int attempt = 0; attempt < tries; ++attempt) {
    Send(frame, n);
    const Clock::time_point sent = Clock::now();
    bool answered = false;
    while (!answered) {
      const double left = timeout_s - SecondsSince(sent);
      if (left <= 0.0) break;
      pollfd pfd{fd_, POLLIN, 0};
      const int ready = poll(&pfd, 1, Millis(left));
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0)
        throw std::runtime_error("HIL: " + device_ + ": poll failed (" + std::strerror(errno) +
                                 ")");
      if (ready == 0) break;
      if ((pfd.revents & (POLLERR | POLLNVAL)) != 0)
        throw std::runtime_error("HIL: " + device_ + ": the device failed");
      uint8_t buf[512];
      const ssize_t got = read(fd_, buf, sizeof(buf));
      if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
      if (got < 0 && errno == EIO) {
        // A pty whose other end is not open (yet): wait a little, as for silence.
        poll(nullptr, 0, 10);
        continue;
      }
      if (got <= 0)
        throw std::runtime_error("HIL: " + device_ + ": the device closed" +
                                 (got < 0 ? std::string(" (") + std::strerror(errno) + ")" : ""));
      // The whole chunk: a late copy of an earlier reply, console text, then ours, in any order.
      for (ssize_t i = 0; i < got; ++i) {
        const uint8_t b = buf[i];
        const fw::FrameDecoder::Result r = decoder_.Feed(b);
        if (r == fw::FrameDecoder::Result::kFrame) {
          if (decoder_.sequence() == seq_ && decoder_.payload()[0] == reply_kind) {
            std::memcpy(reply, decoder_.payload(), fw::kHilReplyBytes);
            answered = true;
          } else {
            ++stale_;
          }
        } else if (r == fw::FrameDecoder::Result::kOutside) {
          if (b == '\n') {
            if (!line_.empty() && line_printable_) board_lines_.push_back(line_);
            line_.clear();
            line_printable_ = true;
          } else if (b != '\r') {
            if (b < 0x20 || b > 0x7E) line_printable_ = false;
            if (line_.size() < 200) line_.push_back(static_cast<char>(b));
          }
        }
      }
    }
    if (answered) {
      seq_ = static_cast<uint8_t>(seq_ + 1);
      return attempt + 1;
    }
  }
  throw std::runtime_error("HIL: " + device_ + ": no reply to request " + std::to_string(seq_) +
                           " ('" + std::string(1, static_cast<char>(payload[0])) + "') after " +
                           std::to_string(tries) + " tries of " +
                           std::to_string(Millis(timeout_s) - 1) + " ms");
}

fw::Outputs HilTarget::Update(const fw::Inputs& in, fw::PilInternals* internals) {
  if (fd_ < 0) throw std::runtime_error("HIL: the session is over");
  uint8_t request[fw::kHilRequestBytes];
  fw::PackPilInputs(in, request);
  uint8_t reply[fw::kHilReplyBytes];
  const Clock::time_point start = Clock::now();
  const int sent = Exchange(request, 'O', options_.timeout_s, options_.max_tries, reply);
  round_trip_s_.push_back(SecondsSince(start));
  retried_.push_back(sent > 1);
  retries_ += sent - 1;
  fw::Outputs out{};
  uint32_t counts = 0;
  fw::PilInternals k{};
  if (!fw::UnpackPilOutputs(reply, &out, &counts, &k))
    throw std::runtime_error("HIL: " + device_ + ": a malformed output frame");
  counts_.push_back(counts);
  if (internals) *internals = k;
  return out;
}

bool HilTarget::Finish() {
  if (fd_ < 0) return false;
  uint8_t end[fw::kHilRequestBytes];
  fw::PackHilKind('E', end, sizeof(end));
  uint8_t reply[fw::kHilReplyBytes];
  bool ok = true;
  try {
    // The board writes out and closes its log first (on a Teensy's SD card: some time).
    Exchange(end, 'F', std::max(options_.timeout_s, 2.0), std::min(options_.max_tries, 3), reply);
    fw::UnpackHilEnd(reply, &end_);
  } catch (const std::runtime_error&) {
    ok = false;
  }
  Close();
  return ok;
}

}  // namespace tvc::tuner
