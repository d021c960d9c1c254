// A scenario's [atmosphere] table (scenario_loader.cpp): the keys, and the profile they give.
// Private to the formats room.
#pragma once

#include <cstdint>
#include <filesystem>

#include "config_reader.hpp"
#include "tvc/core/params.hpp"

namespace tvc::tuner {

// Reads [atmosphere] of the scenario at `scenario_path` into `a` and builds a.profile: the
// weather file's column (era5_reader.hpp; its path relative to the scenario file) or the table of
// levels. Either file with time_utc, latitude_deg and longitude_deg, or profile, not both. Every
// error names the scenario file, the line and the key (and the weather file). `hash` continues
// over the weather file's bytes (provenance: the scenario's content hash changes with them).
void ReadAtmosphere(const Reader& r, const std::filesystem::path& scenario_path,
                    AtmosphereScenario& a, std::uint64_t& hash);

}  // namespace tvc::tuner
