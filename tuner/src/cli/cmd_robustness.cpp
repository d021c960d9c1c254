// tvc-tune robustness: two gains headers flown on the same Monte Carlo flights under one plant
// change at a time (campaign/robustness.hpp), so a team sees where one header is more fragile
// than the other.
#include <fmt/format.h>

#include <chrono>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/campaign/robustness.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

int RunRobustness(const RobustnessArgs& args) {
  if (args.flights <= 0) throw std::runtime_error("--flights must be at least 1");
  const World world = LoadWorld(args.world);
  std::string path_a, path_b;
  const GainsHeader ha = LoadGainsHeader(args.gains, &path_a);
  const fw::Config ca = ConfigFromHeader(ha);
  const std::string against = args.against ? *args.against : ReferenceGainsHeaderPath();
  const GainsHeader hb = LoadGainsHeader(against, &path_b);
  const fw::Config cb = ConfigFromHeader(hb);
  const SilOptions base_options = MakeSilOptions(args.world, StopAt::kApogee);
  const FlightSet base_set = MakeFlightSet(world.scenario, args.world.seed, 0, args.flights);

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<RobustnessRow> rows =
      FlyRobustness(world.airframe, ca, cb, base_set, base_options, args.threads);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  CsvWriter csv({"group", "change", "a_mean_deg", "a_p95_deg", "a_failures", "b_mean_deg",
                 "b_p95_deg", "b_failures", "difference_percent"});
  Json report = Json::object();
  report["command"] = "robustness";
  report["airframe"] = world.airframe_path;
  report["scenario"] = world.scenario_path;
  report["gains_header"] = path_a;
  report["against_header"] = path_b;
  // What tvc-tune preflight --robustness-report checks the sweep was made for.
  report["gains_header_hash"] = ha.file_hash;
  report["against_header_hash"] = hb.file_hash;
  report["airframe_hash"] = world.airframe.content_hash;
  report["scenario_hash"] = world.scenario.content_hash;
  report["tolerance_percent"] = kRobustnessTolerancePercent;
  report["flights"] = args.flights;
  report["seed"] = args.world.seed;
  Json jrows = Json::array();
  int worse_rows = 0;
  double worst = -1e9;
  for (const RobustnessRow& r : rows) {
    const double diff = r.difference_percent();
    worst = std::max(worst, diff);
    if (r.worse()) ++worse_rows;
    csv.Cell(r.group).Cell(r.label).Cell(r.a.tilt_rms_deg.mean).Cell(r.a.tilt_rms_deg.p95);
    csv.Cell(static_cast<double>(r.a.failures)).Cell(r.b.tilt_rms_deg.mean);
    csv.Cell(r.b.tilt_rms_deg.p95).Cell(static_cast<double>(r.b.failures)).Cell(diff);
    csv.EndRow();
    Json j = Json::object();
    j["group"] = r.group;
    j["change"] = r.label;
    j["roll"] = r.roll;
    j["gains"] = EvaluationJson(r.a);
    j["against"] = EvaluationJson(r.b);
    j["difference_percent"] = diff;
    jrows.push_back(std::move(j));
  }
  report["rows"] = std::move(jrows);
  report["worst_difference_percent"] = worst;
  report["rows_worse_by_3_percent_or_more_failures"] = worse_rows;
  report["seconds"] = seconds;
  const std::string report_text = DumpJson(report);
  const std::string csv_text = csv.str();
  if (args.report) WriteFileAtomic(*args.report, report_text);
  if (args.csv) WriteFileAtomic(*args.csv, csv_text);

  fmt::print("robustness of {} (A: Kp {:.4g}, Ki {:.4g}, Kd {:.4g}, cutoff {:.4g} Hz)\n", path_a,
             ca.kp_per_s2, ca.ki_per_s3, ca.kd_per_s, ca.cutoff_hz);
  fmt::print("  against {} (B: Kp {:.4g}, Ki {:.4g}, Kd {:.4g}, cutoff {:.4g} Hz)\n", path_b,
             cb.kp_per_s2, cb.ki_per_s3, cb.kd_per_s, cb.cutoff_hz);
  fmt::print(
      "  {} flights per row, seed {}, one plant change at a time; tilt RMS over the powered "
      "ascent, deg\n",
      args.flights, args.world.seed);
  fmt::print("  {:<20} {:<16} {:>7} {:>7} {:>5}   {:>7} {:>7} {:>5}   {:>7}\n", "change", "",
             "A mean", "A p95", "fail", "B mean", "B p95", "fail", "A vs B");
  for (const RobustnessRow& r : rows)
    fmt::print("  {:<20} {:<16} {:>7.3f} {:>7.3f} {:>5}   {:>7.3f} {:>7.3f} {:>5}   {:>+6.1f}%\n",
               r.group, r.label, r.a.tilt_rms_deg.mean, r.a.tilt_rms_deg.p95, r.a.failures,
               r.b.tilt_rms_deg.mean, r.b.tilt_rms_deg.p95, r.b.failures, r.difference_percent());
  fmt::print("  rows where A is more than 3 % worse than B or fails more often: {}; {:.1f} s\n",
             worse_rows, seconds);
  return 0;
}

}  // namespace tvc::tuner
