// The airframe writer is the loader's inverse: what it writes loads back into the rocket it was
// given, on every shipped airframe and on OpenRocket designs as the importer builds them.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/airframe_writer.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/ork_import.hpp"

namespace tvc::tuner {
namespace {

using testing::ScratchDir;

// One nominal flight to landing with the committed header: every figure of the airframe that
// the physics or the flight software uses shows in it.
FlightMetrics Flown(const Airframe& a) {
  const fw::Config config = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  const Disturbances calm = SampleDisturbances(Scenario{}, 1, 0);
  return FlySil(a, config, calm, MakeSilOptions(WorldArgs{}, StopAt::kLanding)).metrics;
}

void ExpectSameFlight(const FlightMetrics& a, const FlightMetrics& b, const std::string& what) {
  // Bit for bit: the same numbers go into the same code.
  EXPECT_EQ(a.apogee_m, b.apogee_m) << what;
  EXPECT_EQ(a.t_apogee_s, b.t_apogee_s) << what;
  EXPECT_EQ(a.max_speed_mps, b.max_speed_mps) << what;
  EXPECT_EQ(a.static_margin_liftoff_cal, b.static_margin_liftoff_cal) << what;
  EXPECT_EQ(a.tilt_rms_deg, b.tilt_rms_deg) << what;
  EXPECT_EQ(a.gimbal_rate_rms_dps, b.gimbal_rate_rms_dps) << what;
  EXPECT_EQ(a.landing_speed_mps, b.landing_speed_mps) << what;
  EXPECT_EQ(a.flight_time_s, b.flight_time_s) << what;
}

TEST(AirframeWriter, EveryShippedAirframeLoadsBackAsTheSameRocket) {
  ScratchDir dir;
  int checked = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(TVC_DATA_DIR) + "/airframes")) {
    if (entry.path().extension() != ".toml") continue;
    const std::string what = entry.path().filename().string();
    Airframe a = LoadAirframe(entry.path());
    // The motor file is found beside the file that names it: name it absolutely here.
    a.motor.file = (entry.path().parent_path() / a.motor.file).string();
    const std::string text = AirframeToml(a);
    const Airframe b = LoadAirframe(dir.Write(what, text));
    EXPECT_EQ(AirframeToml(b), text) << what;  // nothing lost or added on the way
    EXPECT_EQ(b.name, a.name) << what;
    ExpectSameFlight(Flown(a), Flown(b), what);
    ++checked;
  }
  EXPECT_GE(checked, 7);
}

TEST(AirframeWriter, AnImportedDesignIsTheAirframeItsFileHolds) {
  ScratchDir dir;
  const std::string data = std::string(TVC_SOURCE_DIR) + "/tests/data/";
  for (const char* design :
       {"simple_model_rocket.ork", "clustered_motors.ork", "3d_printable_nose_cone_and_fins.ork",
        "dual_parachute_deployment.ork"}) {
    ImportOptions o;
    o.out = dir.path() / "a.toml";
    o.motors = data + "motors/ork_examples.eng";
    const ImportResult r = ImportOrk(data + "openrocket/" + design, o);
    if (!r.motor_file_text.empty())
      dir.Write(r.motor_file_path.filename().string(), r.motor_file_text);
    const Airframe loaded = LoadAirframe(dir.Write("a.toml", r.airframe_toml));
    // The loader's resolved figures are what the importer stated: the same file again, without
    // the importer's comments.
    EXPECT_EQ(AirframeToml(loaded), AirframeToml(r.airframe)) << design;
    EXPECT_EQ(loaded.mass.mass_kg, r.airframe.mass.mass_kg) << design;
    EXPECT_EQ(loaded.motor.cg_from_nozzle_m, r.airframe.motor.cg_from_nozzle_m) << design;
    EXPECT_EQ(loaded.motor.casing_radius_m, r.airframe.motor.casing_radius_m) << design;
  }
}

TEST(AirframeWriter, WritesOnlyWhatAFileStates) {
  Airframe a;
  a.motor.file = "m.eng";
  a.aero.cd_source = DragSource::kGeometry;
  a.aero.cd_mach = {{0.0, 0.5}, {1.0, 0.9}};  // the estimate's: derived, not written
  a.aero.cd_scale = 1.1;
  std::string text = AirframeToml(a);
  EXPECT_EQ(text.find("cd_mach"), std::string::npos) << text;
  EXPECT_NE(text.find("cd_scale = 1.1\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("[site]"), std::string::npos) << text;  // nothing but defaults

  a.aero.cd_source = DragSource::kCurve;  // a given curve is written inline, already scaled
  text = AirframeToml(a);
  EXPECT_NE(text.find("cd_mach = [[0, 0.5], [1, 0.9]]\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("cd_scale"), std::string::npos) << text;

  a.motor.file.clear();  // a motor given at run time brings its own figures
  text = AirframeToml(a);
  EXPECT_EQ(text.find("cg_from_nozzle_m"), std::string::npos) << text;
  EXPECT_EQ(text.find("casing_radius_m"), std::string::npos) << text;

  a.name = "quote \" and \\ back\tslash";
  EXPECT_EQ(AirframeToml(a).rfind("name = \"quote \\\" and \\\\ back\\u0009slash\"\n", 0), 0u);
}

}  // namespace
}  // namespace tvc::tuner
