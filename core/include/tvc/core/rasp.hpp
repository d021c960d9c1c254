// RASP (.eng) motor file parser.
//
// Format (the RockSim/RASP convention, see thrustcurve.org "RASP Engine Format"): lines starting
// with ';' are comments; the first other line is the header
//   designation diameter_mm length_mm delays propellant_kg loaded_kg maker
// and every following line is a "time_s thrust_n" pair, until the end of the text, a line ";" or
// the next header (files such as OpenRocket's RASAero_Motors.eng hold hundreds of motors).
// The curve is returned starting at (0, 0): a (0, 0) point is prepended when the file's first
// point is later than t = 0.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tvc/core/params.hpp"

namespace tvc {

// Parses RASP text. `source` names the text (file path) in error messages and in the result.
// Throws std::runtime_error("<source>:<line>: <problem>") on malformed or impossible content:
// non-numeric or non-finite numbers, missing fields, times not strictly increasing, negative
// thrust, non-positive masses or dimensions, loaded mass not above propellant mass, fewer than two
// points. Repeated time points are read as OpenRocket reads them: two points at t = 0 keep the
// second, a point that repeats the one before it exactly is dropped, and of two last points at
// one time, one of them zero thrust, the other is kept; any other repeat is an error.
MotorData ParseRasp(std::string_view text, std::string_view source);

// Every motor of a multi-motor RASP file (motors end at a ';' line or at the next header line),
// in file order. Same errors as ParseRasp; a header left without at least two points fails.
std::vector<MotorData> ParseRaspAll(std::string_view text, std::string_view source);

// A motor a library read left out: its designation and maker (when its header was read) and
// the error ("<source>:<line>: <problem>").
struct RaspSkipped {
  std::string designation;
  std::string maker;
  std::string message;
};

// Every motor of a motor library (such as OpenRocket's RASAero_Motors.eng, as found): a malformed
// motor is left out, recorded in `skipped`, and reading goes on at the next ';' line or header,
// so one bad block does not hide the others. Throws only when no motor at all can be read.
std::vector<MotorData> ParseRaspLibrary(std::string_view text, std::string_view source,
                                        std::vector<RaspSkipped>* skipped);

}  // namespace tvc
