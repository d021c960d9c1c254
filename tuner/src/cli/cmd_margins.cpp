// tvc-tune margins: the classical stability margins of a gains header's attitude loop at rail
// exit, maximum dynamic pressure and burnout of the nominal flight (margins.hpp), with the
// frequency responses and step responses for scripts/plot_margins.py.
#include <fmt/format.h>

#include <cmath>

#include "tvc/core/math.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

int RunMargins(const MarginsArgs& args) {
  const World world = LoadWorld(args.world);
  std::string header_path;
  const GainsHeader header = LoadGainsHeader(args.gains, &header_path);
  const fw::Config config = ConfigFromHeader(header);
  const MarginLimits& limits = world.airframe.margin_limits;
  const MarginReport report =
      MarginsAtKeyConditions(world.airframe, world.scenario, config, args.world.step_s);

  Json j = Json::object();
  j["command"] = "margins";
  j["airframe"] = world.airframe_path;
  j["gains_header"] = header_path;
  j["gains"] = GainsJson(GainsFromConfig(config));
  Json timing = Json::object();
  timing["control_rate_hz"] = report.timing.control_rate_hz;
  timing["step_s"] = report.timing.step_s;
  timing["time_constant_s"] = report.timing.time_constant_s;
  timing["update_hz"] = report.timing.update_hz;
  timing["rate_limit_dps"] = report.timing.rate_limit_dps;
  timing["sensor_latency_ticks"] = report.timing.sensor_latency_ticks;
  timing["lowest_demanded_hz"] = report.timing.lowest_demanded_hz;
  j["timing"] = std::move(timing);
  Json m = MarginsJson(report, limits);
  j["limits"] = m["limits"];
  j["meets_limits"] = m["meets_limits"];
  j["conditions"] = m["conditions"];

  // Frequency and step responses of each condition, for the plots.
  const double nyquist_hz = 0.5 * report.timing.control_rate_hz;
  Json responses = Json::array();
  for (const FlightCondition& c : report.conditions) {
    std::vector<double> f, mag, phase, re, im;
    constexpr int kPoints = 400;
    double unwrap = 0.0, last = 0.0;
    for (int i = 0; i < kPoints; ++i) {
      const double fi = 0.05 * std::pow(nyquist_hz / 0.05, static_cast<double>(i) / (kPoints - 1));
      const std::complex<double> l = OpenLoop(config, c, report.timing, 2.0 * kPi * fi);
      double ph = std::arg(l) * kRadToDeg;
      if (i > 0) {
        while (ph + unwrap - last > 180.0) unwrap -= 360.0;
        while (ph + unwrap - last < -180.0) unwrap += 360.0;
      }
      last = ph + unwrap;
      f.push_back(fi);
      mag.push_back(20.0 * std::log10(std::abs(l)));
      phase.push_back(last);
      re.push_back(l.real());
      im.push_back(l.imag());
    }
    const std::vector<double> step = StepResponse(config, c, report.timing, 2.0);
    std::vector<double> t;
    for (size_t k = 0; k < step.size(); ++k)
      t.push_back(static_cast<double>(k) / report.timing.control_rate_hz);
    Json r = Json::object();
    r["name"] = c.name;
    r["frequency_hz"] = f;
    r["magnitude_db"] = mag;
    r["phase_deg"] = phase;
    r["real"] = re;
    r["imag"] = im;
    r["step_t_s"] = t;
    r["step_tilt"] = step;
    responses.push_back(std::move(r));
  }
  j["responses"] = std::move(responses);

  // Along the powered ascent, every 10th tick.
  const std::vector<FlightCondition> along_all = NominalConditions(world.airframe, config);
  std::vector<FlightCondition> along;
  for (size_t i = 0; i < along_all.size(); i += 10) along.push_back(along_all[i]);
  const std::vector<Margins> am = MarginsAlong(config, report.timing, along);
  Json a = Json::object();
  std::vector<double> at, av, agm, agl, apm, adm, awc;
  for (size_t i = 0; i < along.size(); ++i) {
    at.push_back(along[i].t_s);
    av.push_back(along[i].speed_mps);
    agm.push_back(am[i].gain_margin_db);
    agl.push_back(am[i].gain_margin_low_db);
    apm.push_back(am[i].phase_margin_deg);
    adm.push_back(1e3 * am[i].delay_margin_s);
    awc.push_back(am[i].crossover_hz);
  }
  a["t_s"] = at;
  a["speed_mps"] = av;
  a["gain_margin_db"] = agm;
  a["gain_margin_low_db"] = agl;
  a["phase_margin_deg"] = apm;
  a["delay_margin_ms"] = adm;
  a["crossover_hz"] = awc;
  j["along"] = std::move(a);
  const std::string text = DumpJson(j);
  if (args.report) WriteFileAtomic(*args.report, text);

  fmt::print("margins of {} (Kp {:.4g}, Ki {:.4g}, Kd {:.4g}, cutoff {:.4g} Hz) on {}\n",
             header_path, config.kp_per_s2, config.ki_per_s3, config.kd_per_s, config.cutoff_hz,
             world.airframe.name);
  for (const std::string& line : MarginLines(report)) fmt::print("  {}\n", line);
  double min_dm = std::numeric_limits<double>::infinity();
  for (const Margins& x : am) min_dm = std::min(min_dm, x.stable ? x.delay_margin_s : 0.0);
  fmt::print("  smallest delay margin along the powered ascent: {:.1f} ms\n", 1e3 * min_dm);
  fmt::print("  limits GM >= {:g} dB (both ways), PM >= {:g} deg, DM >= {:g} ticks: {}\n",
             limits.gain_margin_db(), limits.phase_margin_deg(), limits.delay_margin_ticks(),
             report.meets(limits) ? "met at all three conditions" : "NOT met");
  return 0;
}

}  // namespace tvc::tuner
