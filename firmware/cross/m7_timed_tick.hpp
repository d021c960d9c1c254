// What the QEMU images (firmware/pil: semihosting FIFOs; firmware/hil: the UART) share on the
// mps2-an500's Cortex-M7: SysTick as a 24-bit down-counter on the processor clock, the busy loop of
// known instruction count the host turns into a clock factor, the FPU's feature register for the
// hello frame, and one timed control tick: Update, the log ring drained into a storage that keeps
// nothing (the formatting is part of the tick's cost, as on the Teensy; the card is not), and the
// outputs frame with the tick's counts and the flight computer's internals.
#pragma once

#include <cstddef>
#include <cstdint>

#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/fw/log_ring.hpp"
#include "tvc/fw/pil_frame.hpp"

namespace tvc::m7 {

inline volatile uint32_t& Register(uint32_t address) {
  return *reinterpret_cast<volatile uint32_t*>(address);
}
inline volatile uint32_t& SystCsr() { return Register(0xE000E010u); }
inline volatile uint32_t& SystRvr() { return Register(0xE000E014u); }
inline volatile uint32_t& SystCvr() { return Register(0xE000E018u); }
inline uint32_t Mvfr0() { return Register(0xE000EF40u); }  // the FPU's media and FP features

// SysTick free-running over its 24 bits on the processor clock, no interrupt.
inline void StartCycleCounter() {
  SystRvr() = 0xFFFFFFu;
  SystCvr() = 0u;
  SystCsr() = 5u;  // enabled, processor clock, no interrupt
}
inline uint32_t Now() { return SystCvr(); }  // counts down
inline uint32_t Since(uint32_t start) { return (start - Now()) & 0xFFFFFFu; }

// 2 instructions per turn (subs, bne), 2^20 turns.
inline uint32_t CalibrationCounts() {
  const uint32_t start = Now();
  uint32_t n = 1u << 20;
  asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n) : : "cc");
  return Since(start);
}

// Stands in for the SD card: always free, keeps nothing (the ring's work is what is measured).
class NullStorage final : public fw::LogStorage {
 public:
  bool Busy() override { return false; }
  size_t Write(const char*, size_t n) override { return n; }
  bool Sync() override { return true; }
};

// One control tick of `fc` on `inputs`, timed, the log drained into `storage`; its outputs frame
// (fw::kPilOutputBytes) in `frame`.
inline void TimedTick(fw::FlightComputer& fc, const fw::Inputs& inputs, fw::LogRing& log,
                      fw::LogStorage& storage, uint8_t* frame) {
  const uint32_t start = Now();
  const fw::Outputs o = fc.Update(inputs, &log);
  log.Drain(storage, inputs.time_us);
  const uint32_t counts = Since(start);
  const fw::PilInternals k{fc.attitude(), fc.estimator().v_W(), fc.controller().integral()};
  fw::PackPilOutputs(o, counts, k, frame);
}

}  // namespace tvc::m7
