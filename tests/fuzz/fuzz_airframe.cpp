// libFuzzer: an airframe TOML file through the loader (LoadAirframe: TOML parse, key and range
// checks, the motor file), then the vehicle model and the header it would be tuned into.
#include <cstdint>
#include <stdexcept>

#include "fuzz_util.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tvc;
  using namespace tvc::tuner;
  const auto path = tvc::fuzz::WriteInput("fuzz.toml", tvc::fuzz::AsText(data, size));
  try {
    const Airframe a = LoadAirframe(path);
    (void)ConfigForAirframe(a, {100.0, 50.0, 15.0, 15.0});
  } catch (const std::runtime_error&) {
  }
  return 0;
}
