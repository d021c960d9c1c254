// libFuzzer: --set / --scenario-set values. The input's lines are the options (section.key=value);
// its first byte chooses the file: even the default airframe, odd the default scenario.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tvc;
  using namespace tvc::tuner;
  if (size == 0) return 0;
  const bool scenario = (data[0] & 1) != 0;
  std::vector<std::string> sets;
  std::string line;
  for (size_t i = 1; i < size; ++i) {
    if (data[i] == '\n') {
      sets.push_back(line);
      line.clear();
    } else {
      line += static_cast<char>(data[i]);
    }
  }
  if (!line.empty()) sets.push_back(line);
  if (sets.size() > 16) return 0;
  try {
    if (scenario) {
      const Scenario s = LoadScenario(TVC_DATA_DIR "/scenarios/default.toml", sets);
      (void)tvc::SampleDisturbances(s, 1, 0);
    } else {
      const Airframe a = LoadAirframe(TVC_DATA_DIR "/airframes/default.toml", sets);
      (void)ConfigForAirframe(a, {100.0, 50.0, 15.0, 15.0});
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
