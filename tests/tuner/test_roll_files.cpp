// Roll in the files: the fin cant and per-fin misalignment keys and their checks, OpenRocket's
// <cant> through the importer, and the passive flight of OpenRocket's "Simulation extensions"
// example (main fins canted 1 deg, the canards as stored) against OpenRocket's stored roll rate.
#include <gtest/gtest.h>

#include <cmath>
#include <pugixml.hpp>
#include <sstream>

#include "io_test_util.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/formats/ork_import.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ScratchDir;

const std::filesystem::path kData = std::filesystem::path(TVC_SOURCE_DIR) / "tests" / "data";
const std::filesystem::path kDefaultAirframe =
    std::filesystem::path(TVC_SOURCE_DIR) / "data" / "airframes" / "default.toml";
const std::filesystem::path kExtensions = kData / "openrocket" / "simulation_extensions.ork";

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(RollFiles, CantAndMisalignmentKeysReachTheFins) {
  const Airframe a = LoadAirframe(
      kDefaultAirframe, {"fins.cant_deg=0.5", "fins.misalignment_deg=[0.1, -0.2, 0, 0.3]"});
  EXPECT_EQ(a.fin_sets[0].cant_deg, 0.5);
  EXPECT_EQ(a.fin_sets[0].misalignment_deg, (std::vector<double>{0.1, -0.2, 0.0, 0.3}));
  const Vehicle v = BuildVehicle(a);
  EXPECT_NEAR(v.roll.sets[0].cant_sum_rad, (4 * 0.5 + 0.2) * kDegToRad, 1e-15);
  EXPECT_EQ(LoadAirframe(kDefaultAirframe).fin_sets[0].cant_deg, 0.0);  // absent: no cant
}

TEST(RollFiles, BadCantIsRefusedNamingFileAndKey) {
  struct Case {
    const char* set;
    const char* key;
    const char* what;
  };
  const Case cases[] = {
      {"fins.cant_deg=nan", "fins.cant_deg", "must be finite"},
      {"fins.cant_deg=20", "fins.cant_deg", "must lie in [-15, 15]"},
      {"fins.cant_deg=-15.5", "fins.cant_deg", "must lie in [-15, 15]"},
      {"fins.misalignment_deg=[0, 0, 0, 0, 0]", "fins.misalignment_deg", "5 values for 4 fins"},
      {"fins.misalignment_deg=[0, nan]", "fins.misalignment_deg", "must be finite"},
      {"fins.misalignment_deg=[16]", "fins.misalignment_deg", "must lie in [-15, 15]"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf([&] { LoadAirframe(kDefaultAirframe, {c.set}); });
    EXPECT_TRUE(Contains(e, kDefaultAirframe.string())) << c.set << " -> " << e;
    EXPECT_TRUE(Contains(e, std::string(c.key) + ": ")) << c.set << " -> " << e;
    EXPECT_TRUE(Contains(e, c.what)) << c.set << " -> " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;  // one line
  }
}

// gimbal.roll_lead_s reaches the header as kRollLead_s, and the flight software's Config; at its
// default 0 the header carries no such line (headers as before, bit for bit).
TEST(RollFiles, RollLeadGoesIntoTheHeaderOnlyWhenGiven) {
  const Gains g = GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  const GainsHeader plain = MakeGainsHeader(LoadAirframe(kDefaultAirframe), g, {});
  EXPECT_FALSE(plain.HasNumber("kRollLead_s"));
  EXPECT_EQ(ConfigFromHeader(plain).roll_lead_s, 0.0f);
  const GainsHeader led =
      MakeGainsHeader(LoadAirframe(kDefaultAirframe, {"gimbal.roll_lead_s=0.05"}), g, {});
  ASSERT_TRUE(led.HasNumber("kRollLead_s"));
  EXPECT_EQ(led.Number("kRollLead_s"), 0.05);
  EXPECT_EQ(ConfigFromHeader(led).roll_lead_s, 0.05f);
  const std::string e =
      ErrorOf([&] { LoadAirframe(kDefaultAirframe, {"gimbal.roll_lead_s=0.6"}); });
  EXPECT_TRUE(Contains(e, "gimbal.roll_lead_s: must lie in [0, 0.5]")) << e;
}

// OpenRocket's stored series of one simulation: column -> values.
std::map<std::string, std::vector<double>> Stored(const std::filesystem::path& ork, int sim) {
  const std::string xml = ReadOrkXml(ork);
  pugi::xml_document doc;
  EXPECT_TRUE(doc.load_buffer(xml.data(), xml.size()));
  std::map<std::string, std::vector<double>> out;
  int k = 0;
  for (pugi::xml_node s : doc.child("openrocket").child("simulations").children("simulation")) {
    if (++k != sim) continue;
    const pugi::xml_node b = s.child("flightdata").child("databranch");
    std::vector<std::string> names;
    std::stringstream ts(b.attribute("types").value());
    for (std::string n; std::getline(ts, n, ',');) names.push_back(n);
    for (pugi::xml_node d : b.children("datapoint")) {
      std::stringstream vs(d.child_value());
      std::size_t i = 0;
      for (std::string v; std::getline(vs, v, ',') && i < names.size(); ++i)
        out[names[i]].push_back(v == "NaN" ? NAN : std::stod(v));
    }
  }
  return out;
}

TEST(RollFiles, SimulationExtensionsRollsAsOpenRocketStoredIt) {
  ScratchDir dir;
  ImportOptions o;
  o.simulation = 1;  // "No controlling"
  o.motors = kData / "motors" / "RASAero_Motors.eng";
  o.out = dir.path() / "a.toml";
  const ImportResult r = ImportOrk(kExtensions, o);
  // The cants as stored: the main fins' 1 deg and the canards' -3.98 deg, nothing left unmapped.
  EXPECT_TRUE(Contains(r.airframe_toml, "cant_deg = 1\n")) << r.airframe_toml;
  EXPECT_TRUE(Contains(r.airframe_toml, "cant_deg = -3.98195")) << r.airframe_toml;
  for (const std::string& u : r.unmapped) EXPECT_FALSE(Contains(u, "cant")) << u;
  dir.Write("a.toml", r.airframe_toml);
  if (!r.motor_file_text.empty())
    dir.Write(r.motor_file_path.filename().string(), r.motor_file_text);
  WorldArgs args;
  args.airframe = (dir.path() / "a.toml").string();
  args.scenario = dir.Write("s.toml", r.scenario_toml).string();
  const World w = LoadWorld(args);
  fw::Config config =
      ConfigForAirframe(w.airframe, GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath())));
  config.control_enabled = false;
  SilOptions options = MakeSilOptions(args, StopAt::kApogee);
  options.record_truth = true;
  const FlightRecord f =
      FlySil(w.airframe, config, SampleDisturbances(w.scenario, args.seed, 0), options);
  const auto s = Stored(kExtensions, 1);
  const std::vector<double>& t = s.at("Time");
  const std::vector<double>& p = s.at("Roll rate");
  std::size_t peak = 0, burnout = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (std::abs(p[i]) > std::abs(p[peak])) peak = i;
    if (s.at("Thrust")[i] > 0.0) burnout = i + 1;
  }
  // Ours at OpenRocket's times (both from launch: the SIL's truth starts at ignition).
  auto ours = [&](double time) {
    const TruthRow* best = &f.truth.front();
    for (const TruthRow& row : f.truth)
      if (std::abs(row.t_s - time) < std::abs(best->t_s - time)) best = &row;
    return best->w_B[2];
  };
  double our_peak = 0.0;
  for (const TruthRow& row : f.truth) our_peak = std::max(our_peak, std::abs(row.w_B[2]));
  std::printf(
      "  roll rate, rad/s: maximum %.3f here / %.3f OpenRocket (at %.2f s), at burnout "
      "(%.2f s) %.3f / %.3f\n",
      our_peak, p[peak], t[peak], t[burnout], ours(t[burnout]), p[burnout]);
  EXPECT_NEAR(our_peak, p[peak], 0.15 * p[peak]);
  EXPECT_NEAR(ours(t[burnout]), p[burnout], 0.15 * p[burnout]);
  EXPECT_NEAR(f.metrics.max_roll_rate_radps, our_peak, 1e-12);
}

// The SIL's delay margin on a rocket held at a roll rate: the least extra loop delay at which the
// nominal flight (sensor noise on, 1 ms physics step) loses its loop, the gimbal saturated 0.1 s
// of the powered ascent (as test_margins.cpp judges it), to 1 ms; -1: lost with none.
double SilDelayMargin(const Airframe& a, const fw::Config& c, double rps) {
  Scenario s =
      LoadScenario(std::filesystem::path(TVC_SOURCE_DIR) / "data" / "scenarios" / "default.toml");
  s.nominal = true;
  Disturbances d = SampleDisturbances(s, 1, 0);
  if (rps > 0.0) d.vehicle.held_roll_rate_radps = 2.0 * kPi * rps;
  auto lost = [&](double delay) {
    SilOptions o;
    o.stop = StopAt::kApogee;
    o.end_once_judged = true;
    o.step_s = 0.001;
    o.margin.extra_delay_s = delay;
    const FlightMetrics m = FlySil(a, c, d, o).metrics;
    return m.failed() || m.gimbal_saturated_time_s >= 0.1;
  };
  if (lost(0.0)) return -1.0;
  double lo = 0.0, hi = 0.08;
  if (!lost(hi)) return hi;
  while (hi - lo > 0.001) {
    const double mid = 0.5 * (lo + hi);
    (lost(mid) ? hi : lo) = mid;
  }
  return hi;
}

// A roll rate eats the loop's delay margin (the command lands turned by p times the lag); the
// roll lead gives it back. The reference gains on the default airframe, 0 to 2 rev/s.
TEST(RollFiles, RollLeadGivesTheDelayMarginBack) {
  const Airframe a = LoadAirframe(kDefaultAirframe);
  fw::Config plain = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  fw::Config led = plain;
  led.roll_lead_s = 0.05f;
  const double m0 = SilDelayMargin(a, plain, 0.0);
  const double m1 = SilDelayMargin(a, plain, 1.0);
  const double m2 = SilDelayMargin(a, plain, 2.0);
  const double l1 = SilDelayMargin(a, led, 1.0);
  const double l2 = SilDelayMargin(a, led, 2.0);
  std::printf(
      "  SIL delay margin, ms (-1000: lost without extra delay): 0 rev/s %.1f; 1 rev/s "
      "%.1f without the lead, %.1f with it; 2 rev/s %.1f, %.1f\n",
      1e3 * m0, 1e3 * m1, 1e3 * l1, 1e3 * m2, 1e3 * l2);
  ASSERT_GT(m0, 0.01);
  EXPECT_LT(m1, m0 - 0.01);  // 1 rev/s turns the command ~20 deg: more than half the margin
  EXPECT_LT(m2, m1);
  // With the lead, the margin of the rocket that does not roll, to the search's 1 ms and the
  // 1 ms of the flight's own timing either side.
  EXPECT_GE(l1, m0 - 0.002);
  EXPECT_GE(l2, m0 - 0.002);
}

}  // namespace
}  // namespace tvc::tuner
