// Tests of `tvc-tune identify` (tvc/tuner/identify/identify.hpp) on SIL flights whose hardware is
// known (`HardwareJson` of the flight's draw): the plant the model describes recovered within its
// sigmas, and the real-log troubles (a log cut mid-flight, lost rows, a clipped gyro, no control
// activity, an old log without the control columns) handled as the fit handles them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/flight_log.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/identify/identify.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {
namespace {

const std::string kAirframe = std::string(TVC_DATA_DIR) + "/airframes/default.toml";
const std::string kScenario = std::string(TVC_DATA_DIR) + "/scenarios/default.toml";

struct Flown {
  std::string log;
  Json hardware;
  Disturbances draw;
};

// One SIL flight to apogee of the default airframe under the default scenario, with `tweak`
// applied to the scenario (the plant the model describes: no play, no wind, no vibration).
template <class Tweak>
Flown Fly(uint64_t seed, Tweak tweak, bool control = true) {
  const Airframe airframe = LoadAirframe(kAirframe);
  Scenario scenario = LoadScenario(kScenario);
  tweak(scenario);
  fw::Config config = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  config.control_enabled = control;
  SilOptions options;
  options.stop = StopAt::kApogee;
  options.record_log = true;
  Flown f;
  f.draw = SampleDisturbances(scenario, seed, 0);
  f.hardware = HardwareJson(airframe, f.draw);
  f.log = FlySil(airframe, config, f.draw, options).log;
  return f;
}

// The plant the model describes: the servo without play, calm air, no vibration, the thrust
// line on the motor's axis (the servo's lag and rate, the IMU's latency, the gimbal's zero, the
// linkage still drawn).
void ModelledPlant(Scenario& s) {
  s.gimbal.deadband_deg = Spread::Fixed(-0.1);  // the airframe's 0.1 deg taken off
  s.gimbal.backlash_deg = Spread{};
  s.wind.speed_mps = Spread{};
  s.wind.turbulence = false;
  s.vibration.scale = Spread{};
  s.thrust.misalignment_deg = Spread{};
  s.thrust.offset_m = Spread{};
  s.rail.tilt_deg = Spread{};
}

// The log text with every row of the controlled ascent passed through `edit` (cells by column).
template <class Edit>
std::string EditAscentRows(const std::string& text, Edit edit) {
  std::istringstream in(text);
  std::string line, out;
  std::vector<std::string> names;
  int state_col = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || names.empty()) {
      if (!line.empty() && line[0] != '#' && names.empty()) {
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) names.push_back(cell);
        for (std::size_t i = 0; i < names.size(); ++i)
          if (names[i] == "state") state_col = static_cast<int>(i);
      }
      out += line + "\n";
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells[static_cast<std::size_t>(state_col)] == "ASCENT" && !edit(names, cells)) continue;
    std::string row;
    for (std::size_t i = 0; i < cells.size(); ++i) row += (i ? "," : "") + cells[i];
    out += row + "\n";
  }
  return out;
}

int Column(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

double Hw(const Flown& f, const char* key) { return f.hardware.at(key).get<double>(); }

// |value - truth| within k sigma.
void ExpectWithin(const IdentifyResult& r, const char* name, double truth, double k) {
  const IdentifiedParameter& p = r.Get(name);
  EXPECT_LT(std::abs(p.value - truth), k * p.sigma)
      << name << ": " << p.value << " +- " << p.sigma << ", truth " << truth;
}

class IdentifyTest : public ::testing::Test {
 protected:
  // The flight is cheap (0.05 s); its identification (1-2 s) is made by the one test that
  // needs it, so that ctest's one process per test pays it once.
  static void SetUpTestSuite() { flown_ = new Flown(Fly(11, ModelledPlant)); }
  static void TearDownTestSuite() { delete flown_; }
  static Flown* flown_;
};
Flown* IdentifyTest::flown_ = nullptr;

int AscentRows(const LoggedFlight& log) {
  return static_cast<int>(std::count(log.state.begin(), log.state.end(), "ASCENT"));
}

// One identification for three checks: the plant, the report, the written scenario.
TEST_F(IdentifyTest, RecoversTheModelledPlantReportsItAndWritesItsScenario) {
  const IdentifyResult r =
      IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(flown_->log, "sil"));
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.covariance_ok);
  EXPECT_NEAR(r.control_rate_hz, 100.0, 1.0);
  // A normal posterior puts the truth within 3 sigma with odds 370 to 1.
  ExpectWithin(r, "servo_time_constant_s", Hw(*flown_, "servo_time_constant_s"), 3.0);
  ExpectWithin(r, "imu_latency_s", Hw(*flown_, "imu_latency_s"), 3.0);
  ExpectWithin(r, "gimbal_zero_x_deg", Hw(*flown_, "gimbal_zero_x_deg"), 3.0);
  ExpectWithin(r, "gimbal_zero_y_deg", Hw(*flown_, "gimbal_zero_y_deg"), 3.0);
  // The effectiveness: the mean of the two linkage gains, the thrust and inertia as drawn
  // (3 % and 5 % one sigma) against the estimator's and the file's: within 15 %.
  const double linkage = 0.5 * (Hw(*flown_, "linkage_gain_x") + Hw(*flown_, "linkage_gain_y"));
  EXPECT_NEAR(r.Get("control_effectiveness_scale").value, linkage, 0.15);
  // The delay splits into the loop's known part (half a tick, half a servo frame) and the rest.
  EXPECT_NEAR(r.Get("loop_delay_s").value, 0.01, 1e-9);
  EXPECT_NEAR(r.Get("delay_total_s").value - r.Get("imu_latency_s").value, 0.01, 1e-9);
  // Residuals at the gyro's noise within a factor 2 (what the model leaves: quantisation, the
  // servo's resolution and frame, the latency's jitter).
  for (const IdentifyAxis& a : r.axes) EXPECT_LT(a.rms, 2.0 * a.noise_sigma) << a.name;

  // The report lists the parameters as the fit's does.
  const Json j = IdentifyReportJson(r, "f.csv", "a.toml");
  EXPECT_EQ(j.at("command"), "identify");
  std::vector<std::string> names;
  for (const Json& p : j.at("parameters")) {
    names.push_back(p.at("name").get<std::string>());
    EXPECT_TRUE(p.contains("value") && p.contains("sigma") && p.contains("identifiable"));
  }
  for (const char* want : {"servo_time_constant_s", "imu_latency_s", "gimbal_zero_x_deg",
                           "gimbal_zero_y_deg", "control_effectiveness_scale"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  }

  // The written scenario draws the identified hardware.
  const Airframe airframe = LoadAirframe(kAirframe);
  const Scenario base = LoadScenario(kScenario);
  const std::string text = IdentifiedScenarioToml(r, airframe, base, ReadFile(kScenario), "f.csv");
  const std::string path = ::testing::TempDir() + "/identified_scenario.toml";
  {
    std::ofstream out(path);
    out << text;
  }
  const Scenario s = LoadScenario(path);
  // A uniform draw whose mean is the identified value and whose width is sqrt(12) sigma.
  const Spread& tc = s.gimbal.time_constant;
  const IdentifiedParameter& tau = r.Get("servo_time_constant_s");
  EXPECT_EQ(tc.kind, Spread::Kind::kUniform);
  if (tc.lo > -0.9) {  // not at the scenario's floor (a relative change of -90 %)
    EXPECT_NEAR(airframe.gimbal.time_constant_s * (1.0 + 0.5 * (tc.lo + tc.hi)), tau.value, 1e-6);
    EXPECT_NEAR(airframe.gimbal.time_constant_s * (tc.hi - tc.lo), std::sqrt(12.0) * tau.sigma,
                1e-6);
  }
  const IdentifiedParameter& lat = r.Get("imu_latency_s");
  if (s.imu.latency_s.lo > 0.0) {
    EXPECT_NEAR(0.5 * (s.imu.latency_s.lo + s.imu.latency_s.hi) + 0.5 * s.imu.latency_jitter_s,
                lat.value, 1e-6);
  }
  const IdentifiedParameter& zx = r.Get("gimbal_zero_x_deg");
  EXPECT_LE(s.gimbal.zero_offset_deg.lo, zx.value);
  EXPECT_GE(s.gimbal.zero_offset_deg.hi, zx.value);
  // Everything else as the base scenario had it.
  EXPECT_EQ(s.wind.turbulence, base.wind.turbulence);
  EXPECT_EQ(s.gimbal.backlash_deg.hi, base.gimbal.backlash_deg.hi);
}

TEST_F(IdentifyTest, LogCutMidFlightIdentifiesOnWhatItHolds) {
  // The log ends 3 s into the controlled ascent (an SD card pulled, a battery lost).
  const LoggedFlight full = ParseFlightLog(flown_->log, "sil");
  const double launch = *full.launch_time_s;
  bool cut = false;
  const std::string text = EditAscentRows(
      flown_->log, [&](const std::vector<std::string>& names, std::vector<std::string>& c) {
        cut = cut || std::stod(c[static_cast<std::size_t>(Column(names, "time_s"))]) > launch + 3.0;
        return !cut;
      });
  const std::size_t last = text.rfind("ASCENT");
  const std::string truncated = text.substr(0, text.find('\n', last) + 1);
  const IdentifyResult r =
      IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(truncated, "cut"));
  EXPECT_LT(r.t_end_s, launch + 3.0 + 0.02);
  bool noted = false;
  for (const std::string& n : r.notes)
    noted = noted || n.find("ends in ASCENT") != std::string::npos;
  EXPECT_TRUE(noted);
  // Less flight, wider sigmas, the same plant: the truth within 3 of the wider sigmas.
  ExpectWithin(r, "gimbal_zero_x_deg", Hw(*flown_, "gimbal_zero_x_deg"), 3.0);
  ExpectWithin(r, "gimbal_zero_y_deg", Hw(*flown_, "gimbal_zero_y_deg"), 3.0);
  EXPECT_LT(r.axes[0].samples, AscentRows(full));
}

TEST_F(IdentifyTest, LostRowsStartNewSegments) {
  // One row in seven lost, and a burst of 20 rows (0.2 s) once.
  int row = 0;
  int dropped = 0;
  const std::string text =
      EditAscentRows(flown_->log, [&](const std::vector<std::string>&, std::vector<std::string>&) {
        ++row;
        const bool keep = row % 7 != 0 && !(row > 300 && row <= 320);
        dropped += keep ? 0 : 1;
        return keep;
      });
  const IdentifyResult r = IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(text, "lost"));
  const LoggedFlight full = ParseFlightLog(flown_->log, "sil");
  const LoggedFlight lost = ParseFlightLog(text, "lost");
  EXPECT_EQ(AscentRows(lost), AscentRows(full) - dropped);
  EXPECT_LE(r.axes[0].samples, AscentRows(lost));
  ExpectWithin(r, "servo_time_constant_s", Hw(*flown_, "servo_time_constant_s"), 3.0);
  ExpectWithin(r, "gimbal_zero_x_deg", Hw(*flown_, "gimbal_zero_x_deg"), 3.0);
  ExpectWithin(r, "gimbal_zero_y_deg", Hw(*flown_, "gimbal_zero_y_deg"), 3.0);
}

TEST_F(IdentifyTest, ClippedGyroRowsAreLeftOut) {
  // An IMU set to a small range: the rates clip at 70 % of the flight's largest.
  const LoggedFlight full = ParseFlightLog(flown_->log, "sil");
  double peak = 0.0;
  for (std::size_t i = 0; i < full.time_s.size(); ++i)
    if (full.state[i] == "ASCENT") peak = std::max(peak, std::abs((*full.gyro_radps)[i][0]));
  const double clip = std::round(0.7 * peak * 1e5) / 1e5;
  int clipped = 0;
  const std::string text = EditAscentRows(
      flown_->log, [&](const std::vector<std::string>& names, std::vector<std::string>& c) {
        std::string& g = c[static_cast<std::size_t>(Column(names, "gyro_x_radps"))];
        const double v = std::stod(g);
        if (std::abs(v) >= clip) {
          g = std::to_string(v > 0 ? clip : -clip);
          ++clipped;
        }
        return true;
      });
  ASSERT_GE(clipped, 5);
  const IdentifyResult r = IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(text, "clip"));
  EXPECT_GE(r.clipped_rows, clipped - 2);  // the rows in the rail's run-up are outside the window
  ExpectWithin(r, "gimbal_zero_x_deg", Hw(*flown_, "gimbal_zero_x_deg"), 3.0);
  ExpectWithin(r, "servo_time_constant_s", Hw(*flown_, "servo_time_constant_s"), 3.0);
}

TEST(IdentifyVibration, TheMotorsVibrationAtTheGyroLeavesThePlantWithinItsSigmas) {
  // The default scenario's vibration at the top of its range (1.5 times its figures: a 2 deg/s
  // tone and 0.5 deg/s broadband at the average thrust, before the chip's filter), aliased
  // into the 100 Hz rows and fed by the controller into the commands.
  const Flown f = Fly(11, [](Scenario& s) {
    ModelledPlant(s);
    s.vibration.scale = Spread::Fixed(1.5);
  });
  const IdentifyResult r = IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(f.log, "vib"));
  ExpectWithin(r, "servo_time_constant_s", Hw(f, "servo_time_constant_s"), 3.0);
  ExpectWithin(r, "imu_latency_s", Hw(f, "imu_latency_s"), 3.0);
  ExpectWithin(r, "gimbal_zero_x_deg", Hw(f, "gimbal_zero_x_deg"), 3.0);
  ExpectWithin(r, "gimbal_zero_y_deg", Hw(f, "gimbal_zero_y_deg"), 3.0);
}

TEST(IdentifyPlant, AMotorOffItsFilesCurveLeavesThePlantWithinItsSigmas) {
  // The motor flown moves its impulse in time against the file's curve (warp 0.3: the boost's
  // fall some 0.3 s off, 30 % on the thrust at the ends), so the flight computer's logged thrust
  // and speed are off through and after the boost, where its accelerometer clips at 4 g. The
  // identification rebuilds both from the specific force and the barometer.
  const Flown f = Fly(10, [](Scenario& s) {
    ModelledPlant(s);
    s.thrust.shape_warp = Spread::Fixed(0.3);
  });
  const IdentifyResult r = IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(f.log, "warp"));
  ExpectWithin(r, "servo_time_constant_s", Hw(f, "servo_time_constant_s"), 3.0);
  ExpectWithin(r, "imu_latency_s", Hw(f, "imu_latency_s"), 3.0);
  ExpectWithin(r, "gimbal_zero_x_deg", Hw(f, "gimbal_zero_x_deg"), 3.0);
  ExpectWithin(r, "gimbal_zero_y_deg", Hw(f, "gimbal_zero_y_deg"), 3.0);
  bool noted = false;
  for (const std::string& n : r.notes) noted = noted || n.find("clip limit") != std::string::npos;
  EXPECT_TRUE(noted) << "the boost's clipped accelerometer rows are named";
}

TEST(IdentifyPlant, TheServosDeadbandAndTheLinkagesBacklashEachAndInAll) {
  // 0.4 deg of deadband before the servo's lag, 0.2 deg of backlash after it.
  const Flown f = Fly(5, [](Scenario& s) {
    ModelledPlant(s);
    s.gimbal.deadband_deg = Spread::Fixed(0.3);  // on the airframe's 0.1 deg
    s.gimbal.backlash_deg = Spread::Fixed(0.2);
  });
  const IdentifyResult r = IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(f.log, "play"));
  ExpectWithin(r, "servo_deadband_deg", Hw(f, "servo_deadband_deg"), 3.0);
  ExpectWithin(r, "linkage_backlash_deg", Hw(f, "servo_backlash_deg"), 3.0);
  ExpectWithin(r, "servo_play_deg", Hw(f, "servo_deadband_deg") + Hw(f, "servo_backlash_deg"), 3.0);
  EXPECT_NEAR(r.Get("servo_play_deg").value,
              r.Get("servo_deadband_deg").value + r.Get("linkage_backlash_deg").value, 1e-12);
  ExpectWithin(r, "servo_time_constant_s", Hw(f, "servo_time_constant_s"), 3.0);
  ExpectWithin(r, "imu_latency_s", Hw(f, "imu_latency_s"), 3.0);
}

TEST(IdentifyErrors, NoControlActivityIsAnErrorNamingTheLog) {
  const Flown f = Fly(3, ModelledPlant, false);
  try {
    IdentifyFlight(LoadAirframe(kAirframe), ParseFlightLog(f.log, "passive.csv"));
    FAIL() << "identified a flight without control";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("passive.csv: ", 0), 0u) << what;
    EXPECT_NE(what.find("no control activity"), std::string::npos) << what;
  }
}

TEST(IdentifyErrors, LogWithoutTheControlColumnsIsAnError) {
  // An older or foreign log: the fit's columns only.
  const std::string text =
      "# tvc-flight-log 1\n"
      "time_s,state,baro_altitude_m,accel_z_mps2\n";
  std::string rows;
  for (int i = 0; i < 20; ++i) rows += std::to_string(0.01 * i) + ",INITIAL,0.0,9.8\n";
  const LoggedFlight log = ParseFlightLog(text + rows, "old.csv");
  try {
    IdentifyFlight(LoadAirframe(kAirframe), log);
    FAIL() << "identified a log without commands";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("old.csv: ", 0), 0u) << what;
    EXPECT_NE(what.find("gimbal_x_rad"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tvc::tuner
