// libFuzzer: the gains header reader (ParseGainsHeader), the figures' checks (ConfigFromHeader)
// and the writer's round trip: a header that reads and formats must read back to the same values.
#include <cstdint>
#include <stdexcept>

#include "fuzz_util.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tvc;
  using namespace tvc::tuner;
  GainsHeader h;
  try {
    h = ParseGainsHeader(tvc::fuzz::AsText(data, size), "fuzz.h");
  } catch (const std::runtime_error&) {
    return 0;
  }
  try {
    (void)ConfigFromHeader(h);
  } catch (const std::runtime_error&) {
  }
  std::string text;
  try {
    text = FormatGainsHeader(h);
  } catch (const std::runtime_error&) {
    return 0;
  }
  const GainsHeader back = ParseGainsHeader(text, "round-trip.h");  // must not throw
  if (back.numbers != h.numbers || back.arrays != h.arrays || back.strings != h.strings)
    __builtin_trap();
  return 0;
}
