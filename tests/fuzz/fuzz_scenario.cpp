// libFuzzer: a scenario TOML file through the loader (LoadScenario), then a few flights' draws of
// its disturbances (every spread sampled, every sensor figure used).
#include <cstdint>
#include <stdexcept>

#include "fuzz_util.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/tuner/formats/config_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tvc;
  using namespace tvc::tuner;
  const auto path = tvc::fuzz::WriteInput("fuzz_scenario.toml", tvc::fuzz::AsText(data, size));
  try {
    const Scenario s = LoadScenario(path);
    for (uint64_t i = 0; i < 3; ++i) (void)tvc::SampleDisturbances(s, 1, i);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
