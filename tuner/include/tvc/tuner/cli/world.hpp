// What the simulating commands (sim, evaluate, tune) share: loading the airframe, scenario and
// gains header named on the command line, and turning flights into report JSON and CSV.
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
// Throws std::runtime_error for a --step that IsValidStep refuses.
SilOptions MakeSilOptions(const WorldArgs& args, StopAt stop);

// A physics step the simulator takes: finite, in (0, 0.01] s, dividing the 0.01 s control tick
// (0.01 / step a whole number from 1 to 1000, within 1e-9).
bool IsValidStep(double step_s);

// Adds a flight's figures (apogee_m, tilt_rms_deg, events, ...) to the object `j`.
void AddMetricsJson(Json& j, const FlightMetrics& m);
Json StatJson(const Stat& s);
Json EvaluationJson(const Evaluation& e);
// The landing dispersion (mean, 1/2/3-sigma ellipses, distance from the pad); null if none landed.
Json LandingJson(const LandingDispersion& d);
// Direction of (x East, y North) from the pad, clockwise from North, 0-360 deg.
double BearingDeg(double x_east_m, double y_north_m);
// Per fault kind and group: flights, drogue and main outcomes, losses of control, pad pyros.
Json FaultStatisticsJson(const FaultStatistics& s);
Json GainsJson(const Gains& g);
// The limits, whether they are met and each condition's figures and margins.
Json MarginsJson(const MarginReport& report, const MarginLimits& limits);

// The truth trajectory as CSV (one row per control tick).
std::string TruthCsv(const std::vector<TruthRow>& rows);
// One row per flight of a Monte Carlo run.
std::string FlightsCsv(const FlightSet& set, const std::vector<FlightMetrics>& flights);

}  // namespace tvc::tuner
