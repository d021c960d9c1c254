// tvc-tune fit: reads a flight log, fits C_d and v_e (fit.hpp), prints a summary, writes the
// JSON report and the residuals (fit_report.hpp) and, on request, a copy of the airframe file
// with the fitted values.
#include <fmt/core.h>
#include <glog/logging.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/fit/fit.hpp"
#include "tvc/tuner/fit/fit_report.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/json_writer.hpp"
#include "tvc/tuner/formats/toml_edit.hpp"

namespace tvc::tuner {

namespace {

namespace fs = std::filesystem;

// The format the arguments name (none for auto); before the log is read, so that --format csv
// without a mapping asks for it instead of failing to recognise the file.
std::optional<LogFormat> WantedFormat(const FitArgs& args) {
  const std::string f = args.format.value_or("auto");
  if (f == "auto") return std::nullopt;
  const std::optional<LogFormat> want = f == "tvc"     ? std::optional(LogFormat::kOwn)
                                        : f == "altos" ? std::optional(LogFormat::kAltos)
                                        : f == "csv"   ? std::optional(LogFormat::kGeneric)
                                                       : std::nullopt;
  if (!want) throw std::runtime_error("--format: must be auto, tvc, altos or csv, got " + f);
  if (f == "csv" && !args.columns)
    throw std::runtime_error(
        "--format csv needs --columns (the column mapping, e.g. "
        "--columns \"time=t:s,altitude=alt:ft,axial_accel=ax:g\")");
  return want;
}

void CheckFormat(const FitArgs& args, const LoggedFlight& log) {
  const std::optional<LogFormat> want = WantedFormat(args);
  if (!want) return;
  const std::string f = args.format.value_or("auto");
  if (log.format != *want)
    throw std::runtime_error(args.log + ": --format " + f + " given, but the file reads as " +
                             LogFormatName(log.format));
}

// The airframe file with the fitted values (and the --set / --motor the fit used), comments kept.
std::string UpdatedAirframe(const FitArgs& args, const fs::path& airframe_path,
                            const Airframe& airframe, const FitResult& r) {
  std::vector<std::pair<std::string, std::string>> updates;
  for (const std::string& s : args.sets) updates.push_back(SplitSetOption(s));
  updates.emplace_back("aero.cd", FormatDouble(r.Get("cd").value));
  updates.emplace_back("motor.exhaust_velocity_mps",
                       FormatDouble(r.Get("exhaust_velocity_mps").value));
  // The motor file is relative to the airframe file: re-express it relative to the output.
  const fs::path motor = args.motor
                             ? fs::absolute(*args.motor)
                             : fs::absolute(airframe_path).parent_path() / airframe.motor.file;
  const fs::path out_dir = fs::absolute(*args.write_airframe).parent_path();
  const std::string rel = fs::proximate(motor.lexically_normal(), out_dir).generic_string();
  if (args.motor || rel != airframe.motor.file) updates.emplace_back("motor.file", JsonQuote(rel));
  return UpdateTomlKeys(ReadFile(airframe_path), updates);
}

}  // namespace

int RunFit(const FitArgs& args) {
  const fs::path airframe_path =
      AirframePathOrDefault(args.airframe ? std::optional<fs::path>(*args.airframe) : std::nullopt);
  const Airframe airframe = LoadAirframe(
      airframe_path, args.sets, args.motor ? std::optional<fs::path>(*args.motor) : std::nullopt);
  WantedFormat(args);
  const LoggedFlight log = ReadFlightLog(args.log, args.columns);
  CheckFormat(args, log);

  FitOptions opt;
  if (args.scenario) opt.atmosphere = LoadScenario(*args.scenario).atmosphere.profile;
  opt.fit_thrust_scale = args.fit_thrust_scale;
  opt.fit_baro_port = args.fit_baro_port;
  // The ignition time is always fitted: held at its first estimate, that estimate's error would
  // not enter the sigmas.
  opt.fit_time_offset = true;
  opt.use_axial_accel = !args.no_axial_accel;
  if (args.rail_tilt_deg) opt.rail_tilt_deg = *args.rail_tilt_deg;
  // Ceres reports through glog: its warnings and errors on a bad log are not the user's
  // messages (a bad log is reported as one line, below).
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("tvc-tune");
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_FATAL;
  FitResult r;
  try {
    r = FitFlight(airframe, log, opt);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.starts_with(args.log)) throw;
    throw std::runtime_error(args.log + ": " + what);
  }
  // Build every output before writing any.
  const std::string report = DumpJson(FitReportJson(r, args.log, airframe_path.string()));
  const std::string residuals = FitResidualsCsv(r);
  std::string updated;
  if (args.write_airframe) {
    updated = UpdatedAirframe(args, airframe_path, airframe, r);
    // The written file must load as it is: check a copy beside the target first (a temporary
    // file that is never published; its motor path is relative to that directory).
    const fs::path target = *args.write_airframe == "-" ? fs::path("stdout-airframe.toml")
                                                        : fs::path(*args.write_airframe);
    OutputFiles check;
    check.Add(fs::path(target).concat(".check"), updated);
    check.Stage();
    try {
      if (!check.StagedPath(0).empty()) LoadAirframe(check.StagedPath(0));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(target.string() +
                               ": the updated airframe does not load: " + e.what());
    }
  }

  if (!args.quiet) {
    fmt::print("fit of {} ({}, {} rows, window {:.2f}-{:.2f} s, axis from the {})\n", args.log,
               LogFormatName(log.format), log.time_s.size(), r.t_start_s, r.t_end_s, r.axis_source);
    for (const FitParameter& p : r.parameters) {
      if (!p.fitted) {
        fmt::print("  {:<22} {:>12.6g}  (held; prior {:.6g})\n", p.name, p.value, p.prior);
        continue;
      }
      fmt::print("  {:<22} {:>12.6g} +- {:<10.3g} prior {:.6g} +- {:.3g}{}\n", p.name, p.value,
                 p.sigma, p.prior, p.prior_sigma,
                 p.nuisance ? "  (nuisance)" : (p.identifiable ? "" : "  NOT IDENTIFIABLE"));
    }
    for (const FitChannel& c : r.channels) {
      const char* unit = c.name == "altitude" ? "m" : c.name == "axial_accel" ? "m/s^2" : "m/s";
      fmt::print("  residual {:<14} rms {:.4g} {} (noise {:.3g} {}, {} samples)\n", c.name, c.rms,
                 unit, c.noise_sigma, unit, c.samples);
    }
    fmt::print("  apogee: logged {:.1f} m, fitted model {:.1f} m, file's values {:.1f} m\n",
               r.logged_apogee_m, r.predicted_apogee_m, r.prior_apogee_m);
    fmt::print("  {} iterations, {:.3f} s, {}\n", r.iterations, r.solve_time_s,
               r.converged ? "converged" : "NOT converged: " + r.termination);
    for (const std::string& n : r.notes) fmt::print("  note: {}\n", n);
  }
  OutputFiles outputs;
  if (args.report) outputs.Add(*args.report, report);
  if (args.residuals) outputs.Add(*args.residuals, residuals);
  if (args.write_airframe) outputs.Add(*args.write_airframe, updated);
  if (!outputs.Commit()) return 130;
  if (args.write_airframe && !args.quiet) fmt::print("wrote {}\n", *args.write_airframe);
  return 0;
}

}  // namespace tvc::tuner
