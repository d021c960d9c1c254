// libFuzzer: the RASP .eng motor reader (multi-motor files, strictly and as a library that
// leaves malformed motors out) and the firmware's thrust-curve simplification.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "fuzz_util.hpp"
#include "tvc/core/rasp.hpp"
#include "tvc/tuner/formats/firmware_curve.hpp"
#include "tvc/tuner/formats/gains.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    // Every motor of a multi-motor file (a single-motor file is the one-block case).
    for (const tvc::MotorData& m : tvc::ParseRaspAll(tvc::fuzz::AsText(data, size), "fuzz.eng"))
      (void)tvc::tuner::SimplifyThrustCurve(m.time_s, m.thrust_n, 32);
  } catch (const std::runtime_error&) {
  }
  try {
    std::vector<tvc::RaspSkipped> skipped;
    for (const tvc::MotorData& m :
         tvc::ParseRaspLibrary(tvc::fuzz::AsText(data, size), "fuzz.eng", &skipped)) {
      // What the library read keeps meets the strict reader's checks.
      for (size_t i = 1; i < m.time_s.size(); ++i)
        if (!(m.time_s[i] > m.time_s[i - 1])) __builtin_trap();
      (void)tvc::tuner::SimplifyThrustCurve(m.time_s, m.thrust_n, 32);
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
