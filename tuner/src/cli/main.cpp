// tvc-tune: entry point. Parses the command line into the argument structs of commands.hpp and
// runs one command; the default action (no subcommand) is tuning.
//
// Exit codes, the same for every command: 0 success; 1 a simulated flight failed (sim); 2 bad
// input or any other error, command-line errors included (one line on stderr); 3 the tuned gains
// failed validation (no header written), or preflight's NO-GO; 130 interrupted (SIGINT, SIGTERM or
// SIGHUP; no output written). --help and --version exit 0.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include "tvc/core/physics_step.hpp"
#include "tvc/tuner/base/distributed.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/base/revision.hpp"
#include "tvc/tuner/campaign/objective.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/config_schema.hpp"
#include "tvc/tuner/tune/optimize.hpp"

namespace {

// Seeds are whole numbers in [0, 2^53 - 1]: the header and the JSON report record them exactly.
constexpr std::uint64_t kMaxSeed = (std::uint64_t{1} << 53) - 1;

const CLI::Validator kSeedCheck(
    [](std::string& text) -> std::string {
      std::uint64_t v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v > kMaxSeed)
        return "a seed is a whole number from 0 to " + std::to_string(kMaxSeed) + ", got '" +
               tvc::tuner::Excerpt(text) + "'";
      return {};
    },
    "SEED");

const CLI::Validator kThreadsCheck(
    [](std::string& text) -> std::string {
      int v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < 1)
        return "the thread count must be a whole number >= 1, got '" + tvc::tuner::Excerpt(text) +
               "'";
      return {};
    },
    "N");

const CLI::Validator kStepCheck(
    [](std::string& text) -> std::string {
      double v = 0.0;
      if (!tvc::tuner::ParseDouble(text, v) || !tvc::IsValidPhysicsStep(v))
        return "the physics step must be a finite number of seconds in (0, 0.01] that divides "
               "the 0.01 s control tick (0.01, 0.005, ..., 1e-05), got '" +
               tvc::tuner::Excerpt(text) + "'";
      return {};
    },
    "SECONDS");

void AddWorldOptions(CLI::App& app, tvc::tuner::WorldArgs& w, bool with_scenario) {
  app.add_option("--airframe", w.airframe,
                 "Airframe TOML file (default: data/airframes/default.toml)");
  app.add_option("--motor", w.motor,
                 "Motor file (.eng or .rse; FILE:DESIGNATION picks from a multi-motor file), "
                 "replacing the airframe's [motor] file");
  app.add_option("--set", w.sets, "Override an airframe key: section.key=value (repeatable)");
  if (with_scenario) {
    app.add_option("--scenario", w.scenario,
                   "Disturbance scenario TOML file (default: data/scenarios/default.toml)");
    app.add_option("--scenario-set", w.scenario_sets,
                   "Override a scenario key: section.key=value (repeatable)");
    app.add_flag("--nominal", w.nominal, "No disturbances (sensors keep their noise)");
  }
  app.add_option("--seed", w.seed,
                 "Random seed (0 to 2^53 - 1); flight i draws only from (seed, i)")
      ->check(kSeedCheck);
  app.add_option("--step", w.step_s, "Physics step in seconds (must divide 0.01 s; default 0.01)")
      ->check(kStepCheck);
}

}  // namespace

namespace {
int Run(int argc, char** argv);
}  // namespace

int main(int argc, char** argv) {
  tvc::tuner::DistributedSession session(&argc, &argv);  // MPI, when launched by mpirun or srun
  const int code = Run(argc, argv);
  session.Finish(code);
  return code;
}

namespace {

int Run(int argc, char** argv) {
  using namespace tvc::tuner;
  CLI::App app{
      "tvc-tune: tunes a thrust-vector-control rocket's flight software in simulation.\n"
      "Without a subcommand it tunes Kp, Ki, Kd and the Butterworth cutoff over Monte Carlo SIL\n"
      "flights and writes the firmware's generated header.",
      "tvc-tune"};
  app.set_version_flag("--version", std::string("tvc-tune ") + tvc::tuner::ToolVersion() + " (" +
                                        tvc::tuner::SourceRevision() + ")");
  app.require_subcommand(0, 1);

  TuneArgs tune;
  AddWorldOptions(app, tune.world, true);
  app.add_option("--objective", tune.objective, "Objective:\n" + ObjectiveHelp())
      ->capture_default_str();
  app.add_option("--gains", tune.gains, "Starting gains header (default: the committed one)");
  app.add_option("--flights", tune.flights, "Training flights per candidate")
      ->capture_default_str();
  app.add_option("--validation-flights", tune.validation_flights, "Fresh validation flights")
      ->capture_default_str();
  app.add_option("--max-evals", tune.max_evals, "Evaluation budget")->capture_default_str();
  app.add_option("--algorithm", tune.algorithm, "Search:\n" + AlgorithmHelp())
      ->capture_default_str();
  app.add_option("--threads", tune.threads, "OpenMP threads, >= 1 (default: all cores)")
      ->check(kThreadsCheck);
  app.add_option("--out", tune.out, "Header to write (default: firmware/generated/tvc_gains.h)");
  app.add_option("--report", tune.report, "JSON report file ('-': standard output)");
  app.add_option("--trace", tune.trace_csv,
                 "CSV of every evaluation, for scripts/plot_tuning.py ('-': standard output)");
  app.add_flag("--force", tune.force, "Write the header even if the winner failed validation");
  app.add_flag("--dry-run", tune.dry_run, "Do not write the header");

  SimArgs sim;
  std::string sim_control = "on";
  CLI::App* sim_cmd =
      app.add_subcommand("sim", "Fly one SIL flight and write truth.csv, flight.csv, report.json");
  AddWorldOptions(*sim_cmd, sim.world, true);
  sim_cmd->add_option("--gains", sim.gains,
                      "Gains header the firmware is built with (default: the committed one)");
  sim_cmd
      ->add_option("--control", sim_control,
                   "on | off (off: gimbal held centred, the passive reference)")
      ->check(CLI::IsMember({"on", "off"}));
  sim_cmd->add_option("--stop", sim.stop, "apogee | landing")
      ->check(CLI::IsMember({"apogee", "landing"}));
  sim_cmd->add_option("--flight", sim.flight_index,
                      "Flight index of the scenario draw (with --seed)");
  sim_cmd->add_option("--out", sim.out_dir, "Output directory")->capture_default_str();
  sim_cmd->add_option("--report", sim.report,
                      "JSON report (default: <out>/report.json; '-': standard output)");
  sim_cmd->add_flag("--quiet", sim.quiet, "No summary on stdout");
  sim_cmd
      ->add_option("--reset-trials", sim.reset_trials,
                   "Fly N flights, each with a reset of the flight computer at a random tick, "
                   "and count the outcomes (nothing written)")
      ->check(CLI::Range(1, 1000000));
  sim_cmd->add_option("--pil", sim.pil,
                      "Fly the flight also with this cross-built image (build-pil/tvc_pil_m7.elf) "
                      "on qemu-system-arm -M mps2-an500 in lockstep, and compare with the SIL");
  sim_cmd
      ->add_option("--hil", sim.hil,
                   "Fly the flight also on the board at the end of this serial device (a Teensy's "
                   "/dev/ttyACM0, QEMU's UART on a pty) in lockstep, and compare with the SIL")
      ->excludes("--pil");
  sim_cmd->add_option(
      "--write-scenario", sim.write_scenario,
      "With --pil or --hil: write a copy of the scenario whose faults.loop_overrun_fraction is the "
      "share of ticks the target took longer than the control tick (its own timing)");
  sim_cmd
      ->add_option("--hil-timeout-ms", sim.hil_timeout_ms,
                   "With --hil: wait this long for each reply before sending the request again")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 60000.0));
  sim_cmd->add_flag("--hil-realtime", sim.hil_realtime,
                    "With --hil: one tick per control period of wall time, as in flight (the "
                    "servos move as they would)");
  sim_cmd
      ->add_option("--hil-pad-s", sim.hil_pad_s,
                   "With --hil: seconds on the pad before ignition (default: the flight "
                   "computer's calibration time; time to arm from the console)")
      ->check(CLI::Range(0.0, 3600.0));

  EvaluateArgs eval;
  std::string eval_control = "on";
  CLI::App* eval_cmd =
      app.add_subcommand("evaluate", "Fly N Monte Carlo SIL flights and report statistics");
  AddWorldOptions(*eval_cmd, eval.world, true);
  eval_cmd->add_option("--gains", eval.gains, "Gains header (default: the committed one)");
  eval_cmd->add_option("--control", eval_control, "on | off")->check(CLI::IsMember({"on", "off"}));
  CLI::Option* eval_flights =
      eval_cmd->add_option("--flights", eval.flights, "Number of flights (with --until: the cap)")
          ->capture_default_str();
  eval_cmd->add_option("--threads", eval.threads, "OpenMP threads, >= 1 (default: all cores)")
      ->check(kThreadsCheck);
  eval_cmd
      ->add_option("--stop", eval.stop,
                   "apogee | landing (default: apogee; landing when faults are injected)")
      ->check(CLI::IsMember({"apogee", "landing"}));
  eval_cmd->add_option("--faults", eval.faults,
                       "Inject faults: 'all' or a comma list of kinds; flight k gets the k-th "
                       "(cyclically) alone, instead of the scenario's [faults] draw");
  eval_cmd->add_option("--until", eval.until,
                       "FIGURE:HALF_WIDTH, e.g. tilt_p95:0.02: fly batches of 1000 until the "
                       "figure's 95 % interval is that narrow (cap: --flights, default 100000)");
  eval_cmd->add_option("--report", eval.report, "JSON report file ('-': standard output)");
  eval_cmd->add_option("--flights-csv", eval.flights_csv,
                       "CSV of every flight's figures ('-': standard output)");

  SensitivityArgs sens;
  CLI::App* sens_cmd = app.add_subcommand(
      "sensitivity",
      "Rank the scenario's draws by the share of the tilt, gimbal saturation and landing "
      "distance variance each explains");
  AddWorldOptions(*sens_cmd, sens.world, true);
  sens_cmd->add_option("--gains", sens.gains, "Gains header (default: the committed one)");
  sens_cmd->add_option("--flights", sens.flights, "Number of flights (at least 200)")
      ->capture_default_str();
  sens_cmd->add_option("--threads", sens.threads, "OpenMP threads, >= 1 (default: all cores)")
      ->check(kThreadsCheck);
  sens_cmd->add_option("--resamples", sens.resamples, "Bootstrap resamples for each sigma")
      ->capture_default_str();
  sens_cmd->add_option("--stop", sens.stop, "landing | apogee (no landing distance)")
      ->capture_default_str()
      ->check(CLI::IsMember({"apogee", "landing"}));
  sens_cmd->add_option("--report", sens.report, "JSON report file ('-': standard output)");
  sens_cmd->add_option("--csv", sens.csv,
                       "The rankings as CSV, for scripts/plot_sensitivity.py ('-': standard "
                       "output)");

  MarginsArgs margins;
  CLI::App* margins_cmd = app.add_subcommand(
      "margins",
      "Stability margins of the attitude loop at rail exit, max dynamic pressure and burnout");
  AddWorldOptions(*margins_cmd, margins.world, true);
  margins_cmd->add_option("--gains", margins.gains, "Gains header (default: the committed one)");
  margins_cmd->add_option("--report", margins.report,
                          "JSON report with the frequency and step responses");

  RobustnessArgs robust;
  CLI::App* robust_cmd = app.add_subcommand(
      "robustness", "Fly two headers on the same flights under one plant change at a time");
  AddWorldOptions(*robust_cmd, robust.world, true);
  robust_cmd->add_option("--gains", robust.gains, "Gains header A (default: the committed one)");
  robust_cmd->add_option("--against", robust.against,
                         "Gains header B (default: firmware/reference/tvc_gains.h)");
  robust_cmd->add_option("--flights", robust.flights, "Flights per row")->capture_default_str();
  robust_cmd->add_option("--threads", robust.threads, "OpenMP threads (default: all cores)");
  robust_cmd->add_option("--report", robust.report, "JSON report file");
  robust_cmd->add_option("--csv", robust.csv, "The table as CSV (for scripts/plot_robustness.py)");

  PreflightArgs preflight;
  CLI::App* preflight_cmd = app.add_subcommand(
      "preflight",
      "Go/no-go before flashing: the header's provenance, verdict, margins, robustness, the "
      "airframe's authority and the image (exit 0 GO, 3 NO-GO)");
  AddWorldOptions(*preflight_cmd, preflight.world, true);
  preflight_cmd->add_option("--gains", preflight.gains,
                            "Gains header to check (default: the committed one)");
  preflight_cmd->add_option("--image", preflight.image,
                            "Intel HEX image to flash (scripts/teensy_build.sh's .hex): built "
                            "from exactly this header?");
  preflight_cmd->add_option("--robustness-report", preflight.robustness_report,
                            "tvc-tune robustness --report of this header, read instead of flying "
                            "the rows");
  preflight_cmd->add_option("--against", preflight.against,
                            "Robustness start (default: what a tuning run of this airframe "
                            "starts from)");
  preflight_cmd->add_option("--flights", preflight.flights, "Flights per robustness row")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  preflight_cmd->add_option("--threads", preflight.threads, "OpenMP threads (default: all cores)")
      ->check(kThreadsCheck);
  preflight_cmd->add_option("--report", preflight.report, "JSON report ('-': standard output)");

  FitArgs fit;
  CLI::App* fit_cmd = app.add_subcommand("fit", "Fit C_d and v_e to a logged flight (Ceres)");
  fit_cmd->add_option("--log", fit.log, "Flight log: tvc flight log, AltOS CSV, or generic CSV")
      ->required();
  fit_cmd->add_option("--airframe", fit.airframe,
                      "Airframe TOML file (priors; default: the default airframe)");
  fit_cmd->add_option("--motor", fit.motor, "RASP .eng motor file, replacing the airframe's");
  fit_cmd->add_option("--set", fit.sets,
                      "Override an airframe key: section.key=value (repeatable)");
  fit_cmd->add_option("--format", fit.format, "auto | tvc | altos | csv")
      ->check(CLI::IsMember({"auto", "tvc", "altos", "csv"}));
  fit_cmd->add_option("--columns", fit.columns,
                      "Generic CSV mapping, e.g. time=t:s,altitude=alt:ft,axial_accel=ax:g");
  fit_cmd->add_option("--report", fit.report, "JSON report file ('-': standard output)");
  fit_cmd->add_option("--residuals", fit.residuals,
                      "CSV of every fitted sample: time_s, channel, logged, model, residual, "
                      "sigma ('-': standard output)");
  fit_cmd->add_option("--write-airframe", fit.write_airframe,
                      "Write a copy of the airframe file with the fitted C_d and v_e ('-': "
                      "standard output)");
  fit_cmd->add_option("--scenario", fit.scenario,
                      "Scenario file whose [atmosphere] (the launch day's weather) the fit flies "
                      "in (default: ISA, no wind)");
  fit_cmd->add_flag("--fit-thrust-scale", fit.fit_thrust_scale, "Also fit a thrust scale");
  fit_cmd->add_flag("--fit-baro-port", fit.fit_baro_port,
                    "Also fit the barometer's static-port error C_p (altitude low by C_p V^2/2g0)");
  fit_cmd->add_flag("--no-axial-accel", fit.no_axial_accel,
                    "Do not use the log's axial accelerometer (altitude-only fit)");
  fit_cmd
      ->add_option("--rail-tilt-deg", fit.rail_tilt_deg,
                   "Launch rail angle from vertical, deg (default: the airframe's, vertical)")
      ->check(CLI::Range(0.0, 45.0));
  fit_cmd->add_flag("--quiet", fit.quiet, "No summary on stdout");

  IdentifyArgs ident;
  CLI::App* ident_cmd = app.add_subcommand(
      "identify",
      "Identify the servo, the delay, the control effectiveness and the gimbal zero from the "
      "flight computer's log (Ceres)");
  ident_cmd->add_option("--log", ident.log, "The flight computer's log (tvc-flight-log)")
      ->required();
  ident_cmd->add_option("--airframe", ident.airframe,
                        "Airframe TOML file (the model's figures; default: the default airframe)");
  ident_cmd->add_option("--motor", ident.motor, "RASP .eng motor file, replacing the airframe's");
  ident_cmd->add_option("--set", ident.sets,
                        "Override an airframe key: section.key=value (repeatable)");
  ident_cmd->add_option("--report", ident.report, "JSON report file ('-': standard output)");
  ident_cmd->add_option("--write-scenario", ident.write_scenario,
                        "Write a scenario whose hardware draws are centred on the identified "
                        "values ('-': standard output)");
  ident_cmd->add_option("--scenario", ident.scenario,
                        "The scenario --write-scenario starts from (default: the default one)");
  ident_cmd->add_flag("--quiet", ident.quiet, "No summary on stdout");

  ImportOrkArgs import_ork;
  CLI::App* import_cmd = app.add_subcommand(
      "import-ork", "Turn an OpenRocket design (.ork) into an airframe file (and a scenario)");
  import_cmd->add_option("design", import_ork.ork, "OpenRocket .ork file")->required();
  import_cmd->add_option("--out", import_ork.out, "Airframe TOML to write")->required();
  import_cmd->add_option("--scenario-out", import_ork.scenario_out,
                         "Scenario TOML to write with the simulation's launch conditions");
  import_cmd->add_option("--motors", import_ork.motors,
                         "Motor file (.eng, may hold many motors, or .rse) to find the motor in");
  import_cmd
      ->add_option("--simulation", import_ork.simulation,
                   "Stored simulation whose motor and launch conditions to use (from 1)")
      ->check(CLI::PositiveNumber);
  import_cmd->add_flag("--quiet", import_ork.quiet, "No summary on stdout");

  std::string keys_file;
  std::string keys_format = "markdown";
  CLI::App* keys_cmd = app.add_subcommand(
      "keys",
      "Print every key an airframe or scenario file may hold (docs/FORMATS.md's key reference)");
  keys_cmd->add_option("file", keys_file, "airframe or scenario")
      ->required()
      ->check(CLI::IsMember({"airframe", "scenario"}));
  keys_cmd->add_option("--format", keys_format, "Output format (markdown)")
      ->check(CLI::IsMember({"markdown"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    // --help and --version print and exit 0; every other command-line error is bad input.
    std::string what = e.what();
    if (const auto nl = what.find('\n'); nl != std::string::npos) what.resize(nl);
    std::fprintf(stderr, "tvc-tune: error: %s (see --help)\n", Excerpt(what, 300).c_str());
    return 2;
  }

  try {
    // "-" outputs keep standard output for themselves; the summary goes to standard error.
    const auto dash = [](const std::optional<std::string>& o) { return o && *o == "-"; };
    if ((sim_cmd->parsed() && dash(sim.report)) ||
        (eval_cmd->parsed() && (dash(eval.report) || dash(eval.flights_csv))) ||
        (sens_cmd->parsed() && (dash(sens.report) || dash(sens.csv))) ||
        (preflight_cmd->parsed() && dash(preflight.report)) ||
        (fit_cmd->parsed() &&
         (dash(fit.report) || dash(fit.residuals) || dash(fit.write_airframe))) ||
        (ident_cmd->parsed() && (dash(ident.report) || dash(ident.write_scenario))) ||
        (!sim_cmd->parsed() && !eval_cmd->parsed() && !fit_cmd->parsed() &&
         (dash(tune.report) || dash(tune.trace_csv) || dash(tune.out))))
      ReserveStdout();
    // Tuning polls the stop flag (it ends the search early and writes nothing), and so do
    // evaluate and sensitivity between their batches of flights (evaluate's flights CSV is being
    // written); the other commands stop at once, their outputs untouched.
    const bool tuning =
        !sim_cmd->parsed() && !eval_cmd->parsed() && !fit_cmd->parsed() && !ident_cmd->parsed();
    InstallStopSignalHandlers(tuning || eval_cmd->parsed() || sens_cmd->parsed());
    if (sim_cmd->parsed()) {
      sim.control = sim_control == "on";
      return RunSim(sim);
    }
    if (eval_cmd->parsed()) {
      eval.control = eval_control == "on";
      eval.flights_given = eval_flights->count() > 0;
      return RunEvaluate(eval);
    }
    if (sens_cmd->parsed()) return RunSensitivity(sens);
    if (fit_cmd->parsed()) return RunFit(fit);
    if (ident_cmd->parsed()) return RunIdentify(ident);
    if (margins_cmd->parsed()) return RunMargins(margins);
    if (robust_cmd->parsed()) return RunRobustness(robust);
    if (preflight_cmd->parsed()) return RunPreflight(preflight);
    if (import_cmd->parsed()) return RunImportOrk(import_ork);
    if (keys_cmd->parsed()) {
      std::fputs(KeysMarkdown(keys_file).c_str(), stdout);
      return std::fflush(stdout) == 0 ? 0 : 2;
    }
    return RunTune(tune, StopRequested());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "tvc-tune: error: out of memory\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tvc-tune: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace
