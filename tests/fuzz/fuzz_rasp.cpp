// libFuzzer: the RASP .eng motor reader (multi-motor files) and the firmware's thrust-curve
// simplification.
#include <cstdint>
#include <stdexcept>

#include "fuzz_util.hpp"
#include "tvc/core/rasp.hpp"
#include "tvc/tuner/formats/gains.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    // Every motor of a multi-motor file (a single-motor file is the one-block case).
    for (const tvc::MotorData& m : tvc::ParseRaspAll(tvc::fuzz::AsText(data, size), "fuzz.eng"))
      (void)tvc::tuner::SimplifyThrustCurve(m.time_s, m.thrust_n, 32);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
