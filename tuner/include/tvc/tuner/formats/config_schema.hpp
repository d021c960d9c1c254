// The schema of the airframe and scenario files: one row per key, the one place that says which
// keys a file may hold, what each means, its unit, what a file that omits it gets and which values
// are valid.
//
// The loaders (airframe_loader.cpp, scenario_loader.cpp, through config_reader.hpp) read every row
// that has a member (`number`, `optional_number`, `flag`, `spread`, `bounds`) generically: absent
// -> the member keeps the value a default-constructed struct gives it (params.hpp's initialisers
// are the file defaults; a row's default column prints them; an optional number stays empty and
// its `fallback` says what is used instead), given -> type-checked, then checked against
// `limits`, with a message naming the file, line and key.
// Rows without a member are read by hand-written code (values derived from other keys, choices,
// point tables, checks across keys); their `fallback` says in words what an omitted key gets.
// The same rows give the keys `--set` / `--scenario-set` accept, the unknown-key check, the
// text keys and the key reference in docs/FORMATS.md (`tvc-tune keys --format markdown`).
//
// Spread rows (scenario disturbances) also accept `<key>_sigma`.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"

namespace tvc::tuner {

enum class KeyType {
  kNumber,   // a float or an integer
  kInteger,  // an integer
  kBool,     // true or false
  kString,   // text
  kSpread,   // [lo, hi] (uniform), a number (fixed), or <key>_sigma = sigma (zero-mean normal)
  kBounds,   // [lo, hi] with 0 < lo < hi (searched in log space)
  kRange,    // [lo, hi] with lo <= hi
  kPoints,   // [[x, y], ...], at least two points
  kNumbers,  // [a, b, ...], numbers
  kRows,     // [[a, b, ...], ...], rows of numbers
};

// The values a number (or every value a spread can draw) may take. NaN: no bound on that side.
struct Limits {
  double lo = std::numeric_limits<double>::quiet_NaN();
  double hi = std::numeric_limits<double>::quiet_NaN();
  bool lo_open = false;  // (lo, ...: lo itself excluded
  bool hi_open = false;
  const char* why = "";  // what the values are, for the message ("a delay in s")
  // Spreads only: a non-empty text forbids <key>_sigma and is the message when a file gives it.
  const char* no_sigma = "";

  bool Bounded() const { return !std::isnan(lo) || !std::isnan(hi); }
};

// One key of a file. `Owner` is the struct the key's member lives in: Airframe or Scenario for
// top-level tables, FinParams, TransitionParams or ProtuberanceParams for the entries of a
// repeatable table ([[fins]], [[transitions]], [[rail_buttons]], [[launch_lugs]]).
template <class Owner>
struct KeyRow {
  std::string key;  // dotted, "section.key"
  KeyType type;
  std::string unit;      // "" when none
  std::string fallback;  // "": the member's default; else in words ("required", ...)
  Limits limits;
  std::string doc;
  double& (*number)(Owner&) = nullptr;
  std::optional<double>& (*optional_number)(Owner&) = nullptr;
  bool& (*flag)(Owner&) = nullptr;
  Spread& (*spread)(Owner&) = nullptr;
  SearchBounds& (*bounds)(Owner&) = nullptr;

  bool Required() const { return fallback == "required"; }
  bool Generic() const { return number || optional_number || flag || spread || bounds; }
};

struct AirframeSchema {
  std::vector<KeyRow<Airframe>> top;
  std::vector<KeyRow<TransitionParams>> transitions;
  std::vector<KeyRow<FinParams>> fins;
  std::vector<KeyRow<ProtuberanceParams>> rail_buttons;
  std::vector<KeyRow<ProtuberanceParams>> launch_lugs;
  std::vector<KeyRow<BodySectionParams>> body_sections;
  std::vector<KeyRow<TuningBounds>> tuning;  // [tuning] bounds (the margins are in `top`)
};

struct ScenarioSchema {
  std::vector<KeyRow<Scenario>> top;
  std::vector<KeyRow<FaultScenario>> faults;
  std::vector<KeyRow<TuningBounds>> tuning;  // optional [tuning]: all rows or none
};

const AirframeSchema& AirframeKeySchema();
const ScenarioSchema& ScenarioKeySchema();

// The key references of docs/FORMATS.md ("Airframe file", "Scenario file"): a Markdown table of
// every row, in the table's order. `file` is "airframe" or "scenario"; throws std::invalid_argument
// otherwise.
std::string KeysMarkdown(const std::string& file);

}  // namespace tvc::tuner
