// libFuzzer: the RockSim .rse (XML) motor reader, every engine of the list through the
// firmware's thrust-curve simplification.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_util.hpp"
#include "tvc/tuner/formats/firmware_curve.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const std::string text(tvc::fuzz::AsText(data, size));
    for (const tvc::MotorData& m : tvc::tuner::ParseRse(text, "fuzz.rse"))
      (void)tvc::tuner::SimplifyThrustCurve(m.time_s, m.thrust_n, 32);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
