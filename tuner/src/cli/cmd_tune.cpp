// tvc-tune (the default action): tune the gains over Monte Carlo SIL flights, validate on fresh
// flights, write the generated header.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/tune/first_gains.hpp"
#include "tvc/tuner/tune/optimize.hpp"
#include "tvc/tuner/tune/report.hpp"
#include "tvc/tuner/tune/verdict.hpp"

namespace tvc::tuner {

namespace {

void PrintProgress(const Progress& p) {
  const double left =
      p.evaluations > 0 ? p.elapsed_s / p.evaluations * (p.max_evals - p.evaluations) : 0.0;
  std::fprintf(stderr, "\r  eval %4d/%-4d  best %8.4f deg  %6.0f flights/s  ~%4.0f s left  ",
               p.evaluations, p.max_evals, p.best, p.flights_per_s, left);
  std::fflush(stderr);
}

}  // namespace

int RunTune(const TuneArgs& args, const std::atomic<bool>& interrupted) {
  const World world = LoadWorld(args.world);
  std::string start_path;
  const GainsHeader start_header = LoadGainsHeader(args.gains, &start_path);
  Gains start = GainsFromHeader(start_header);

  TuneOptions o;
  o.objective.kind = ParseObjective(args.objective);
  o.flights = args.flights;
  o.validation_flights = args.validation_flights;
  o.seed = args.world.seed;
  o.max_evals = args.max_evals;
  o.algorithm = args.algorithm;
  o.threads = args.threads;
  o.bounds = world.scenario.tuning ? *world.scenario.tuning : world.airframe.tuning;
  o.margin_limits = world.airframe.margin_limits;
  o.sil = MakeSilOptions(args.world, StopAt::kApogee);
  CheckAlgorithm(o.algorithm);
  // The airframe's figures must make a valid header before any flight is flown (a candidate
  // whose configuration throws would only score the failure penalty).
  const fw::Config base = ConfigForAirframe(world.airframe, start);
  // The start: the header named by --gains; without one, the committed header when it was made
  // for this airframe, else gains from the airframe's own figures (tune/first_gains.hpp).
  std::string start_from = start_path;
  if (!args.gains && !HeaderMismatchWarnings(start_header, start_path, world).empty()) {
    const FirstGainsReport first =
        FirstGains(world.airframe, world.scenario, base, start, o.bounds);
    start = first.gains;
    start_from = first.summary;
    std::fprintf(stderr, "start: %s was made for another airframe; gains %s\n", start_path.c_str(),
                 first.summary.c_str());
  }
  const std::string out_path = args.out ? *args.out : DefaultGainsHeaderPath();

  const bool tty = isatty(fileno(stderr)) != 0;
  if (tty)
    std::fprintf(stderr, "tuning %s on %d flights (%s, budget %d evaluations)\n",
                 std::string(ObjectiveName(o.objective.kind)).c_str(), o.flights,
                 o.algorithm.c_str(), o.max_evals);
  std::function<void(const Progress&)> progress;
  if (tty) progress = PrintProgress;
  const TuneResult r = Tune(world.airframe, world.scenario, start, o, &interrupted, progress);
  if (tty) std::fputs("\n", stderr);

  // The verdict and the provenance (tune/verdict.hpp); a stop request at any moment (the search,
  // the validation flights) counts as an interruption.
  TuneInputs inputs;
  inputs.airframe_path = world.airframe_path;
  inputs.scenario_path = world.scenario_path;
  inputs.start_header = start_path;
  inputs.start_from = start_from;
  const TuneVerdict verdict =
      JudgeTuning(world.airframe, world.scenario, o, r, inputs, interrupted.load());
  const bool was_interrupted = verdict.interrupted;
  const std::string& refusal = verdict.refusal;
  const Provenance& p = verdict.provenance;
  const MarginLimits& lim = o.margin_limits;
  const std::string header_text = FormatGainsHeader(MakeGainsHeader(world.airframe, r.best, p));

  const bool write = !args.dry_run && !was_interrupted && (refusal.empty() || args.force);
  // The header's hash (formats/gains_header.hpp): what the firmware built with it prints at boot.
  const std::string header_hash = GainsHeaderHash(header_text);
  Json report_json =
      TuneReportJson(o, r, verdict, inputs, write ? std::optional(out_path) : std::nullopt);
  if (write) report_json["header_hash"] = header_hash;
  const std::string report_text = DumpJson(report_json);
  const std::string trace_text = args.trace_csv ? TuningTraceCsv(r.trace, o.bounds) : std::string();

  // An interrupted run writes nothing: every old output stays as it was.
  bool published = false;
  if (!was_interrupted) {
    OutputFiles outputs;
    if (write) outputs.Add(out_path, header_text);
    if (args.report) outputs.Add(*args.report, report_text);
    if (args.trace_csv) outputs.Add(*args.trace_csv, trace_text);
    published = outputs.Commit(&interrupted);
  }

  fmt::print(
      "objective {} | {} training flights, {} validation flights | {} evaluations in {:.1f} s\n",
      p.objective, o.flights, o.validation_flights, r.evaluations, r.seconds);
  const auto gains_line = [&](const Gains& g) {
    std::string line;
    for (const TunedFigure* f : SearchedFigures(o.bounds))
      line += fmt::format("{}{} {:8.4g} {}", line.empty() ? "" : "  ", f->figure.label, g.*f->gain,
                          f->figure.unit);
    return line;
  };
  fmt::print("  start: {}\n", gains_line(r.start));
  fmt::print("  best:  {}\n", gains_line(r.best));
  fmt::print("  training score ({}):   start {:.4f} deg, best {:.4f} deg\n", p.objective,
             r.start_training, r.best_training);
  if (r.validated)
    fmt::print(
        "  validation score ({}): start {:.4f} deg ({} failures), best {:.4f} deg ({} failures): "
        "{:+.1f} %\n",
        p.objective, r.start_validation, r.start_validation_eval.failures, r.best_validation,
        r.best_validation_eval.failures, -100.0 * (1.0 - r.best_validation / r.start_validation));
  fmt::print(
      "  margins of the best (limits GM >= {:g} dB, PM >= {:g} deg, DM >= {:g} ticks: {}):\n",
      lim.gain_margin_db(), lim.phase_margin_deg(), lim.delay_margin_ticks(),
      r.best_margins.meets(lim) ? "met" : "NOT met");
  for (const std::string& line : MarginLines(r.best_margins)) fmt::print("    {}\n", line);
  if (!published) {
    fmt::print("  interrupted: nothing written, every old output as it was\n");
    return 130;
  }
  if (!refusal.empty())
    fmt::print("  header not {}: {}{}\n", write ? "refused (forced)" : "written", refusal,
               write ? "" : " (--force writes it anyway)");
  if (!r.diagnosis.empty()) {
    fmt::print("  the gains nearest to meeting the margins:\n");
    for (const std::string& line : r.diagnosis) fmt::print("    {}\n", line);
  }
  if (write)
    fmt::print("  wrote {} (header hash {})\n", out_path, header_hash);
  else if (args.dry_run)
    fmt::print("  dry run: header not written\n");
  return refusal.empty() ? 0 : 3;
}

}  // namespace tvc::tuner
