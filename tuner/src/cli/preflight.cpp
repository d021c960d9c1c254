// The preflight checklist; see preflight.hpp.
#include "tvc/tuner/cli/preflight.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "tvc/core/math.hpp"
#include "tvc/core/wind.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/campaign/robustness.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/formats/intel_hex.hpp"
#include "tvc/tuner/tune/first_gains.hpp"
#include "tvc/tuner/tune/infeasible.hpp"

namespace tvc::tuner {

namespace {

std::string StringOr(const GainsHeader& h, const char* name, const std::string& fallback) {
  for (const auto& [k, v] : h.strings)
    if (k == name) return v;
  return fallback;
}

bool IsHexHash(const std::string& s) {
  return s.size() == 16 && std::all_of(s.begin(), s.end(), [](char c) {
           return std::isxdigit(static_cast<unsigned char>(c)) != 0;
         });
}

// The command that tunes this airframe on this scenario into `out` (default: the header checked).
std::string TuneCommand(const PreflightInputs& in, const std::string& out = {}) {
  return fmt::format("tvc-tune --airframe {} --scenario {} --objective tilt_rms --out {}",
                     in.world.airframe_path, in.world.scenario_path,
                     out.empty() ? in.gains_path : out);
}

// A header of this airframe's own, for a fix that must not overwrite another airframe's header.
std::string OwnHeader(const PreflightInputs& in) {
  return std::filesystem::path(in.world.airframe_path).stem().string() + "_gains.h";
}

PreflightCheck Fail(std::string name, std::string summary, std::string fix) {
  PreflightCheck c;
  c.name = std::move(name);
  c.status = CheckStatus::kFail;
  c.summary = std::move(summary);
  c.fix = std::move(fix);
  return c;
}

PreflightCheck Pass(std::string name, std::string summary) {
  PreflightCheck c;
  c.name = std::move(name);
  c.summary = std::move(summary);
  return c;
}

PreflightCheck CheckProvenance(const PreflightInputs& in, const GainsHeader& h) {
  const std::string airframe_hash = StringOr(h, "kProvenanceAirframeHash", "");
  const std::string scenario_hash = StringOr(h, "kProvenanceScenarioHash", "");
  if (!IsHexHash(airframe_hash) || !IsHexHash(scenario_hash)) {
    return Fail("provenance",
                fmt::format("the header names no airframe and scenario hash (\"{}\", \"{}\"): "
                            "not written by a tuning run",
                            airframe_hash, scenario_hash),
                TuneCommand(in, OwnHeader(in)));
  }
  const std::vector<std::string> warnings = HeaderMismatchWarnings(h, in.gains_path, in.world);
  if (!warnings.empty()) {
    PreflightCheck c = Fail("provenance",
                            "the header was made for another airframe, motor or scenario than "
                            "the files given",
                            TuneCommand(in, OwnHeader(in)) + ", then check that header");
    c.details = warnings;
    return c;
  }
  return Pass(
      "provenance",
      fmt::format("tuned for {} (hash {}) on {} (hash {}); the estimator's figures and "
                  "thrust curve are this airframe's and motor's",
                  std::filesystem::path(in.world.airframe_path).filename().string(), airframe_hash,
                  std::filesystem::path(in.world.scenario_path).filename().string(),
                  scenario_hash));
}

PreflightCheck CheckVerdict(const PreflightInputs& in, const GainsHeader& h) {
  const std::string verdict = StringOr(h, "kProvenanceVerdict", "");
  if (verdict == kVerdictValidated) {
    const auto number = [&](const char* name) {
      return h.HasNumber(name) ? h.Number(name) : std::nan("");
    };
    return Pass("verdict", fmt::format("the tuning run validated it (validation score {:.4f} deg "
                                       "on its fresh flights, objective {})",
                                       number("kProvenanceValidationScore"),
                                       StringOr(h, "kProvenanceObjective", "unknown")));
  }
  if (verdict.rfind(kVerdictForcedPrefix, 0) == 0) {
    return Fail("verdict",
                "written with --force after the tuner refused it: " +
                    verdict.substr(std::string(kVerdictForcedPrefix).size()),
                TuneCommand(in) + " (without --force; exit 0 means accepted)");
  }
  return Fail("verdict",
              verdict.empty() ? "the header records no tuning verdict (kProvenanceVerdict): "
                                "written by hand or before tvc-tune recorded it"
                              : "unknown tuning verdict '" + Excerpt(verdict) + "'",
              TuneCommand(in));
}

PreflightCheck CheckMargins(const PreflightInputs& in, const MarginReport& report) {
  const MarginLimits& lim = in.world.airframe.margin_limits;
  const std::string limits =
      fmt::format("GM >= {:g} dB both ways, PM >= {:g} deg, DM >= {:g} ticks", lim.gain_margin_db(),
                  lim.phase_margin_deg(), lim.delay_margin_ticks());
  PreflightCheck c =
      report.meets(lim)
          ? Pass("margins", "meets the airframe's margin limits (" + limits + ")")
          : Fail("margins", "misses the airframe's margin limits (" + limits + ")",
                 fmt::format("tvc-tune margins --airframe {} --gains {} (what misses); then {}",
                             in.world.airframe_path, in.gains_path, TuneCommand(in)));
  c.details = MarginLines(report);
  return c;
}

// The start the robustness rows are judged against: --against, else the one a tuning run of this
// airframe starts from (the hand-chosen reference header when it was made for this airframe,
// else gains from the airframe's own figures, tune/first_gains.hpp).
struct Start {
  fw::Config config;
  std::string name;
};

Start RobustnessStart(const PreflightInputs& in) {
  std::string path;
  const GainsHeader ref =
      LoadGainsHeader(in.against ? in.against : ReferenceGainsHeaderPath(), &path);
  if (in.against || HeaderMismatchWarnings(ref, path, in.world).empty())
    return {ConfigFromHeader(ref), path};
  // As cli/cmd_tune.cpp starts: the airframe's figures with the reference header's gains, then
  // the first gains for them.
  const TuningBounds& bounds =
      in.world.scenario.tuning ? *in.world.scenario.tuning : in.world.airframe.tuning;
  const fw::Config base = ConfigForAirframe(in.world.airframe, GainsFromHeader(ref));
  const FirstGainsReport first =
      FirstGains(in.world.airframe, in.world.scenario, base, GainsFromHeader(ref), bounds);
  return {WithGains(base, first.gains, "first gains"), "gains " + first.summary};
}

struct JudgedRow {
  std::string group, label;
  bool roll = false;
  double difference_percent = 0.0;
  int failures = 0, start_failures = 0;
  bool worse = false;
};

void JudgeRows(const std::vector<JudgedRow>& rows, bool scenario_rolls, const std::string& start,
               const std::string& source, const std::string& rerun, PreflightCheck& c) {
  std::vector<std::string> failing, warning;
  const JudgedRow* worst = nullptr;
  for (const JudgedRow& r : rows) {
    if (worst == nullptr || r.difference_percent > worst->difference_percent) worst = &r;
    if (!r.worse) continue;
    const std::string line =
        fmt::format("{} {}: {:+.1f} % tilt RMS against the start, {} failures against {}", r.group,
                    r.label, r.difference_percent, r.failures, r.start_failures);
    (r.roll && !scenario_rolls ? warning : failing).push_back(line);
  }
  c.details.push_back("start: " + start + "; " + source);
  if (worst != nullptr)
    c.details.push_back(fmt::format("worst row: {} {} {:+.1f} %", worst->group, worst->label,
                                    worst->difference_percent));
  for (const std::string& f : failing) c.details.push_back("worse: " + f);
  for (const std::string& w : warning)
    c.details.push_back("worse (roll, which the scenario does not draw): " + w);
  const std::string counts = fmt::format(
      "{} rows; none worse than the start by more than {:g} % tilt RMS or by a failed "
      "flight",
      rows.size(), kRobustnessTolerancePercent);
  if (!failing.empty()) {
    c.status = CheckStatus::kFail;
    c.summary = fmt::format(
        "{} of {} rows worse than the start by more than {:g} % tilt RMS or by "
        "a failed flight",
        failing.size(), rows.size(), kRobustnessTolerancePercent);
    c.fix = rerun +
            " (the table); tune on a scenario that draws what those rows change, or keep the start";
  } else if (!warning.empty()) {
    c.status = CheckStatus::kWarn;
    c.summary = fmt::format(
        "{} roll rows worse than the start beyond {:g} %: the scenario draws no roll, so the "
        "tuning flew none (a rocket that spins: gimbal.roll_lead_s and the scenario's [roll], "
        "docs/DESIGN.md \"Roll\")",
        warning.size(), kRobustnessTolerancePercent);
  } else {
    c.summary = counts;
  }
}

PreflightCheck CheckRobustness(const PreflightInputs& in, const GainsHeader& h,
                               const fw::Config& config) {
  PreflightCheck c;
  c.name = "robustness";
  const bool rolls = ScenarioDrawsRoll(in.world.scenario);
  const std::string rerun =
      fmt::format("tvc-tune robustness --airframe {} --scenario {} --gains {}",
                  in.world.airframe_path, in.world.scenario_path, in.gains_path);
  std::vector<JudgedRow> rows;
  if (in.robustness_report) {
    const std::string& path = *in.robustness_report;
    Json r;
    try {
      r = Json::parse(ReadFile(path, kMaxConfigBytes, "a robustness report"));
    } catch (const Json::parse_error& e) {
      throw std::runtime_error(path + ": not JSON: " + e.what());
    }
    const auto need = [&](const Json& j, const char* key, const std::string& where) -> const Json& {
      if (!j.is_object() || !j.contains(key))
        throw std::runtime_error(path + ": " + where + "missing \"" + key + "\"");
      return j.at(key);
    };
    if (!r.is_object() || !r.contains("command") || r["command"] != "robustness")
      throw std::runtime_error(path + ": not a report of tvc-tune robustness");
    const Json& jrows = need(r, "rows", "");
    if (!jrows.is_array() || jrows.empty())
      throw std::runtime_error(path + ": \"rows\" is not a list of rows");
    const auto hash = [&](const char* key) {
      return r.contains(key) && r[key].is_string() ? r[key].get<std::string>() : std::string();
    };
    const std::string report_rerun = rerun + " --flights 200 --report " + path;
    if (hash("gains_header_hash").empty())
      return Fail("robustness", path + " names no header hash (made before the sweep recorded it)",
                  report_rerun);
    std::vector<std::string> other;
    if (hash("gains_header_hash") != h.file_hash)
      other.push_back(fmt::format("header hash {} in the report, {} checked",
                                  hash("gains_header_hash"), h.file_hash));
    if (hash("airframe_hash") != in.world.airframe.content_hash)
      other.push_back(fmt::format("airframe hash {} in the report, {} given", hash("airframe_hash"),
                                  in.world.airframe.content_hash));
    if (hash("scenario_hash") != in.world.scenario.content_hash)
      other.push_back(fmt::format("scenario hash {} in the report, {} given", hash("scenario_hash"),
                                  in.world.scenario.content_hash));
    if (!other.empty()) {
      PreflightCheck f =
          Fail("robustness", path + " is the sweep of another header or world", report_rerun);
      f.details = other;
      return f;
    }
    for (std::size_t i = 0; i < jrows.size(); ++i) {
      const std::string where = fmt::format("rows[{}]: ", i);
      const Json& j = jrows[i];
      JudgedRow row;
      try {
        row.group = need(j, "group", where).get<std::string>();
        row.label = need(j, "change", where).get<std::string>();
        row.roll = j.contains("roll")
                       ? j["roll"].get<bool>()
                       : row.group.rfind("roll", 0) == 0 || row.group == "fin misalignment";
        row.difference_percent = need(j, "difference_percent", where).get<double>();
        row.failures = need(need(j, "gains", where), "failures", where + "gains: ").get<int>();
        row.start_failures =
            need(need(j, "against", where), "failures", where + "against: ").get<int>();
      } catch (const Json::exception& e) {
        throw std::runtime_error(path + ": " + where + e.what());
      }
      if (!std::isfinite(row.difference_percent))
        throw std::runtime_error(path + ": " + where + "difference_percent is not finite");
      row.worse =
          row.difference_percent > kRobustnessTolerancePercent || row.failures > row.start_failures;
      rows.push_back(row);
    }
    const std::string against = r.contains("against_header") && r["against_header"].is_string()
                                    ? r["against_header"].get<std::string>()
                                    : std::string("unknown");
    JudgeRows(rows, rolls, against,
              fmt::format("read from {} ({} flights per row, seed {})", path, r.value("flights", 0),
                          r.value("seed", 0)),
              report_rerun, c);
    return c;
  }
  const Start start = RobustnessStart(in);
  const FlightSet set = MakeFlightSet(in.world.scenario, in.seed, 0, in.flights);
  for (const RobustnessRow& r :
       FlyRobustness(in.world.airframe, config, start.config, set, in.sil, in.threads)) {
    JudgedRow row;
    row.group = r.group;
    row.label = r.label;
    row.roll = r.roll;
    row.difference_percent = r.difference_percent();
    row.failures = r.a.failures;
    row.start_failures = r.b.failures;
    row.worse = r.worse();
    rows.push_back(row);
  }
  JudgeRows(rows, rolls, start.name,
            fmt::format("flown here, {} flights per row, seed {}", in.flights, in.seed),
            fmt::format("{} --flights 200", rerun), c);
  return c;
}

// The strongest steady wind the scenario draws, at its reference height.
double WorstWind(const Scenario& s) {
  if (s.nominal) return 0.0;
  const Spread& w = s.wind.speed_mps;
  switch (w.kind) {
    case Spread::Kind::kUniform:
      return std::max(std::abs(w.lo), std::abs(w.hi));
    case Spread::Kind::kNormal:
      return 3.0 * std::abs(w.sigma);
    default:
      return 0.0;
  }
}

// The control-authority sum of docs/EXAMPLES.md at each key condition: the gimbal's largest
// moment, T l sin(max angle), against the aerodynamic moment of the wind's angle of attack,
// N_alpha d sin(atan(w / V)), w the scenario's strongest steady wind at that height. Where the
// airframe is statically unstable (K_a < 0) a factor under 1 loses the rocket: the angle of
// attack grows at the airframe's own rate. Where it is stable the fins turn it into the wind
// (the path follows), whatever the gimbal does: the factor is printed, not judged.
PreflightCheck CheckAuthority(const PreflightInputs& in, const MarginReport& report) {
  const Airframe& a = in.world.airframe;
  const Scenario& s = in.world.scenario;
  WindDraw draw;
  draw.speed_mps = WorstWind(s);
  draw.reference_height_m = s.wind.reference_height_m;
  draw.shear_exponent = s.wind.shear_exponent;
  const WindField wind(draw, Rng(0, 0));
  double least = std::numeric_limits<double>::infinity();
  std::string least_at;
  int unstable = 0;
  std::vector<std::string> details;
  for (const FlightCondition& c : report.conditions) {
    const ControlAuthority auth = AuthorityAt(c, a.gimbal.max_angle_deg);
    const double w = wind.SteadySpeed(c.altitude_m);
    const double alpha = std::atan2(w, c.speed_mps);
    const double moment = auth.control_nm_per_rad * std::sin(a.gimbal.max_angle_deg * kDegToRad);
    const double demand = auth.aero_nm_per_rad * std::sin(alpha);
    const double factor = demand > 0.0 ? moment / demand : std::numeric_limits<double>::infinity();
    const bool destabilising = c.aero_stiffness_per_s2 < 0.0;
    details.push_back(fmt::format(
        "{}: V {:.1f} m/s at {:.0f} m, wind {:.1f} m/s: angle of attack {:.1f} deg; T l = {:.3g} "
        "N m/rad against N_alpha d = {:.3g} N m/rad ({}); full gimbal ({:g} deg) holds {:.1f} "
        "deg: {}",
        c.name, c.speed_mps, c.altitude_m, w, alpha * kRadToDeg, auth.control_nm_per_rad,
        auth.aero_nm_per_rad, destabilising ? "destabilising" : "restoring", a.gimbal.max_angle_deg,
        auth.held_rad * kRadToDeg,
        std::isfinite(factor) ? fmt::format("{:.2f} times the wind's", factor)
                              : std::string("no wind moment")));
    if (!destabilising) continue;
    ++unstable;
    if (factor < least) {
      least = factor;
      least_at = c.name;
    }
  }
  const std::string wind_text = fmt::format(
      "the angle of attack of the scenario's strongest steady wind ({:g} m/s at "
      "{:g} m, shear {:g})",
      draw.speed_mps, draw.reference_height_m, draw.shear_exponent);
  PreflightCheck c;
  if (unstable == 0) {
    c = Pass("authority",
             "statically stable at rail exit, max q and burnout: a wind turns the rocket into it, "
             "not out of control (the gimbal against " +
                 wind_text + " below)");
  } else if (least >= 1.0) {
    c = Pass("authority",
             std::isfinite(least)
                 ? fmt::format("full gimbal holds {} where the airframe is unstable: {:.2f} "
                               "times it at {}, the least",
                               wind_text, least, least_at)
                 : "no steady wind in the scenario");
  } else {
    c = Fail("authority",
             fmt::format("full gimbal cannot hold {} at {}, where the airframe is unstable: "
                         "{:.2f} of it",
                         wind_text, least_at, least),
             "more gimbal angle (gimbal.max_angle_deg), a longer moment arm (gimbal.pivot_m) or "
             "fins on the airframe (docs/EXAMPLES.md, \"The control-authority sum\"), or fly on "
             "a scenario of lighter wind (--scenario)");
  }
  c.details = std::move(details);
  return c;
}

PreflightCheck CheckImage(const PreflightInputs& in, const std::string& header_hash) {
  if (!in.image) {
    PreflightCheck c;
    c.name = "image";
    c.status = CheckStatus::kWarn;
    c.summary = "no image given (--image): which header the board gets is not checked";
    return c;
  }
  const std::string rebuild =
      fmt::format("TVC_GAINS_DIR={} scripts/teensy_build.sh (or scripts/flash.sh --gains {})",
                  std::filesystem::path(in.gains_path).parent_path().string().empty()
                      ? std::string(".")
                      : std::filesystem::path(in.gains_path).parent_path().string(),
                  in.gains_path);
  HexImage image;
  try {
    image = ReadIntelHex(*in.image);
  } catch (const std::runtime_error& e) {
    return Fail("image", e.what(), rebuild);
  }
  const std::vector<std::string> tags = FindGainsHashTags(image);
  if (tags.empty())
    return Fail("image",
                fmt::format("{} ({} bytes) carries no header hash: built before the build embedded "
                            "it, or not a tvc flight image",
                            *in.image, image.size()),
                rebuild);
  if (tags.size() > 1) {
    std::string all;
    for (const std::string& t : tags) all += (all.empty() ? "" : ", ") + t;
    return Fail("image", fmt::format("{} carries several header hashes ({})", *in.image, all),
                rebuild);
  }
  if (tags.front() != header_hash)
    return Fail("image",
                fmt::format("{} was built from another header (hash {}), not {} (hash {})",
                            *in.image, tags.front(), in.gains_path, header_hash),
                rebuild);
  return Pass("image",
              fmt::format("{} was built from this header (hash {})", *in.image, header_hash));
}

}  // namespace

const char* CheckStatusName(CheckStatus s) {
  switch (s) {
    case CheckStatus::kPass:
      return "PASS";
    case CheckStatus::kWarn:
      return "WARN";
    default:
      return "FAIL";
  }
}

bool PreflightResult::go() const {
  return std::none_of(checks.begin(), checks.end(),
                      [](const PreflightCheck& c) { return c.status == CheckStatus::kFail; });
}

PreflightResult Preflight(const PreflightInputs& in) {
  const auto t0 = std::chrono::steady_clock::now();
  PreflightResult result;
  const std::string text = ReadFile(in.gains_path, kMaxConfigBytes, "a gains header");
  result.header_hash = GainsHeaderHash(text);
  if (in.image && !std::filesystem::exists(*in.image))
    throw std::runtime_error(*in.image + ": no such image");
  std::optional<GainsHeader> header;
  std::optional<fw::Config> config;
  try {
    header = ParseGainsHeader(text, in.gains_path);
    config = ConfigFromHeader(*header);
  } catch (const std::runtime_error& e) {
    result.checks.push_back(Fail("header", e.what(), TuneCommand(in)));
  }
  if (config) {
    const Gains g = GainsFromConfig(*config);
    result.checks.push_back(
        Pass("header", fmt::format("reads, every figure in range: Kp {:.4g}, Ki {:.4g}, Kd {:.4g}, "
                                   "cutoff {:.4g} Hz",
                                   g.kp_per_s2, g.ki_per_s3, g.kd_per_s, g.cutoff_hz)));
    result.checks.push_back(CheckProvenance(in, *header));
    result.checks.push_back(CheckVerdict(in, *header));
    const MarginReport margins =
        MarginsAtKeyConditions(in.world.airframe, in.world.scenario, *config, in.step_s);
    result.checks.push_back(CheckMargins(in, margins));
    result.checks.push_back(CheckRobustness(in, *header, *config));
    result.checks.push_back(CheckAuthority(in, margins));
  }
  result.checks.push_back(CheckImage(in, result.header_hash));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

Json PreflightReportJson(const PreflightInputs& in, const PreflightResult& r) {
  Json j = Json::object();
  j["command"] = "preflight";
  j["gains_header"] = in.gains_path;
  j["header_hash"] = r.header_hash;
  j["airframe"] = in.world.airframe_path;
  j["scenario"] = in.world.scenario_path;
  j["image"] = in.image ? Json(*in.image) : Json(nullptr);
  j["robustness_report"] = in.robustness_report ? Json(*in.robustness_report) : Json(nullptr);
  j["go"] = r.go();
  j["verdict"] = r.go() ? "GO" : "NO-GO";
  Json checks = Json::array();
  for (const PreflightCheck& c : r.checks) {
    Json k = Json::object();
    k["name"] = c.name;
    k["status"] = CheckStatusName(c.status);
    k["summary"] = c.summary;
    k["details"] = c.details;
    k["fix"] = c.fix.empty() ? Json(nullptr) : Json(c.fix);
    checks.push_back(std::move(k));
  }
  j["checks"] = std::move(checks);
  j["seconds"] = r.seconds;
  return j;
}

}  // namespace tvc::tuner
