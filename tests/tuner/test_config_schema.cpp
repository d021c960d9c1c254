// The key schema of the airframe and scenario files (config_schema.hpp): what a file that omits a
// key gets, the range checks it drives, the shipped default files against the structs the core
// tests fly, and the key lists it gives --set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>

#include "io_test_util.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/config_schema.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;

const std::string kDefaultAirframe = TVC_DATA_DIR "/airframes/default.toml";
const std::string kDefaultScenario = TVC_DATA_DIR "/scenarios/default.toml";

bool SameSpread(const Spread& a, const Spread& b) {
  return a.kind == b.kind && a.lo == b.lo && a.hi == b.hi && a.sigma == b.sigma;
}

// Every member a row reads, equal in `a` and `b` (exactly: both come from the same decimal text).
template <class O>
void ExpectSameMembers(const std::vector<KeyRow<O>>& rows, O a, O b, const std::string& what) {
  for (const auto& row : rows) {
    if (row.number) {
      EXPECT_EQ(row.number(a), row.number(b)) << what << ": " << row.key;
    }
    if (row.optional_number) {
      EXPECT_EQ(row.optional_number(a), row.optional_number(b)) << what << ": " << row.key;
    }
    if (row.flag) {
      EXPECT_EQ(row.flag(a), row.flag(b)) << what << ": " << row.key;
    }
    if (row.spread) {
      EXPECT_TRUE(SameSpread(row.spread(a), row.spread(b))) << what << ": " << row.key;
    }
    if (row.bounds) {
      EXPECT_EQ(row.bounds(a), row.bounds(b)) << what << ": " << row.key;
    }
  }
}

TEST(ConfigSchema, AScenarioFileThatOmitsEveryKeyGetsTheDefaultColumn) {
  const auto dir = std::filesystem::temp_directory_path() / "tvc_schema_test";
  std::filesystem::create_directories(dir);
  const auto p = dir / "empty.toml";
  std::ofstream(p) << "# nothing\n";
  const Scenario s = LoadScenario(p);
  ExpectSameMembers(ScenarioKeySchema().top, s, Scenario{}, "empty scenario");
  ExpectSameMembers(ScenarioKeySchema().faults, s.faults, FaultScenario{}, "empty scenario");
  // The calm default: nothing drawn, no sensor imperfection, no turbulence.
  EXPECT_FALSE(s.wind.turbulence);
  EXPECT_EQ(s.wind.speed_mps.kind, Spread::Kind::kNone);
  EXPECT_FALSE(s.sensors.imu_noise);
  EXPECT_FALSE(s.sensors.baro_noise);
  EXPECT_EQ(s.imu.latency_jitter_s, 0.0);
  EXPECT_FALSE(s.tuning.has_value());
  EXPECT_EQ(s.name, "empty");
  std::filesystem::remove_all(dir);
}

TEST(ConfigSchema, DefaultAirframeFileIsTheStructsDefaultAirframe) {
  // Airframe{} holds the default rocket's figures for programs that build one without a file;
  // every key the schema reads into a member must agree with data/airframes/default.toml.
  const Airframe file = LoadAirframe(kDefaultAirframe);
  const Airframe structs;
  const AirframeSchema& s = AirframeKeySchema();
  ExpectSameMembers(s.top, file, structs, "default.toml");
  ExpectSameMembers(s.tuning, file.tuning, structs.tuning, "default.toml");
  ASSERT_EQ(file.fin_sets.size(), 1u);
  ExpectSameMembers(s.fins, file.fin_sets[0], structs.fin_sets[0], "default.toml");
  const FinParams& f = file.fin_sets[0];
  const FinParams& g = structs.fin_sets[0];
  EXPECT_EQ(f.count, g.count);
  EXPECT_EQ(f.root_chord_m, g.root_chord_m);
  EXPECT_EQ(f.tip_chord_m, g.tip_chord_m);
  EXPECT_EQ(f.span_m, g.span_m);
  EXPECT_EQ(f.sweep_m, g.sweep_m);
  EXPECT_EQ(f.position_m, g.position_m);
  EXPECT_EQ(file.aero.cd, structs.aero.cd);
  EXPECT_EQ(file.motor.position_m, structs.motor.position_m);
  EXPECT_EQ(file.motor.cg_from_nozzle_m, structs.motor.cg_from_nozzle_m);
  EXPECT_EQ(file.motor.casing_radius_m, structs.motor.casing_radius_m);
  EXPECT_EQ(file.gimbal.pivot_m, structs.gimbal.pivot_m);
  EXPECT_EQ(file.nose.shape, structs.nose.shape);
}

// A value just outside a row's limits, or NaN when the row has none.
double Outside(const Limits& l) {
  if (!std::isnan(l.lo)) return l.lo_open ? l.lo : l.lo - 1.0;
  if (!std::isnan(l.hi)) return l.hi_open ? l.hi : l.hi + 1.0;
  return std::nan("");
}

template <class O>
void ExpectEveryLimitRefused(const std::vector<KeyRow<O>>& rows, const std::string& path,
                             bool scenario) {
  int checked = 0;
  for (const auto& row : rows) {
    if (!(row.number || row.optional_number) || !row.limits.Bounded()) continue;
    const double v = Outside(row.limits);
    const std::string set = row.key + "=" + FormatDouble(v);
    const std::string e = ErrorOf([&] {
      if (scenario) {
        LoadScenario(path, {set});
      } else {
        LoadAirframe(path, {set});
      }
    });
    EXPECT_NE(e.find(path + ": "), std::string::npos) << set << ": " << e;
    EXPECT_NE(e.find(row.key + ": must"), std::string::npos) << set << ": " << e;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(ConfigSchema, EveryNumberOutsideItsLimitsIsRefusedNamingFileAndKey) {
  ExpectEveryLimitRefused(AirframeKeySchema().top, kDefaultAirframe, false);
  ExpectEveryLimitRefused(ScenarioKeySchema().top, kDefaultScenario, true);
  ExpectEveryLimitRefused(ScenarioKeySchema().faults, kDefaultScenario, true);
}

TEST(ConfigSchema, RowsAreUniqueDocumentedAndSayWhatAnOmittedHandReadKeyGets) {
  std::set<std::string> seen;
  const auto check = [&](const auto& rows) {
    for (const auto& row : rows) {
      EXPECT_TRUE(seen.insert(row.key).second) << "twice: " << row.key;
      EXPECT_FALSE(row.doc.empty()) << row.key;
      EXPECT_NE(row.key.find('.') == std::string::npos, row.key != "name" && row.key != "nominal")
          << row.key;
      if (!row.Generic()) {
        EXPECT_FALSE(row.fallback.empty())
            << row.key << " is read by hand: say what it defaults to";
      }
    }
  };
  const AirframeSchema& a = AirframeKeySchema();
  check(a.top);
  check(a.transitions);
  check(a.fins);
  check(a.rail_buttons);
  check(a.launch_lugs);
  check(a.tuning);
  seen.clear();
  const ScenarioSchema& s = ScenarioKeySchema();
  check(s.top);
  check(s.faults);
  check(s.tuning);
}

TEST(ConfigSchema, SetAcceptsEveryRowAndTheSigmaOfEverySpread) {
  const auto& keys = ScenarioKeys();
  for (const auto& row : ScenarioKeySchema().top) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), row.key), keys.end()) << row.key;
    if (row.type == KeyType::kSpread) {
      EXPECT_NE(std::find(keys.begin(), keys.end(), row.key + "_sigma"), keys.end()) << row.key;
    }
  }
  // A spread that forbids its normal form says why.
  const std::string e =
      ErrorOf([] { LoadScenario(kDefaultScenario, {"vibration.frequency_hz_sigma=3"}); });
  EXPECT_NE(e.find("vibration.frequency_hz_sigma: a frequency is not a zero-mean offset"),
            std::string::npos)
      << e;
}

TEST(ConfigSchema, AMistypedKeyIsRefusedWithTheNearestKnownOne) {
  std::string e = ErrorOf([] { LoadAirframe(kDefaultAirframe, {"gimbal.max_angel_deg=5"}); });
  EXPECT_NE(e.find("unknown key gimbal.max_angel_deg (did you mean gimbal.max_angle_deg?)"),
            std::string::npos)
      << e;
  e = ErrorOf([] { LoadScenario(kDefaultScenario, {"wind.speed_mps_sigm=1"}); });
  EXPECT_NE(e.find("(did you mean wind.speed_mps_sigma?)"), std::string::npos) << e;
  // Nothing near: no suggestion.
  e = ErrorOf([] { LoadAirframe(kDefaultAirframe, {"gimbal.colour=1"}); });
  EXPECT_NE(e.find("unknown key gimbal.colour"), std::string::npos) << e;
  EXPECT_EQ(e.find("did you mean"), std::string::npos) << e;
}

TEST(ConfigSchema, KeysMarkdownListsEveryKeyOnce) {
  const std::string md = KeysMarkdown("airframe");
  for (const auto& key : AirframeKeys()) {
    const std::string cell = "| `" + key + "` |";
    const auto at = md.find(cell);
    EXPECT_NE(at, std::string::npos) << key;
    EXPECT_EQ(md.find(cell, at + 1), std::string::npos) << key;
  }
  EXPECT_NE(KeysMarkdown("scenario").find("| `faults.baro_spike_m` | number | 100 | m | > 0 |"),
            std::string::npos);
  EXPECT_THROW(KeysMarkdown("motor"), std::invalid_argument);
}

}  // namespace
}  // namespace tvc::tuner
