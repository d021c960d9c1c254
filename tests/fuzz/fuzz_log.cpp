// libFuzzer: the flight-log readers. Built three times (FUZZ_LOG_FORMAT): 0 the project's own
// log and 1 an AltOS export, both through the format detection (ParseFlightLog without a mapping;
// the seeds differ), 2 a generic CSV whose first input line is the --columns mapping.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "fuzz_util.hpp"
#include "tvc/tuner/formats/flight_log.hpp"

#ifndef FUZZ_LOG_FORMAT
#define FUZZ_LOG_FORMAT 0
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tvc;
  using namespace tvc::tuner;
  std::string_view text = tvc::fuzz::AsText(data, size);
  std::optional<std::string> mapping;
  if (FUZZ_LOG_FORMAT == 2) {
    const auto nl = text.find('\n');
    if (nl == std::string_view::npos) return 0;
    mapping = std::string(text.substr(0, nl));
    text.remove_prefix(nl + 1);
  }
  try {
    const LoggedFlight f = ParseFlightLog(text, "fuzz.csv", mapping);
    // What the fit relies on: one time per altitude sample, times increasing.
    if (f.altitude_agl_m.size() != f.time_s.size()) __builtin_trap();
    for (size_t i = 1; i < f.time_s.size(); ++i)
      if (!(f.time_s[i] > f.time_s[i - 1])) __builtin_trap();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
