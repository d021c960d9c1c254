// libFuzzer: the OpenRocket importer (zip container or bare XML, then the design's components,
// masses, stored simulations and the motor looked up in a multi-motor file), from memory; the
// motor file is read once.
#include <cstdint>
#include <stdexcept>

#include "fuzz_util.hpp"
#include "tvc/tuner/formats/motor_file.hpp"
#include "tvc/tuner/formats/ork_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tvc::tuner;
  static const MotorLibrary library = [] {
    MotorLibrary l;
    l.motors = LoadAllMotors(TVC_ORK_MOTORS, &l.skipped);
    return l;
  }();
  ImportOptions options;
  options.motors = TVC_ORK_MOTORS;
  options.library = &library;
  options.out = tvc::fuzz::ScratchDir() / "imported.toml";
  try {
    (void)ImportOrkBytes(std::string(tvc::fuzz::AsText(data, size)), "fuzz.ork", options);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
