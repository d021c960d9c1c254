// An Airframe written as an airframe file: the inverse of LoadAirframe (config_files.hpp), driven
// by the same schema rows (config_schema.hpp), so a key the reader learns is a key the writer
// writes or refuses to forget.
//
// What is written is what a file states, not what the loader derives from it: the drag estimate's
// curve is not written (the loader estimates it again from the geometry), a drag curve read from a
// CSV file is written inline, and the motor's figures that default to the motor file's
// (motor.cg_from_nozzle_m, casing_radius_m, exhaust_velocity_mps) are written only with the motor
// file they describe. A number a generic row reads is written when the key is required or the
// value is not the default a file that omits it gets; hand-read keys are written when they carry
// information (a fin set's planform always, nose.shape_parameter when not the shape's default).
//
// Loading what AirframeToml wrote gives back the same Airframe (every member a file sets), which
// the tests check on every shipped airframe by flying both; the motor file named in motor.file is
// found relative to where the text is saved.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"

namespace tvc::tuner {

// Comments a writer places around what it writes (an importer's account of its source).
struct AirframeComments {
  std::vector<std::string> header;              // "# <line>" at the top
  std::map<std::string, std::string> sections;  // "[mass]   # <comment>"
  std::vector<std::string> fin_sets;            // beside each fin set's table, by index
};

// The airframe file holding `a`. Throws std::logic_error for a schema key the writer has no rule
// for (a key added to the schema and the reader but not here).
std::string AirframeToml(const Airframe& a, const AirframeComments& comments = {});

// A TOML basic string: quoted, with backslash, quote and control characters escaped.
std::string TomlString(const std::string& text);

}  // namespace tvc::tuner
