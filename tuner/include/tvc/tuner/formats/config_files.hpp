// Airframe and scenario files (TOML) -> the shared parameter structs of tvc/core/params.hpp.
//
// Every key of a file maps 1:1 to the struct member of the same name. The keys, their defaults,
// units, valid values and meanings are one table, config_schema.hpp (docs/FORMATS.md prints it:
// `tvc-tune keys airframe|scenario`). Loading is: parse (toml++), apply
// the `--set section.key=value` overrides to the parsed table, reject unknown keys, read and
// type-check every key of the schema, then validate the values (the rows' limits, then impossible
// geometry, masses, limits and bounds across keys; NaN/inf everywhere). Every error is a
// std::runtime_error whose message names the file (with the line when the value came from it),
// the dotted key and what is wrong, e.g.
//   data/airframes/x.toml:12: aero.cd: must be > 0, got -0.2
//   data/airframes/x.toml: --set fins.spam=1: unknown key fins.spam
//
// A key a file omits gets the schema's default: the member's initialiser in params.hpp, or, for
// keys read by hand, what the row's `fallback` says (required; from the motor file; the file's
// stem for `name`). A scenario that omits a disturbance does not draw it (Spread::Kind::kNone),
// one that omits a sensor flag has that imperfection off. An optional [tuning] table in a
// scenario, when present, must give every bound.
//
// Provenance: content_hash is FNV-1a 64 (hex) over the file's bytes, each --set text and, for an
// airframe, the motor file's bytes: it changes whenever the effective input changes.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tvc/core/params.hpp"

namespace tvc::tuner {

// Loads and validates an airframe file. `sets` are "section.key=value" overrides (value in TOML
// syntax; a bare word is a string); `motor_override` replaces [motor] file (a path used as given,
// i.e. relative to the working directory).
Airframe LoadAirframe(const std::filesystem::path& path, const std::vector<std::string>& sets = {},
                      const std::optional<std::filesystem::path>& motor_override = std::nullopt);

// Loads and validates a scenario file with optional overrides.
Scenario LoadScenario(const std::filesystem::path& path, const std::vector<std::string>& sets = {});

// The data directory (airframes/, motors/, scenarios/). Search order, first match wins (a
// directory matches when it holds airframes/default.toml):
//   1. the environment variable TVC_DATA_DIR (an error if set but not such a directory);
//   2. beside the running executable: <exe dir>/data, <exe dir>/../share/tvc-tune/data,
//      <exe dir>/../data, <exe dir>/../../data (the last finds the source tree's data/ from a
//      build directory inside it, e.g. build/tuner/tvc-tune);
//   3. TVC_SOURCE_DIR/data, the source tree this library was configured from.
// Throws std::runtime_error listing the places tried.
std::filesystem::path FindDataDir();

// `given` when set, else FindDataDir()/airframes/default.toml (scenarios/default.toml).
std::filesystem::path AirframePathOrDefault(const std::optional<std::filesystem::path>& given);
std::filesystem::path ScenarioPathOrDefault(const std::optional<std::filesystem::path>& given);

// Splits "section.key=value" at the first '='; throws std::runtime_error naming the option when
// there is no '=' or the key is empty. Returns {dotted key, value text}, both trimmed.
std::pair<std::string, std::string> SplitSetOption(const std::string& set,
                                                   std::string_view option = "--set");

// Every key an airframe / scenario file may hold, dotted (what --set accepts).
const std::vector<std::string>& AirframeKeys();
const std::vector<std::string>& ScenarioKeys();

}  // namespace tvc::tuner
