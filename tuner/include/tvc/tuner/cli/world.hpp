// What the simulating commands (sim, evaluate, tune) share: loading the airframe, scenario and
// gains header named on the command line, the header-mismatch warnings, the SIL options. The
// reports they write are report/report.hpp's.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/formats/json_writer.hpp"

namespace tvc::tuner {

struct World {
  Airframe airframe;
  Scenario scenario;
  std::string airframe_path;
  std::string scenario_path;
};

// Loads and validates the airframe (with --set and --motor) and the scenario (with --nominal).
World LoadWorld(const WorldArgs& args);

// The header named by --gains, or the committed default; `path` receives the path read.
GainsHeader LoadGainsHeader(const std::optional<std::string>& given, std::string* path);

// Warnings when `header` was not made for the world being flown: its airframe or scenario hash
// (a tuning run's provenance) differs from the files loaded, or its estimator figures (masses,
// stations, C_d, v_e, the motor's thrust curve, the drag curve) differ from the ones the loaded
// airframe and motor give. The flight computer flies with the header's figures either way, as a
// firmware flashed with that header would; the warnings say so. Empty when everything matches.
std::vector<std::string> HeaderMismatchWarnings(const GainsHeader& header,
                                                const std::string& header_path, const World& world);
// Prints each warning to stderr ("tvc-tune: warning: ...").
void PrintWarnings(const std::vector<std::string>& warnings);

// What a flying command (sim, evaluate) flies: the header named by --gains (or the committed one),
// its mismatch warnings against `world` (printed to stderr) and the flight software's
// configuration from it, with the control loop on or off.
struct FlownHeader {
  GainsHeader header;
  std::string path;
  std::vector<std::string> warnings;
  fw::Config config;
};
FlownHeader LoadFlownHeader(const std::optional<std::string>& gains, const World& world,
                            bool control);
// The configuration alone, for the commands whose output has no place for the warnings
// (sim --pil, sim --reset-trials): the header named by --gains, the control loop on or off.
fw::Config LoadFlownConfig(const std::optional<std::string>& gains, bool control);
// The fields every flying command's JSON report starts with: command, airframe, scenario,
// gains_header, gains, header_warnings, control.
Json FlightReport(std::string_view command, const World& world, const FlownHeader& flown);

// "apogee" | "landing" -> StopAt; throws for anything else.
StopAt ParseStop(const std::string& stop);
// Throws std::runtime_error for a --step that IsValidPhysicsStep (core's physics_step.hpp)
// refuses.
SilOptions MakeSilOptions(const WorldArgs& args, StopAt stop);

}  // namespace tvc::tuner
