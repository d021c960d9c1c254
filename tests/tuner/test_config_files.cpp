// Airframe and scenario loading: the shipped files map onto the struct defaults (which equal them
// by contract), --set overrides, and every kind of bad input names file, key (and line).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "../core/core_test_util.hpp"
#include "io_test_util.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ReadText;
using testing::Replace;
using testing::ScratchDir;

const std::filesystem::path kData = TVC_DATA_DIR;
const std::filesystem::path kDefaultAirframe = kData / "airframes" / "default.toml";
const std::filesystem::path kDefaultScenario = kData / "scenarios" / "default.toml";
const std::string kMotorPath = (kData / "motors" / "AeroTech_I59WN-P.eng").string();

// The default airframe's text with its motor path made absolute, so a copy loads from anywhere.
std::string DefaultAirframeText() {
  return Replace(ReadText(kDefaultAirframe), "\"../motors/AeroTech_I59WN-P.eng\"",
                 "\"" + kMotorPath + "\"");
}

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

void ExpectSameSpread(const Spread& a, const Spread& b, const char* what) {
  EXPECT_EQ(a.kind, b.kind) << what;
  EXPECT_EQ(a.lo, b.lo) << what;
  EXPECT_EQ(a.hi, b.hi) << what;
  EXPECT_EQ(a.sigma, b.sigma) << what;
}

TEST(AirframeFile, DefaultFileEqualsStructDefaults) {
  const Airframe a = LoadAirframe(kDefaultAirframe);
  const Airframe d;
  EXPECT_EQ(a.name, "L2 TVC (3 in, I59WN-P)");
  EXPECT_EQ(a.body.diameter_m, d.body.diameter_m);
  EXPECT_EQ(a.body.length_m, d.body.length_m);
  EXPECT_EQ(a.mass.mass_kg, d.mass.mass_kg);
  EXPECT_EQ(a.mass.cg_m, d.mass.cg_m);
  EXPECT_EQ(a.mass.inertia_transverse_kgm2, d.mass.inertia_transverse_kgm2);
  EXPECT_EQ(a.mass.inertia_axial_kgm2, d.mass.inertia_axial_kgm2);
  EXPECT_EQ(a.nose.shape, d.nose.shape);
  EXPECT_EQ(a.nose.length_m, d.nose.length_m);
  EXPECT_EQ(a.fin_sets[0].count, d.fin_sets[0].count);
  EXPECT_EQ(a.fin_sets[0].root_chord_m, d.fin_sets[0].root_chord_m);
  EXPECT_EQ(a.fin_sets[0].tip_chord_m, d.fin_sets[0].tip_chord_m);
  EXPECT_EQ(a.fin_sets[0].span_m, d.fin_sets[0].span_m);
  EXPECT_EQ(a.fin_sets[0].sweep_m, d.fin_sets[0].sweep_m);
  EXPECT_EQ(a.fin_sets[0].position_m, d.fin_sets[0].position_m);
  EXPECT_EQ(a.aero.cd, d.aero.cd);
  EXPECT_FALSE(a.aero.reference_area_m2);
  EXPECT_FALSE(a.aero.cn_alpha_per_rad);
  EXPECT_FALSE(a.aero.cp_m);
  EXPECT_EQ(a.aero.pitch_damping, d.aero.pitch_damping);
  EXPECT_EQ(a.motor.file, "../motors/AeroTech_I59WN-P.eng");
  EXPECT_EQ(a.motor.position_m, d.motor.position_m);
  EXPECT_EQ(a.motor.cg_from_nozzle_m, d.motor.cg_from_nozzle_m);
  EXPECT_EQ(a.motor.casing_radius_m, d.motor.casing_radius_m);
  EXPECT_FALSE(a.motor.exhaust_velocity_mps);
  EXPECT_EQ(a.gimbal.pivot_m, d.gimbal.pivot_m);
  EXPECT_EQ(a.gimbal.max_angle_deg, d.gimbal.max_angle_deg);
  EXPECT_EQ(a.gimbal.rate_limit_dps, d.gimbal.rate_limit_dps);
  EXPECT_EQ(a.gimbal.time_constant_s, d.gimbal.time_constant_s);
  EXPECT_EQ(a.gimbal.deadband_deg, d.gimbal.deadband_deg);
  EXPECT_EQ(a.gimbal.resolution_deg, d.gimbal.resolution_deg);
  EXPECT_EQ(a.gimbal.update_hz, d.gimbal.update_hz);
  EXPECT_EQ(a.rail.length_m, d.rail.length_m);
  EXPECT_EQ(a.recovery.drogue_cds_m2, d.recovery.drogue_cds_m2);
  EXPECT_EQ(a.recovery.main_cds_m2, d.recovery.main_cds_m2);
  EXPECT_EQ(a.recovery.main_altitude_m, d.recovery.main_altitude_m);
  EXPECT_EQ(a.recovery.inflation_time_s, d.recovery.inflation_time_s);
  EXPECT_EQ(a.site.elevation_m, d.site.elevation_m);
  EXPECT_EQ(a.tuning.kp, d.tuning.kp);
  EXPECT_EQ(a.tuning.ki, d.tuning.ki);
  EXPECT_EQ(a.tuning.kd, d.tuning.kd);
  EXPECT_EQ(a.tuning.cutoff_hz, d.tuning.cutoff_hz);
  EXPECT_EQ(a.motor_data.designation, "I59WN-P");
  EXPECT_EQ(a.source, kDefaultAirframe.string());
  EXPECT_EQ(a.content_hash.size(), 16u);
}

TEST(AirframeFile, FinlessVariantLoads) {
  const Airframe a = LoadAirframe(kData / "airframes" / "finless.toml");
  EXPECT_EQ(a.fin_sets[0].count, 0);
  EXPECT_EQ(a.body.length_m, 1.45);
}

TEST(AirframeFile, SetOverridesAnyKindOfValue) {
  const Airframe a =
      LoadAirframe(kDefaultAirframe, {"aero.cd=0.5", "nose.shape=conical", "name=\"quoted name\"",
                                      "tuning.kp=[2, 50]", "aero.cp_m = 1.0", "fins.count=3",
                                      "motor.exhaust_velocity_mps=1700"});
  EXPECT_EQ(a.aero.cd, 0.5);
  EXPECT_EQ(a.nose.shape, NoseShape::kConical);
  EXPECT_EQ(a.name, "quoted name");
  EXPECT_EQ(a.tuning.kp.lo(), 2.0);
  EXPECT_EQ(a.tuning.kp.hi(), 50.0);
  ASSERT_TRUE(a.aero.cp_m);
  EXPECT_EQ(*a.aero.cp_m, 1.0);
  EXPECT_EQ(a.fin_sets[0].count, 3);
  EXPECT_EQ(*a.motor.exhaust_velocity_mps, 1700.0);
  // An unquoted name that TOML reads as a number is still the name's text.
  EXPECT_EQ(LoadAirframe(kDefaultAirframe, {"name=42"}).name, "42");
}

TEST(AirframeFile, ContentHashFollowsTheEffectiveInput) {
  const auto h0 = LoadAirframe(kDefaultAirframe).content_hash;
  EXPECT_EQ(LoadAirframe(kDefaultAirframe).content_hash, h0);
  EXPECT_NE(LoadAirframe(kDefaultAirframe, {"aero.cd=0.5"}).content_hash, h0);
  ScratchDir dir;
  const auto motor = dir.Write("m.eng", ReadText(kMotorPath) + "; trailing comment\n");
  EXPECT_NE(LoadAirframe(kDefaultAirframe, {}, motor).content_hash, h0);
}

TEST(AirframeFile, MotorPathIsRelativeToTheAirframeFile) {
  ScratchDir dir;
  std::filesystem::create_directories(dir.path() / "af" / "motors");
  std::filesystem::copy_file(kMotorPath, dir.path() / "af" / "motors" / "x.eng");
  const auto text =
      Replace(ReadText(kDefaultAirframe), "../motors/AeroTech_I59WN-P.eng", "motors/x.eng");
  const auto path = dir.Write("af/a.toml", text);
  EXPECT_EQ(LoadAirframe(path).motor_data.designation, "I59WN-P");
}

TEST(AirframeFile, MotorOverrideReplacesTheFileKey) {
  ScratchDir dir;
  const auto text = Replace(DefaultAirframeText(), "file = \"" + kMotorPath + "\"", "");
  const auto path = dir.Write("a.toml", text);
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadAirframe(path); }), "motor.file: missing required key"));
  const Airframe a = LoadAirframe(path, {}, std::filesystem::path(kMotorPath));
  EXPECT_EQ(a.motor_data.designation, "I59WN-P");
  EXPECT_EQ(a.motor.file, kMotorPath);
}

TEST(AirframeFile, MissingOrEmptyMotorFileIsNamed) {
  ScratchDir dir;
  const auto a1 = dir.Write("a1.toml", Replace(DefaultAirframeText(), kMotorPath, "nope.eng"));
  std::string e = ErrorOf([&] { LoadAirframe(a1); });
  EXPECT_TRUE(Contains(e, "a1.toml")) << e;
  EXPECT_TRUE(Contains(e, "motor.file")) << e;
  EXPECT_TRUE(Contains(e, "nope.eng: cannot read")) << e;
  dir.Write("empty.eng", "  \n");
  const auto a2 = dir.Write("a2.toml", Replace(DefaultAirframeText(), kMotorPath, "empty.eng"));
  e = ErrorOf([&] { LoadAirframe(a2); });
  EXPECT_TRUE(Contains(e, "empty.eng: empty motor file")) << e;
  EXPECT_TRUE(Contains(e, "motor.file")) << e;
}

// Each bad value, given through --set, is reported with the file, the --set and the key.
TEST(AirframeFile, ImpossibleValuesNameTheKey) {
  struct Case {
    const char* set;
    const char* key;
    const char* what;
  };
  const Case cases[] = {
      {"mass.mass_kg=-1", "mass.mass_kg", "must be > 0"},
      {"mass.cg_m=1.6", "mass.cg_m", "outside the body"},
      {"mass.cg_m=0", "mass.cg_m", "outside the body"},
      {"fins.span_m=0", "fins.span_m", "must be > 0"},
      {"fins.root_chord_m=-0.1", "fins.root_chord_m", "must be > 0"},
      {"fins.position_m=1.4", "fins.position_m", "past the aft end"},
      {"fins.count=9", "fins.count", "0 (finless) to 8"},
      {"fins.count=4.0", "fins.count", "expected an integer"},
      {"nose.length_m=1.5", "nose.length_m", "not shorter than the body"},
      {"nose.shape=round", "nose.shape", "unknown shape"},
      {"gimbal.max_angle_deg=0", "gimbal.max_angle_deg", "(0, 30]"},
      {"gimbal.max_angle_deg=31", "gimbal.max_angle_deg", "(0, 30]"},
      {"gimbal.pivot_m=0.5", "gimbal.pivot_m", "aft of the rocket's centre of mass"},
      {"tuning.kp=[10, 5]", "tuning.kp", "out of order"},
      {"tuning.kp=[5, 5]", "tuning.kp", "out of order"},
      {"tuning.kd=[0, 5]", "tuning.kd", "must be > 0"},
      {"tuning.ki=[1]", "tuning.ki", "two-element array"},
      {"aero.cd=nan", "aero.cd", "must be finite"},
      {"aero.cd=inf", "aero.cd", "must be finite"},
      {"aero.cd=\"high\"", "aero.cd", "expected a number, got a string"},
      {"aero.cd=0", "aero.cd", "must be > 0"},
      {"body.diameter_m=-0.07", "body.diameter_m", "must be > 0"},
      {"mass.inertia_axial_kgm2=0.7", "mass.inertia_axial_kgm2", "twice the transverse"},
      {"motor.casing_radius_m=0.05", "motor.casing_radius_m", "exceeds the body radius"},
      {"motor.position_m=0.1", "motor.position_m", "stick out of the nose"},
      {"rail.length_m=-2", "rail.length_m", "must be >= 0"},
      {"recovery.main_cds_m2=0", "recovery.main_cds_m2", "must be > 0"},
      {"site.elevation_m=20000", "site.elevation_m", "[-500, 9000]"},
      {"gimbal.update_hz=true", "gimbal.update_hz", "expected a number, got a boolean"},
      {"aero.cd_mach=[[0, 0.4]]", "aero.cd_mach", "at least two"},
      {"aero.cd_mach=0.4", "aero.cd_mach", "expected an array"},
      {"aero.cd_mach=[[0, 0.4], [0.5]]", "aero.cd_mach", "point 2: expected a pair"},
      {"aero.cd_mach=[[0, 0.4], [0.5, \"x\"]]", "aero.cd_mach", "point 2: expected numbers"},
      {"aero.cd_mach=[[0, 0.4], [0.5, nan]]", "aero.cd_mach", "point 2: must be finite"},
      {"aero.cd_mach=[[0.5, 0.4], [0.5, 0.5]]", "aero.cd_mach", "point 2: Mach 0.5 must be above"},
      {"aero.cd_mach=[[-0.1, 0.4], [0.5, 0.5]]", "aero.cd_mach", "point 1: Mach must be >= 0"},
      {"aero.cd_mach=[[0, 0.4], [0.5, 0]]", "aero.cd_mach", "point 2: C_d must be > 0"},
      {"aero.cd_added=0.1", "aero.cd_added", "not with aero.cd or a curve"},
      {"fins.cd=-0.1", "fins.cd", "must be >= 0"},
      {"fins.surface_roughness_m=nan", "fins.surface_roughness_m", "must be finite"},
  };
  for (const auto& c : cases) {
    const std::string e = ErrorOf([&] { LoadAirframe(kDefaultAirframe, {c.set}); });
    EXPECT_TRUE(Contains(e, kDefaultAirframe.string())) << c.set << " -> " << e;
    EXPECT_TRUE(Contains(e, std::string("--set ") + c.set)) << c.set << " -> " << e;
    EXPECT_TRUE(Contains(e, std::string(c.key) + ": ")) << c.set << " -> " << e;
    EXPECT_TRUE(Contains(e, c.what)) << c.set << " -> " << e;
  }
}

TEST(AirframeFile, DragCurveScaledByCd) {
  // With a curve and aero.cd the curve is scaled to aero.cd at its first point.
  const Airframe a =
      LoadAirframe(kDefaultAirframe, {"aero.cd_mach=[[0, 0.40], [0.5, 0.60], [1.0, 0.50]]"});
  ASSERT_EQ(a.aero.cd_mach.size(), 3u);
  EXPECT_DOUBLE_EQ(a.aero.cd, 0.45);  // the file's
  const Vehicle v = BuildVehicle(a);
  EXPECT_DOUBLE_EQ(v.cd * v.drag_curve.Ratio(0.25), 0.45 * 0.50 / 0.40);
  EXPECT_DOUBLE_EQ(v.cd * v.drag_curve.Ratio(2.0), 0.45 * 0.50 / 0.40);
  // Without aero.cd the curve is taken as it is.
  ScratchDir dir;
  const auto p = dir.Write("curve.toml", Replace(DefaultAirframeText(), "cd = 0.45",
                                                 "cd_mach = [[0.1, 0.4], [0.5, 0.6]]"));
  const Airframe b = LoadAirframe(p);
  EXPECT_DOUBLE_EQ(b.aero.cd, 0.4);
  const Vehicle w = BuildVehicle(b);
  EXPECT_DOUBLE_EQ(w.cd * w.drag_curve.Ratio(0.05), 0.4);  // held below the first point
  EXPECT_NEAR(w.cd * w.drag_curve.Ratio(0.3), 0.5, 1e-15);
}

// Stretches of the body with their own finish or stated C_d: read in station order, inside the
// body; a stretch out of order or past the aft end is refused naming its entry.
TEST(AirframeFile, BodySectionsAreStretchesInStationOrder) {
  ScratchDir dir;
  const std::string base = Replace(DefaultAirframeText(), "cd = 0.45", "");
  const auto section = [](const char* from, const char* to, const char* extra) {
    return std::string("\n[[body_sections]]\nfrom_m = ") + from + "\nto_m = " + to + "\n" + extra;
  };
  const Airframe a = LoadAirframe(
      dir.Write("ok.toml", base + section("0", "0.25", "cd = 0.05\n") +
                               section("0.25", "1.45", "surface_roughness_m = 150e-6\n")));
  ASSERT_EQ(a.body_sections.size(), 2u);
  EXPECT_EQ(a.body_sections[0].cd, 0.05);
  EXPECT_EQ(a.body_sections[1].surface_roughness_m, 150e-6);
  EXPECT_EQ(a.aero.cd_source, DragSource::kGeometry);
  const struct {
    std::string text, what;
  } bad[] = {
      {section("0.5", "0.2", ""), "body_sections[1].to_m: must lie in (from_m"},
      {section("0", "2", ""), "body_sections[1].to_m: must lie in (from_m"},
      {section("0", "0.5", "") + section("0.4", "0.6", ""),
       "body_sections[2].from_m: station 0.4 m lies before"},
      {section("0", "0.5", "cd = -1\n"), "body_sections[1].cd: must be >= 0"},
      {section("0", "0.5", "spam = 1\n"), "unknown key body_sections.spam"},
  };
  for (const auto& b : bad) {
    const std::string e = ErrorOf([&] { LoadAirframe(dir.Write("bad.toml", base + b.text)); });
    EXPECT_TRUE(Contains(e, b.what)) << e;
  }
}

TEST(AirframeFile, TipChordLongerThanRootIsFine) {
  EXPECT_EQ(LoadAirframe(kDefaultAirframe, {"fins.tip_chord_m=0.2"}).fin_sets[0].tip_chord_m, 0.2);
}

TEST(AirframeFile, BadSetOptionsAreNamed) {
  std::string e = ErrorOf([&] { LoadAirframe(kDefaultAirframe, {"fins.spam=1"}); });
  EXPECT_TRUE(Contains(e, "--set fins.spam=1: unknown key fins.spam")) << e;
  e = ErrorOf([&] { LoadAirframe(kDefaultAirframe, {"spam.cd=1"}); });
  EXPECT_TRUE(Contains(e, "unknown key spam.cd")) << e;
  e = ErrorOf([&] { LoadAirframe(kDefaultAirframe, {"aero.cd"}); });
  EXPECT_TRUE(Contains(e, "--set aero.cd: expected section.key=value")) << e;
  e = ErrorOf([&] { LoadAirframe(kDefaultAirframe, {"aero.cd=[1,"}); });
  EXPECT_TRUE(Contains(e, "--set aero.cd=[1,")) << e;
  EXPECT_TRUE(Contains(e, "not a TOML value")) << e;
}

TEST(AirframeFile, FileErrorsNameFileLineAndKey) {
  ScratchDir dir;
  const std::string base = DefaultAirframeText();
  // The line of the file that holds `text`, as the messages number lines (from 1).
  const auto line_of = [&](const std::string& text, int after = 0) {
    const auto at = base.find(text);
    EXPECT_NE(at, std::string::npos) << text;
    const auto line = 1 + after + std::count(base.begin(), base.begin() + at, '\n');
    return fmt::format(":{}:", line);
  };

  auto p = dir.Write("typo.toml", Replace(base, "span_m = 0.060", "span_m = 0.060\nspam = 1"));
  std::string e = ErrorOf([&] { LoadAirframe(p); });
  EXPECT_TRUE(
      Contains(e, p.string() + line_of("span_m = 0.060", 1) + " fins.spam: unknown key fins.spam"))
      << e;

  p = dir.Write("table.toml", base + "\n[extras]\nx = 1\n");
  e = ErrorOf([&] { LoadAirframe(p); });
  EXPECT_TRUE(Contains(e, "unknown table [extras]")) << e;

  p = dir.Write("type.toml", Replace(base, "mass_kg = 1.9", "mass_kg = \"1.9\""));
  e = ErrorOf([&] { LoadAirframe(p); });
  EXPECT_TRUE(Contains(
      e, p.string() + line_of("mass_kg = 1.9") + " mass.mass_kg: expected a number, got a string"))
      << e;

  p = dir.Write("neg.toml", Replace(base, "mass_kg = 1.9", "mass_kg = -1.9"));
  e = ErrorOf([&] { LoadAirframe(p); });
  EXPECT_TRUE(
      Contains(e, p.string() + line_of("mass_kg = 1.9") + " mass.mass_kg: must be > 0, got -1.9"))
      << e;

  p = dir.Write("nan.toml", Replace(base, "cd = 0.45", "cd = nan"));
  e = ErrorOf([&] { LoadAirframe(p); });
  EXPECT_TRUE(Contains(e, "aero.cd: must be finite")) << e;

  p = dir.Write("syntax.toml", Replace(base, "length_m = 1.45", "length_m = = 1.45"));
  e = ErrorOf([&] { LoadAirframe(p); });
  EXPECT_TRUE(Contains(e, p.string() + line_of("length_m = 1.45"))) << e;
  EXPECT_TRUE(Contains(e, "TOML parse error")) << e;

  e = ErrorOf([&] { LoadAirframe(dir.path() / "absent.toml"); });
  EXPECT_TRUE(Contains(e, "absent.toml: cannot read")) << e;
}

TEST(ScenarioFile, DefaultFileIsTheClubFieldTheCoreTestsFly) {
  // A default-constructed Scenario is calm (what a file that omits every key gets); the core tests
  // fly test::ClubFieldScenario(), which must be what data/scenarios/default.toml says.
  const Scenario s = LoadScenario(kDefaultScenario);
  const Scenario d = test::ClubFieldScenario();
  EXPECT_FALSE(s.nominal);
  ExpectSameSpread(s.wind.speed_mps, d.wind.speed_mps, "wind.speed_mps");
  ExpectSameSpread(s.wind.direction_deg, d.wind.direction_deg, "wind.direction_deg");
  EXPECT_EQ(s.wind.reference_height_m, d.wind.reference_height_m);
  EXPECT_EQ(s.wind.shear_exponent, d.wind.shear_exponent);
  EXPECT_EQ(s.wind.turbulence, d.wind.turbulence);
  ExpectSameSpread(s.wind.turbulence_scale, d.wind.turbulence_scale, "turbulence_scale");
  ExpectSameSpread(s.thrust.misalignment_deg, d.thrust.misalignment_deg, "misalignment");
  ExpectSameSpread(s.thrust.offset_m, d.thrust.offset_m, "offset");
  ExpectSameSpread(s.thrust.scale, d.thrust.scale, "scale");
  ExpectSameSpread(s.thrust.ignition_delay_s, d.thrust.ignition_delay_s, "ignition_delay");
  ExpectSameSpread(s.gimbal.zero_offset_deg, d.gimbal.zero_offset_deg, "zero_offset");
  ExpectSameSpread(s.imu.mounting_error_deg, d.imu.mounting_error_deg, "mounting_error");
  ExpectSameSpread(s.rail.tilt_deg, d.rail.tilt_deg, "tilt");
  ExpectSameSpread(s.rail.tilt_direction_deg, d.rail.tilt_direction_deg, "tilt_direction");
  ExpectSameSpread(s.airframe.mass, d.airframe.mass, "mass");
  ExpectSameSpread(s.airframe.inertia, d.airframe.inertia, "inertia");
  ExpectSameSpread(s.airframe.cd, d.airframe.cd, "cd");
  ExpectSameSpread(s.airframe.cg_m, d.airframe.cg_m, "cg_m");
  EXPECT_EQ(s.sensors.imu_noise, d.sensors.imu_noise);
  EXPECT_EQ(s.sensors.imu_bias, d.sensors.imu_bias);
  EXPECT_EQ(s.sensors.imu_quantisation, d.sensors.imu_quantisation);
  EXPECT_EQ(s.sensors.imu_latency, d.sensors.imu_latency);
  EXPECT_EQ(s.sensors.fusion_tilt_gain, d.sensors.fusion_tilt_gain);
  EXPECT_EQ(s.sensors.baro_noise, d.sensors.baro_noise);
  EXPECT_EQ(s.sensors.baro_noise_m, d.sensors.baro_noise_m);
  EXPECT_EQ(s.sensors.baro_rate_hz, d.sensors.baro_rate_hz);
  ExpectSameSpread(s.thrust.burn_time, d.thrust.burn_time, "burn_time");
  ExpectSameSpread(s.thrust.shape_warp, d.thrust.shape_warp, "shape_warp");
  ExpectSameSpread(s.gimbal.rate_limit, d.gimbal.rate_limit, "rate_limit");
  ExpectSameSpread(s.gimbal.time_constant, d.gimbal.time_constant, "time_constant");
  ExpectSameSpread(s.gimbal.deadband_deg, d.gimbal.deadband_deg, "deadband_deg");
  ExpectSameSpread(s.gimbal.backlash_deg, d.gimbal.backlash_deg, "backlash_deg");
  ExpectSameSpread(s.gimbal.update_hz, d.gimbal.update_hz, "update_hz");
  ExpectSameSpread(s.gimbal.linkage_gain, d.gimbal.linkage_gain, "linkage_gain");
  ExpectSameSpread(s.gimbal.pivot_m, d.gimbal.pivot_m, "pivot_m");
  ExpectSameSpread(s.imu.latency_s, d.imu.latency_s, "latency_s");
  EXPECT_EQ(s.imu.latency_jitter_s, d.imu.latency_jitter_s);
  EXPECT_EQ(s.flight_computer.loop_jitter_s, d.flight_computer.loop_jitter_s);
  ExpectSameSpread(s.vibration.scale, d.vibration.scale, "vibration.scale");
  ExpectSameSpread(s.vibration.frequency_hz, d.vibration.frequency_hz, "frequency_hz");
  EXPECT_EQ(s.vibration.accel_tone_mps2, d.vibration.accel_tone_mps2);
  EXPECT_EQ(s.vibration.accel_broadband_mps2, d.vibration.accel_broadband_mps2);
  EXPECT_EQ(s.vibration.gyro_tone_dps, d.vibration.gyro_tone_dps);
  EXPECT_EQ(s.vibration.gyro_broadband_dps, d.vibration.gyro_broadband_dps);
  EXPECT_FALSE(s.tuning);
  EXPECT_EQ(s.content_hash.size(), 16u);
}

TEST(ScenarioFile, SpreadFormsAndOverrides) {
  const Scenario s = LoadScenario(
      kDefaultScenario,
      {"wind.speed_mps_sigma=2", "thrust.scale=0.05", "nominal=true", "rail.tilt_deg=[1, 2]",
       "sensors.imu_bias=false", "sensors.baro_port_cp=0.3", "tuning.kp=[1,2]", "tuning.ki=[1,2]",
       "tuning.kd=[1,2]", "tuning.cutoff_hz=[3,4]"});
  ExpectSameSpread(s.wind.speed_mps, Spread::Normal(2.0), "sigma replaces the file's range");
  ExpectSameSpread(s.thrust.scale, Spread::Fixed(0.05), "a number is a fixed value");
  ExpectSameSpread(s.rail.tilt_deg, Spread::Uniform(1.0, 2.0), "range");
  EXPECT_TRUE(s.nominal);
  EXPECT_FALSE(s.sensors.imu_bias);
  EXPECT_EQ(s.sensors.baro_port_cp, 0.3);
  ASSERT_TRUE(s.tuning);
  EXPECT_EQ(s.tuning->cutoff_hz.hi(), 4.0);
}

TEST(ScenarioFile, UnmentionedDisturbancesAreOff) {
  ScratchDir dir;
  const auto p = dir.Write("calm.toml", "name = \"calm\"\n[wind]\nspeed_mps = [1.0, 2.0]\n");
  const Scenario s = LoadScenario(p);
  EXPECT_EQ(s.name, "calm");
  ExpectSameSpread(s.wind.speed_mps, Spread::Uniform(1.0, 2.0), "given");
  EXPECT_EQ(s.thrust.misalignment_deg.kind, Spread::Kind::kNone);
  EXPECT_EQ(s.rail.tilt_deg.kind, Spread::Kind::kNone);
  EXPECT_FALSE(s.wind.turbulence);
  EXPECT_FALSE(s.sensors.imu_noise);
  EXPECT_EQ(s.sensors.baro_rate_hz, SensorScenario{}.baro_rate_hz);
  EXPECT_EQ(s.gimbal.rate_limit.kind, Spread::Kind::kNone);
  EXPECT_EQ(s.imu.latency_s.kind, Spread::Kind::kNone);
  EXPECT_EQ(s.imu.latency_jitter_s, 0.0);
  EXPECT_EQ(s.flight_computer.loop_jitter_s, 0.0);
  EXPECT_EQ(s.vibration.scale.kind, Spread::Kind::kNone);
  EXPECT_EQ(s.vibration.gyro_tone_dps, 0.0);
}

TEST(ScenarioFile, HardwareKeysSetOneAtATime) {
  const Scenario s = LoadScenario(
      kDefaultScenario,
      {"gimbal.update_hz=50", "gimbal.rate_limit=-0.5", "imu.latency_s=0.03", "vibration.scale=3",
       "flight_computer.loop_jitter_s=0.002", "vibration.gyro_tone_dps=4"});
  ExpectSameSpread(s.gimbal.update_hz, Spread::Fixed(50.0), "frame rate");
  ExpectSameSpread(s.gimbal.rate_limit, Spread::Fixed(-0.5), "rate");
  ExpectSameSpread(s.imu.latency_s, Spread::Fixed(0.03), "latency");
  ExpectSameSpread(s.vibration.scale, Spread::Fixed(3.0), "vibration");
  EXPECT_EQ(s.flight_computer.loop_jitter_s, 0.002);
  EXPECT_EQ(s.vibration.gyro_tone_dps, 4.0);
}

TEST(ScenarioFile, BadHardwareValuesNameTheKey) {
  std::string e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"imu.latency_s=[0.01, 0.2]"}); });
  EXPECT_TRUE(Contains(e, "imu.latency_s: values must lie in [0, 0.05]")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"imu.latency_jitter_s=-0.001"}); });
  EXPECT_TRUE(Contains(e, "imu.latency_jitter_s: must lie in [0, 0.05]")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"gimbal.update_hz=0"}); });
  EXPECT_TRUE(Contains(e, "gimbal.update_hz: values must lie in [1, 1000]")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"gimbal.update_hz_sigma=10"}); });
  EXPECT_TRUE(Contains(e, "gimbal.update_hz_sigma: a frame rate is not")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"gimbal.backlash_deg=[-1, 1]"}); });
  EXPECT_TRUE(Contains(e, "gimbal.backlash_deg: values must lie in [0, 5]")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"thrust.shape_warp=0.7"}); });
  EXPECT_TRUE(Contains(e, "thrust.shape_warp: values must lie in [-0.5, 0.5]")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"flight_computer.loop_jitter_s=0.02"}); });
  EXPECT_TRUE(Contains(e, "flight_computer.loop_jitter_s: must lie in [0, 0.005]")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"vibration.accel_tone_mps2=nan"}); });
  EXPECT_TRUE(Contains(e, "vibration.accel_tone_mps2: must be finite")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"vibration.frequency_hz=[0, 10]"}); });
  EXPECT_TRUE(Contains(e, "vibration.frequency_hz: values must lie in [1, 5000]")) << e;
}

TEST(ScenarioFile, BadValuesNameTheKey) {
  ScratchDir dir;
  const std::string base = ReadText(kDefaultScenario);
  auto p = dir.Write("both.toml",
                     Replace(base, "scale_sigma = 0.03", "scale_sigma = 0.03\nscale = 0.1"));
  std::string e = ErrorOf([&] { LoadScenario(p); });
  EXPECT_TRUE(Contains(e, "thrust.scale: give either thrust.scale or thrust.scale_sigma")) << e;

  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"wind.speed_mps=[5, 1]"}); });
  EXPECT_TRUE(Contains(e, "wind.speed_mps: range out of order")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"airframe.cd_sigma=-0.1"}); });
  EXPECT_TRUE(Contains(e, "airframe.cd_sigma: a standard deviation must be >= 0")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"airframe.mass_sigma=0.9"}); });
  EXPECT_TRUE(Contains(e, "airframe.mass_sigma: must be <=")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"rail.tilt_deg=[0, 45]"}); });
  EXPECT_TRUE(Contains(e, "rail.tilt_deg: values must lie in [0, 30]")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"sensors.baro_port_cp=1.5"}); });
  EXPECT_TRUE(
      Contains(e, "sensors.baro_port_cp: must lie in [-2, 1] (a static-port pressure coefficient)"))
      << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"wind.turbulence=1"}); });
  EXPECT_TRUE(Contains(e, "wind.turbulence: expected true or false")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"wind.gusts=1"}); });
  // Named by the option it came from on the command line.
  EXPECT_TRUE(Contains(e, "--scenario-set wind.gusts=1: unknown key wind.gusts")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"wind.speed_mps=[3, 1]"}); });
  EXPECT_TRUE(Contains(e, ": --scenario-set wind.speed_mps=[3, 1]: wind.speed_mps:")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"wind.speed_mps"}); });
  EXPECT_TRUE(Contains(e, "--scenario-set wind.speed_mps: expected section.key=value")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"tuning.kp=[1, 2]"}); });
  EXPECT_TRUE(Contains(e, "tuning.ki: missing")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"thrust.ignition_delay_s_sigma=0.1"}); });
  EXPECT_TRUE(Contains(e, "cannot be negative")) << e;

  p = dir.Write("typo.toml", base + "\n[sensors2]\nx = 1\n");
  e = ErrorOf([&] { LoadScenario(p); });
  EXPECT_TRUE(Contains(e, p.string())) << e;
  EXPECT_TRUE(Contains(e, "unknown table [sensors2]")) << e;
}

TEST(ScenarioFile, FcResetIsAFaultKey) {
  const Scenario f = LoadScenario(TVC_DATA_DIR "/scenarios/faults.toml");
  const Scenario s = LoadScenario(kDefaultScenario, {"faults.fc_reset=0.25"});
  EXPECT_EQ(s.faults.kinds[static_cast<size_t>(FaultKind::kFcReset)].probability, 0.25);
  EXPECT_TRUE(s.faults.any());
  const Scenario one = LoadScenario(kDefaultScenario, {"faults.fc_reset=1"});
  EXPECT_EQ(one.faults.kinds[static_cast<size_t>(FaultKind::kFcReset)].probability, 1.0);
  // The mixed scenario documents the key but leaves it off (its campaign figures hold).
  EXPECT_EQ(f.faults.kinds[static_cast<size_t>(FaultKind::kFcReset)].probability, 0.0);

  std::string e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"faults.fc_reset=1.5"}); });
  EXPECT_TRUE(Contains(e, "faults.fc_reset: a probability must lie in [0, 1], got 1.5")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"faults.fc_reset=-0.1"}); });
  EXPECT_TRUE(Contains(e, "faults.fc_reset: a probability must lie in [0, 1]")) << e;
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"faults.fc_reset=true"}); });
  EXPECT_TRUE(Contains(e, "faults.fc_reset")) << e;
  // Its tick is drawn over the flight: no onset or duration keys.
  e = ErrorOf([&] { LoadScenario(kDefaultScenario, {"faults.fc_reset_onset_s=[1, 2]"}); });
  EXPECT_TRUE(Contains(e, "unknown key faults.fc_reset_onset_s")) << e;

  ScratchDir dir;
  const auto p = dir.Write("reset.toml", ReadText(kDefaultScenario) + "\n[faults]\nfc_reset = 2\n");
  e = ErrorOf([&] { LoadScenario(p); });
  EXPECT_TRUE(Contains(e, p.string())) << e;
  EXPECT_TRUE(Contains(e, "faults.fc_reset: a probability must lie in [0, 1], got 2")) << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 0) << e;
}

TEST(DataDir, EnvironmentVariableComesFirst) {
  ScratchDir dir;
  std::filesystem::create_directories(dir.path() / "airframes");
  dir.Write("airframes/default.toml", "");
  const char* old = std::getenv("TVC_DATA_DIR");
  const std::string saved = old ? old : "";
  ::setenv("TVC_DATA_DIR", dir.path().c_str(), 1);
  EXPECT_EQ(FindDataDir(), dir.path());
  ::setenv("TVC_DATA_DIR", (dir.path() / "nowhere").c_str(), 1);
  EXPECT_TRUE(Contains(ErrorOf([] { FindDataDir(); }), "not a data directory"));
  if (old) {
    ::setenv("TVC_DATA_DIR", saved.c_str(), 1);
  } else {
    ::unsetenv("TVC_DATA_DIR");
  }
  // Without the variable the source tree's data/ is found (from the build tree or the macro).
  if (!old) {
    EXPECT_TRUE(std::filesystem::equivalent(FindDataDir(), kData));
    EXPECT_TRUE(std::filesystem::equivalent(AirframePathOrDefault(std::nullopt), kDefaultAirframe));
    EXPECT_TRUE(std::filesystem::equivalent(ScenarioPathOrDefault(std::nullopt), kDefaultScenario));
  }
}

}  // namespace
}  // namespace tvc::tuner
