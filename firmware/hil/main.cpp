// Hardware-in-the-loop main for QEMU's mps2-an500 (Cortex-M7): the flight software takes each
// control tick's inputs from the host simulator and hands back its outputs in the HIL frames of
// tvc/fw/hil_link.hpp over the board's CMSDK APB UART0 (QEMU's first -serial), polled: the
// emulated stand-in for a Teensy on a USB serial line (firmware/teensy/hil). A session ('S')
// starts a fresh flight computer; each 'I' is one Update, timed with SysTick on the processor
// clock as in the PIL image (firmware/pil), the counts sent back in the reply; a repeated request
// gets the stored reply and steps nothing; 'E' ends the session and the image waits for the next
// one. Logging goes to a RAM ring as on the Teensy (the formatting is part of the tick's cost).
#include <cstddef>
#include <cstdint>

#include "../cross/m7_timed_tick.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/hil_link.hpp"
#include "tvc/fw/log_ring.hpp"
#include "tvc/fw/pil_frame.hpp"

namespace {

// CMSDK APB UART0: DATA, STATE (bit 0 TX full, bit 1 RX full), CTRL (bit 0 TX, bit 1 RX
// enable, bit 3 RX interrupt), INTSTATUS (bit 1 RX, write 1 to clear), BAUDDIV (QEMU takes no
// time per byte; set for a 115200 baud line at 25 MHz). Its RX interrupt is the NVIC's IRQ 0.
volatile uint32_t* const kUartData = reinterpret_cast<volatile uint32_t*>(0x40004000u);
volatile uint32_t* const kUartState = reinterpret_cast<volatile uint32_t*>(0x40004004u);
volatile uint32_t* const kUartCtrl = reinterpret_cast<volatile uint32_t*>(0x40004008u);
volatile uint32_t* const kUartIntStatus = reinterpret_cast<volatile uint32_t*>(0x4000400Cu);
volatile uint32_t* const kUartBauddiv = reinterpret_cast<volatile uint32_t*>(0x40004010u);
volatile uint32_t* const kNvicIser0 = reinterpret_cast<volatile uint32_t*>(0xE000E100u);
volatile uint32_t* const kScbVtor = reinterpret_cast<volatile uint32_t*>(0xE000ED08u);
constexpr uint32_t kClock_hz = 25000000u;  // the board's system clock: SysTick's counter

extern "C" void Default_Handler();
extern "C" void Reset_Handler();
extern "C" void UartRxHandler() { *kUartIntStatus = 2u; }  // only wakes the core

// The start-up's table has the core's exceptions only; this one adds IRQ 0 (16 + 0), aligned to
// its size rounded up to a power of two as VTOR requires.
alignas(128) void (*g_vectors[32])() = {};

void UartBegin() {
  for (auto& v : g_vectors) v = Default_Handler;
  g_vectors[1] = Reset_Handler;
  g_vectors[16] = UartRxHandler;
  *kScbVtor = reinterpret_cast<uint32_t>(g_vectors);
  *kUartBauddiv = kClock_hz / 115200u;
  *kUartCtrl = 1u | 2u | 8u;
  *kNvicIser0 = 1u;
  asm volatile("dsb\n isb" ::: "memory");
}

// Polled, but asleep between bytes (WFI until the RX interrupt) rather than spinning on the
// UART's register: QEMU then takes about half a host core instead of a whole one, for about the
// same round trip. Interrupts are masked around the check so that a byte arriving just before
// the WFI still wakes it (a pending interrupt ends a WFI whatever PRIMASK says).
uint8_t UartGet() {
  while ((*kUartState & 2u) == 0u) {
    asm volatile("cpsid i" ::: "memory");
    if ((*kUartState & 2u) == 0u) asm volatile("wfi" ::: "memory");
    asm volatile("cpsie i\n isb" ::: "memory");
  }
  return static_cast<uint8_t>(*kUartData);
}

void UartPut(const uint8_t* p, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    while ((*kUartState & 1u) != 0u) {
    }
    *kUartData = p[i];
  }
}

char g_ring[16384];
tvc::fw::LogRing g_log(g_ring, sizeof(g_ring), 250000u);
tvc::m7::NullStorage g_storage;

tvc::fw::HilLink g_link;

}  // namespace

extern "C" int TvcMain() {
  tvc::m7::StartCycleCounter();
  UartBegin();
  const tvc::fw::HilHello hello{tvc::m7::Mvfr0(), kClock_hz, tvc::m7::CalibrationCounts()};

  static tvc::fw::FlightComputer fc(tvc::fw::DefaultConfig());
  tvc::fw::HilEnd session;  // this session's counts, from the link's running ones
  uint32_t repeats_at_start = 0, dropped_at_start = 0;
  uint8_t reply[tvc::fw::kHilReplyBytes];
  for (;;) {
    const tvc::fw::HilLink::Event event = g_link.Feed(UartGet());
    size_t n = 0;
    if (event == tvc::fw::HilLink::Event::kRepeat) {
      const uint8_t* again = g_link.reply(&n);
      UartPut(again, n);
      continue;
    }
    if (event != tvc::fw::HilLink::Event::kRequest) continue;
    switch (g_link.request_kind()) {
      case 'S':  // a new flight on the pad
        fc = tvc::fw::FlightComputer(tvc::fw::DefaultConfig());
        session = tvc::fw::HilEnd{};
        repeats_at_start = g_link.repeats();
        dropped_at_start = g_link.decoder().dropped();
        tvc::fw::PackHilHello(hello, reply);
        break;
      case 'I': {
        tvc::fw::Inputs inputs{};
        tvc::fw::UnpackPilInputs(g_link.request(), &inputs);
        tvc::m7::TimedTick(fc, inputs, g_log, g_storage, reply);
        ++session.ticks;
        break;
      }
      case 'E':
        session.repeats = g_link.repeats() - repeats_at_start;
        session.dropped = g_link.decoder().dropped() - dropped_at_start;
        tvc::fw::PackHilEnd(session, reply);
        break;
      default:
        continue;  // not a request this image knows: no reply
    }
    const uint8_t* frame = g_link.Reply(reply, &n);
    UartPut(frame, n);
  }
}
