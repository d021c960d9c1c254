// Processor-in-the-loop main for QEMU's mps2-an500 (Cortex-M7): the flight software takes each
// control tick's inputs from the host simulator and hands back its outputs, over ARM
// semihosting file calls on two host FIFOs named on the command line (QEMU's -append; a read
// blocks the emulated core until the host's frame is there), in the frames of
// tvc/fw/pil_frame.hpp. Each Update is timed with SysTick on the processor clock; under QEMU's
// -icount the count is proportional to the instructions executed, and a calibration loop of a
// known instruction count at start-up gives the host the factor. Logging goes to a RAM ring as
// on the Teensy (the formatting is part of the tick's cost). A frame that is not an input ('E')
// ends the run.
#include <cstddef>
#include <cstdint>

#include "../cross/m7_timed_tick.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/log_ring.hpp"
#include "tvc/fw/pil_frame.hpp"

namespace {

constexpr int kSysOpen = 0x01, kSysWrite = 0x05, kSysRead = 0x06, kSysGetCmdline = 0x15,
              kSysExit = 0x18;
constexpr uint32_t kAdpStoppedApplicationExit = 0x20026u;

int Semihost(int op, const void* arg) {
  register int r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

int Open(const char* name, int mode) {
  size_t len = 0;
  while (name[len] != '\0') ++len;
  const uint32_t args[3] = {reinterpret_cast<uint32_t>(name), static_cast<uint32_t>(mode),
                            static_cast<uint32_t>(len)};
  return Semihost(kSysOpen, args);
}

// The command line: QEMU passes the kernel's file name, then -append's text, "INPUT OUTPUT", two
// host paths (FIFOs the host made): the last two words.
char g_cmdline[1024];
bool CommandLine(const char** input, const char** output) {
  uint32_t args[2] = {reinterpret_cast<uint32_t>(g_cmdline), sizeof(g_cmdline) - 1};
  if (Semihost(kSysGetCmdline, args) != 0) return false;
  g_cmdline[sizeof(g_cmdline) - 1] = '\0';
  const char* words[2] = {nullptr, nullptr};
  for (char* p = g_cmdline; *p != '\0';) {
    while (*p == ' ') *p++ = '\0';
    if (*p == '\0') break;
    words[0] = words[1];
    words[1] = p;
    while (*p != '\0' && *p != ' ') ++p;
  }
  *input = words[0];
  *output = words[1];
  return words[0] != nullptr;
}

bool ReadAll(int handle, uint8_t* buf, size_t n) {
  while (n > 0) {
    const uint32_t args[3] = {static_cast<uint32_t>(handle), reinterpret_cast<uint32_t>(buf),
                              static_cast<uint32_t>(n)};
    const int left = Semihost(kSysRead, args);  // bytes NOT read; -1 on an error
    if (left < 0 || static_cast<size_t>(left) > n) return false;
    const size_t got = n - static_cast<size_t>(left);  // 0: nothing there yet, ask again
    buf += got;
    n -= got;
  }
  return true;
}

void WriteAll(int handle, const uint8_t* buf, size_t n) {
  const uint32_t args[3] = {static_cast<uint32_t>(handle), reinterpret_cast<uint32_t>(buf),
                            static_cast<uint32_t>(n)};
  Semihost(kSysWrite, args);
}

[[noreturn]] void Exit() {
  Semihost(kSysExit, reinterpret_cast<const void*>(kAdpStoppedApplicationExit));
  for (;;) {
  }
}

char g_ring[16384];
tvc::fw::LogRing g_log(g_ring, sizeof(g_ring), 250000u);
tvc::m7::NullStorage g_storage;

}  // namespace

extern "C" int TvcMain() {
  tvc::m7::StartCycleCounter();
  const char* input = nullptr;
  const char* output = nullptr;
  if (!CommandLine(&input, &output)) Exit();
  const int out = Open(output, 5);  // "wb"; the host opens its ends in the same order
  const int in = Open(input, 1);    // "rb": the host's frames (a blocking read: lockstep)
  if (in < 0 || out < 0) Exit();
  uint8_t hello[tvc::fw::kPilHelloBytes];
  {
    uint8_t* p = hello;
    *p++ = 'H';
    tvc::fw::pil_detail::PutU32(p, tvc::m7::Mvfr0());
    tvc::fw::pil_detail::PutU32(p, tvc::m7::CalibrationCounts());
  }
  WriteAll(out, hello, sizeof(hello));

  static tvc::fw::FlightComputer fc(tvc::fw::DefaultConfig());
  uint8_t frame_in[tvc::fw::kPilInputBytes];
  uint8_t frame_out[tvc::fw::kPilOutputBytes];
  while (ReadAll(in, frame_in, sizeof(frame_in))) {
    tvc::fw::Inputs inputs{};
    if (!tvc::fw::UnpackPilInputs(frame_in, &inputs)) break;  // 'E': the flight is over
    tvc::m7::TimedTick(fc, inputs, g_log, g_storage, frame_out);
    WriteAll(out, frame_out, sizeof(frame_out));
  }
  Exit();
}
