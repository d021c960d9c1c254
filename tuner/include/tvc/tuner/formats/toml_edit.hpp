// In-place edits of a TOML file's text, keeping everything the user wrote around them.
//
// Used by `tvc-tune fit --write-airframe` to write fitted values (aero.cd, motor.
// exhaust_velocity_mps) into a copy of the airframe file without losing its comments and layout:
// a parse-and-reserialise round trip would drop every comment. The edit is line based: the value
// on the key's line is replaced and the rest of the line (spacing, trailing comment, kept at its
// column where it fits) stays; a multi-line array value is folded into the one line. A key that
// is absent is inserted after the last key of its table, and a table that is absent is appended at
// the end. The result is parsed again (toml++) as a check.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tvc::tuner {

// `updates`: {"section.key" (or "key" for the root table), TOML value text such as "0.52",
// "[1.0, 2.0]", "\"text\""}. Throws std::runtime_error naming the key when a value is not valid
// TOML, the key's line holds a multi-line string, or the edited text does not parse.
std::string UpdateTomlKeys(std::string_view text,
                           const std::vector<std::pair<std::string, std::string>>& updates);

}  // namespace tvc::tuner
