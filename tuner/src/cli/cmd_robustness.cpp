// tvc-tune robustness: two gains headers flown on the same Monte Carlo flights under one plant
// change at a time (servo rate and lag, servo refresh, loop latency, inertia, thrust,
// vibration, roll), so a team sees where one header is more fragile than the other. Each change is
// applied on top of the scenario's own draws (servo rate x0.5 halves every flight's drawn rate);
// "latency" is a pure delay added to the loop (SilOptions::margin.extra_delay_s).
#include <fmt/format.h>

#include <chrono>
#include <functional>

#include "tvc/core/math.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

namespace {

// One plant change: applied to a copy of the airframe, the flights' draws and the SIL options.
struct PlantChange {
  std::string group;  // what is changed
  std::string label;  // by how much
  std::function<void(Airframe&, FlightSet&, SilOptions&)> apply;
};

std::vector<PlantChange> Changes() {
  std::vector<PlantChange> out;
  out.push_back({"none", "nominal hardware", [](Airframe&, FlightSet&, SilOptions&) {}});
  for (double f : {0.5, 0.75, 1.25, 1.5})
    out.push_back({"servo rate", fmt::format("x{:g}", f),
                   [f](Airframe& a, FlightSet&, SilOptions&) { a.gimbal.rate_limit_dps *= f; }});
  for (double f : {0.5, 2.0, 4.0})
    out.push_back({"servo time constant", fmt::format("x{:g}", f),
                   [f](Airframe& a, FlightSet&, SilOptions&) { a.gimbal.time_constant_s *= f; }});
  for (double hz : {50.0, 100.0})
    out.push_back(
        {"servo refresh", fmt::format("{:g} Hz", hz), [hz](Airframe& a, FlightSet& s, SilOptions&) {
           a.gimbal.update_hz = hz;
           for (Disturbances& d : s.draws) d.gimbal.update_hz = hz;
         }});
  for (double ms : {10.0, 20.0})
    out.push_back(
        {"latency", fmt::format("+{:g} ms", ms),
         [ms](Airframe&, FlightSet&, SilOptions& o) { o.margin.extra_delay_s = 1e-3 * ms; }});
  for (double f : {0.7, 1.3})
    out.push_back({"inertia", fmt::format("{:+.0f} %", 100.0 * (f - 1.0)),
                   [f](Airframe&, FlightSet& s, SilOptions&) {
                     for (Disturbances& d : s.draws) d.vehicle.inertia_scale *= f;
                   }});
  for (double f : {0.9, 1.1})
    out.push_back({"thrust", fmt::format("{:+.0f} %", 100.0 * (f - 1.0)),
                   [f](Airframe&, FlightSet& s, SilOptions&) {
                     for (Disturbances& d : s.draws) d.vehicle.thrust_scale *= f;
                   }});
  // The scenario's vibration draw (its scale per flight, itself around 1) times this factor.
  for (double f : {0.0, 2.0, 3.0})
    out.push_back({"vibration", fmt::format("x{:g}", f), [f](Airframe&, FlightSet& s, SilOptions&) {
                     for (Disturbances& d : s.draws) d.vibration.scale *= f;
                   }});
  // Roll (docs/DESIGN.md, "Roll"): the motor's roll torque added to every flight's (N m at its
  // average thrust, scaled with the thrust), every fin misaligned the same way (a cant, the
  // worst case of a per-fin error), and a roll rate held from rail exit.
  for (double nm : {0.01, 0.05})
    out.push_back(
        {"roll torque", fmt::format("+{:g} N m", nm), [nm](Airframe&, FlightSet& s, SilOptions&) {
           for (Disturbances& d : s.draws) d.vehicle.motor_roll_torque_nm += nm;
         }});
  for (double deg : {0.5, 1.0})
    out.push_back({"fin misalignment", fmt::format("+{:g} deg", deg),
                   [deg](Airframe& a, FlightSet&, SilOptions&) {
                     for (FinParams& f : a.fin_sets) f.cant_deg += deg;
                   }});
  for (double rps : {1.0, 2.0, 3.0})
    out.push_back(
        {"roll rate", fmt::format("{:g} rev/s", rps), [rps](Airframe&, FlightSet& s, SilOptions&) {
           for (Disturbances& d : s.draws) d.vehicle.held_roll_rate_radps = 2.0 * kPi * rps;
         }});
  return out;
}

struct Row {
  std::string group, label;
  Evaluation a, b;
};

}  // namespace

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
  std::vector<Row> rows;
  for (const PlantChange& change : Changes()) {
    Airframe airframe = world.airframe;
    FlightSet set = base_set;
    SilOptions options = base_options;
    change.apply(airframe, set, options);
    Row r{change.group, change.label, {}, {}};
    r.a = Evaluate(FlyAll(airframe, ca, set, options, args.threads));
    r.b = Evaluate(FlyAll(airframe, cb, set, options, args.threads));
    rows.push_back(std::move(r));
  }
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
  report["flights"] = args.flights;
  report["seed"] = args.world.seed;
  Json jrows = Json::array();
  int worse_rows = 0;
  double worst = -1e9;
  for (const Row& r : rows) {
    const double diff = 100.0 * (r.a.tilt_rms_deg.mean / r.b.tilt_rms_deg.mean - 1.0);
    worst = std::max(worst, diff);
    if (diff > 3.0 || r.a.failures > r.b.failures) ++worse_rows;
    csv.Cell(r.group).Cell(r.label).Cell(r.a.tilt_rms_deg.mean).Cell(r.a.tilt_rms_deg.p95);
    csv.Cell(static_cast<double>(r.a.failures)).Cell(r.b.tilt_rms_deg.mean);
    csv.Cell(r.b.tilt_rms_deg.p95).Cell(static_cast<double>(r.b.failures)).Cell(diff);
    csv.EndRow();
    Json j = Json::object();
    j["group"] = r.group;
    j["change"] = r.label;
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
  for (const Row& r : rows)
    fmt::print("  {:<20} {:<16} {:>7.3f} {:>7.3f} {:>5}   {:>7.3f} {:>7.3f} {:>5}   {:>+6.1f}%\n",
               r.group, r.label, r.a.tilt_rms_deg.mean, r.a.tilt_rms_deg.p95, r.a.failures,
               r.b.tilt_rms_deg.mean, r.b.tilt_rms_deg.p95, r.b.failures,
               100.0 * (r.a.tilt_rms_deg.mean / r.b.tilt_rms_deg.mean - 1.0));
  fmt::print("  rows where A is more than 3 % worse than B or fails more often: {}; {:.1f} s\n",
             worse_rows, seconds);
  return 0;
}

}  // namespace tvc::tuner
