// Processor in the loop: the cross-built flight software (firmware/pil) on QEMU's emulated
// Cortex-M7 (mps2-an500), stepped in lockstep with the simulator. PilTarget starts
// qemu-system-arm with -icount shift=0 (one instruction per virtual nanosecond) and two FIFOs in
// a temporary folder, then exchanges one frame per control tick (tvc/fw/pil_frame.hpp): the
// emulated core blocks on its read until the host's inputs are there.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tvc/fw/hal.hpp"
#include "tvc/fw/pil_frame.hpp"

namespace tvc::tuner {

class PilTarget {
 public:
  // Starts the image; throws std::runtime_error naming what failed (qemu missing, the image not
  // answering).
  PilTarget(const std::string& elf_path, const std::string& qemu = "qemu-system-arm");
  ~PilTarget();
  PilTarget(const PilTarget&) = delete;
  PilTarget& operator=(const PilTarget&) = delete;

  // One control tick; `internals` (nullable) receives the state the outputs rest on.
  fw::Outputs Update(const fw::Inputs& in, fw::PilInternals* internals = nullptr);
  void Finish();  // ends the image and waits for QEMU

  uint32_t mvfr0() const { return mvfr0_; }
  double instructions_per_count() const { return instructions_per_count_; }
  // Instructions each Update took (SysTick counts times the calibrated factor).
  const std::vector<double>& instructions() const { return instructions_; }

 private:
  std::string dir_;
  int pid_ = -1;
  int to_target_ = -1, from_target_ = -1;
  uint32_t mvfr0_ = 0;
  double instructions_per_count_ = 0.0;
  std::vector<double> instructions_;
};

}  // namespace tvc::tuner
