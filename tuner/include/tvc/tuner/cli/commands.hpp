// The subcommands of tvc-tune. main() parses the command line (CLI11) into these structs and
// calls one Run* function; each returns the process exit code and throws std::runtime_error for
// bad input (main prints the message and exits with 2). Every command builds its whole output in
// memory first and writes files atomically, so a failure never leaves partial output.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tvc/tuner/tune/optimize.hpp"

namespace tvc::tuner {

// Options every command that flies the simulator shares.
struct WorldArgs {
  std::optional<std::string> airframe;     // default: data/airframes/default.toml
  std::optional<std::string> motor;        // replaces the airframe's [motor] file
  std::optional<std::string> scenario;     // default: data/scenarios/default.toml
  std::vector<std::string> sets;           // --set section.key=value (airframe keys)
  std::vector<std::string> scenario_sets;  // --scenario-set section.key=value
  bool nominal = false;                    // no disturbances (scenario nominal = true)
  uint64_t seed = 1;
  double step_s = 0.0;  // 0: the core's default
};

struct SimArgs {
  WorldArgs world;
  std::optional<std::string> gains;  // header; default: the committed firmware/generated one
  bool control = true;
  std::string stop = "landing";  // apogee | landing
  uint64_t flight_index = 0;
  std::string out_dir = "out/sim";
  std::optional<std::string> report;  // default: <out>/report.json
  bool quiet = false;
  // > 0: instead of one flight, this many flights of the scenario (flight indices 0..N-1), each
  // with a reset of the flight computer at a random tick, counted by outcome.
  int reset_trials = 0;
  // An image: fly the flight also on QEMU's Cortex-M7 (processor in the loop) and compare.
  std::optional<std::string> pil;
  // A serial device: fly the flight also on the board at its other end (hardware in the loop:
  // a Teensy's USB serial, QEMU's UART on a pty) and compare.
  std::optional<std::string> hil;
  std::optional<std::string> write_scenario;  // with --pil/--hil: the scenario with its timing
  double hil_timeout_ms = 200.0;              // per request, then it is sent again
  bool hil_realtime = false;  // one tick per control period of wall time, as in flight
  double hil_pad_s = 0.0;     // > 0: the time on the pad before ignition (to arm on the bench)
};

// tvc-tune sim --pil IMAGE (cmd_pil.cpp).
int RunSimPil(const SimArgs& args);

// tvc-tune sim --hil DEVICE (cmd_hil.cpp).
int RunSimHil(const SimArgs& args);

// tvc-tune sim --reset-trials N (cmd_reset_trials.cpp).
int RunResetTrials(const SimArgs& args);

struct EvaluateArgs {
  WorldArgs world;
  std::optional<std::string> gains;
  bool control = true;
  int flights = 200;
  bool flights_given = false;  // --flights on the command line (else --until's own cap)
  int threads = 0;
  // FIGURE:HALF_WIDTH: fly batches until the figure's 95 % interval is that narrow
  // (--flights the cap)
  std::optional<std::string> until;
  // apogee | landing; default: apogee, landing when faults are injected (the main is judged)
  std::optional<std::string> stop;
  std::optional<std::string> report;
  std::optional<std::string> flights_csv;  // per-flight figures
  // Fault kinds ("all" or a comma list): each flight gets one of them alone, in turn, instead of
  // the scenario's [faults] draw.
  std::optional<std::string> faults;
};

struct SensitivityArgs {
  WorldArgs world;
  std::optional<std::string> gains;
  int flights = 2000;
  int threads = 0;
  int resamples = 200;           // bootstrap resamples for each index's sigma
  std::string stop = "landing";  // landing (the landing distance needs it) | apogee
  std::optional<std::string> report;
  std::optional<std::string> csv;  // the rankings, for scripts/plot_sensitivity.py
};

struct TuneArgs {
  WorldArgs world;
  std::optional<std::string> gains;  // starting gains; default: the committed header
  std::string objective = "tilt_rms";
  // The tuner's own defaults (TuneOptions, tune/optimize.hpp), shown by --help as they are.
  int flights = TuneOptions{}.flights;
  int validation_flights = TuneOptions{}.validation_flights;
  int max_evals = TuneOptions{}.max_evals;
  std::string algorithm = TuneOptions{}.algorithm;
  int threads = 0;
  std::optional<std::string> out;  // header to write; default: the committed header's path
  std::optional<std::string> report;
  std::optional<std::string> trace_csv;  // every evaluation
  bool force = false;                    // write even when validation fails or on interrupt
  bool dry_run = false;                  // do not write the header
};

struct FitArgs {
  std::string log;
  std::optional<std::string> airframe;
  std::optional<std::string> motor;
  std::vector<std::string> sets;
  std::optional<std::string> scenario;  // its [atmosphere] only: the launch day's air
  std::optional<std::string> format;    // auto (default) | tvc | altos | csv
  std::optional<std::string> columns;   // generic CSV column mapping
  std::optional<std::string> report;
  std::optional<std::string> write_airframe;
  std::optional<std::string> residuals;  // CSV of every sample against the model
  bool fit_thrust_scale = false;
  bool fit_baro_port = false;
  bool no_axial_accel = false;          // altitude (and mapped speed) only
  std::optional<double> rail_tilt_deg;  // rail from vertical; default: the airframe's
  bool quiet = false;
};

struct IdentifyArgs {
  std::string log;
  std::optional<std::string> airframe;
  std::optional<std::string> motor;
  std::vector<std::string> sets;
  std::optional<std::string> report;
  std::optional<std::string> write_scenario;  // the scenario centred on the identified plant
  std::optional<std::string> scenario;        // its base (default: the default scenario)
  bool quiet = false;
};

struct MarginsArgs {
  WorldArgs world;
  std::optional<std::string> gains;
  std::optional<std::string> report;  // JSON with the responses, for scripts/plot_margins.py
};

struct RobustnessArgs {
  WorldArgs world;
  std::optional<std::string> gains;    // default: the committed header
  std::optional<std::string> against;  // default: the hand-chosen reference header
  int flights = 200;
  int threads = 0;
  std::optional<std::string> report;
  std::optional<std::string> csv;  // the table, for scripts/plot_robustness.py
};

struct PreflightArgs {
  WorldArgs world;
  std::optional<std::string> gains;  // default: the committed header
  std::optional<std::string> image;  // the .hex to flash: built from exactly this header?
  std::optional<std::string> robustness_report;  // the sweep's report, read instead of flying
  std::optional<std::string> against;  // robustness start; default: what a tuning run starts from
  int flights = 48;                    // per robustness row, when flown
  int threads = 0;
  std::optional<std::string> report;  // JSON ('-': standard output)
};

struct ImportOrkArgs {
  std::filesystem::path ork;
  std::filesystem::path out;
  std::optional<std::filesystem::path> scenario_out;  // the simulation's launch conditions
  std::optional<std::filesystem::path> motors;        // motor file to find the design's motor in
  int simulation = 1;                                 // stored simulation (from 1)
  bool quiet = false;
};

int RunSim(const SimArgs& args);
int RunRobustness(const RobustnessArgs& args);
// tvc-tune preflight (cmd_preflight.cpp): exit 0 GO, 3 NO-GO.
int RunPreflight(const PreflightArgs& args);
int RunMargins(const MarginsArgs& args);
int RunEvaluate(const EvaluateArgs& args);
// tvc-tune sensitivity (cmd_sensitivity.cpp).
int RunSensitivity(const SensitivityArgs& args);
int RunTune(const TuneArgs& args, const std::atomic<bool>& interrupted);
int RunFit(const FitArgs& args);
int RunIdentify(const IdentifyArgs& args);
int RunImportOrk(const ImportOrkArgs& args);

}  // namespace tvc::tuner
