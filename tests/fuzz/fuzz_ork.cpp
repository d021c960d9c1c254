// libFuzzer: the OpenRocket importer (zip container or bare XML, then the design's components,
// masses, stored simulations and the motor looked up in a multi-motor file).
#include <cstdint>
#include <stdexcept>

#include "fuzz_util.hpp"
#include "tvc/tuner/formats/ork_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tvc::tuner;
  const auto path = tvc::fuzz::WriteInput("fuzz.ork", tvc::fuzz::AsText(data, size));
  ImportOptions options;
  options.motors = TVC_ORK_MOTORS;
  options.out = path.parent_path() / "imported.toml";
  try {
    (void)ImportOrk(path, options);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
