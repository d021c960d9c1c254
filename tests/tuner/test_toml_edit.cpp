// In-place TOML updates keep comments and layout, insert missing keys and tables.
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/toml_edit.hpp"

namespace tvc::tuner {
namespace {

using testing::ReadText;
using testing::ScratchDir;

TEST(TomlEdit, ReplacesTheValueAndKeepsTheComment) {
  const std::string text =
      "name = \"x\"\n\n[aero]\ncd = 0.45              # power on = power off\npitch_damping = "
      "0.0\n";
  const std::string out = UpdateTomlKeys(text, {{"aero.cd", "0.5371"}});
  EXPECT_EQ(out,
            "name = \"x\"\n\n[aero]\ncd = 0.5371            # power on = power off\n"
            "pitch_damping = 0.0\n");
  // A longer value pushes the comment right, keeping one blank at least.
  EXPECT_EQ(UpdateTomlKeys("[a]\nk = 1 # c\n", {{"a.k", "123456"}}), "[a]\nk = 123456 # c\n");
}

TEST(TomlEdit, AnInsertedKeyReplacesTheCommentOnItsDefault) {
  const std::string text =
      "[motor]\nfile = \"m.eng\"\n# exhaust_velocity_mps defaults to total impulse / propellant "
      "mass (about 1790 m/s)\ncasing_radius_m = 0.019\n\n[gimbal]\n# exhaust_velocity_mps "
      "defaults to elsewhere\npivot_m = 1\n";
  EXPECT_EQ(UpdateTomlKeys(text, {{"motor.exhaust_velocity_mps", "1646.5"}}),
            "[motor]\nfile = \"m.eng\"\nexhaust_velocity_mps = 1646.5\ncasing_radius_m = 0.019\n"
            "\n[gimbal]\n# exhaust_velocity_mps defaults to elsewhere\npivot_m = 1\n");
  // A comment that merely names the key stays.
  EXPECT_EQ(UpdateTomlKeys("[a]\n# k is the thing\nj = 1\n", {{"a.k", "2"}}),
            "[a]\n# k is the thing\nj = 1\nk = 2\n");
}

TEST(TomlEdit, InsertsMissingKeysAndTables) {
  const std::string text =
      "name = \"x\"\n[motor]\nfile = \"m.eng\"  # rel\n\n[gimbal]\npivot_m = 1\n";
  const std::string out = UpdateTomlKeys(text, {{"motor.exhaust_velocity_mps", "1700.5"},
                                                {"site.elevation_m", "12.0"},
                                                {"nominal", "true"},
                                                {"gimbal.pivot_m", "1.2"}});
  EXPECT_EQ(out,
            "name = \"x\"\nnominal = true\n[motor]\nfile = \"m.eng\"  # rel\n"
            "exhaust_velocity_mps = 1700.5\n\n[gimbal]\npivot_m = 1.2\n\n[site]\n"
            "elevation_m = 12.0\n");
}

TEST(TomlEdit, FoldsAMultiLineArray) {
  const std::string text = "[tuning]\nkp = [\n  1.0,\n  200.0,\n]  # 1/s^2\nki = [0.1, 1]\n";
  EXPECT_EQ(UpdateTomlKeys(text, {{"tuning.kp", "[2.0, 50.0]"}}),
            "[tuning]\nkp = [2.0, 50.0]  # 1/s^2\nki = [0.1, 1]\n");
}

TEST(TomlEdit, KeepsCrLfAndAMissingFinalNewline) {
  EXPECT_EQ(UpdateTomlKeys("[a]\r\nk = 1\r\n", {{"a.k", "2"}}), "[a]\r\nk = 2\r\n");
  EXPECT_EQ(UpdateTomlKeys("[a]\nk = 1", {{"a.k", "2"}}), "[a]\nk = 2");
}

TEST(TomlEdit, RejectsBadValues) {
  EXPECT_THROW(UpdateTomlKeys("[a]\nk = 1\n", {{"a.k", "1 2"}}), std::runtime_error);
  EXPECT_THROW(UpdateTomlKeys("[a]\nk = \"\"\"x\ny\"\"\"\n", {{"a.k", "1"}}), std::runtime_error);
}

// The use it exists for: write fitted values into a copy of the default airframe; every other
// line stays byte for byte and the result loads with the new values.
TEST(TomlEdit, FittedAirframeKeepsEverythingElse) {
  const std::filesystem::path data = TVC_DATA_DIR;
  const std::string text = ReadText(data / "airframes" / "default.toml");
  const std::string out =
      UpdateTomlKeys(text, {{"aero.cd", "0.54"}, {"motor.exhaust_velocity_mps", "1650.25"}});
  ScratchDir dir;
  std::filesystem::create_directories(dir.path() / "airframes");
  std::filesystem::create_directories(dir.path() / "motors");
  std::filesystem::copy_file(data / "motors" / "AeroTech_I59WN-P.eng",
                             dir.path() / "motors" / "AeroTech_I59WN-P.eng");
  const auto path = dir.Write("airframes/fitted.toml", out);
  const Airframe a = LoadAirframe(path);
  EXPECT_EQ(a.aero.cd, 0.54);
  EXPECT_EQ(*a.motor.exhaust_velocity_mps, 1650.25);
  // Line by line: two replaced (C_d's value; the comment on v_e's default by the key), the rest
  // identical.
  std::vector<std::string> before, after;
  for (std::size_t s = 0, e; (e = text.find('\n', s)) != std::string::npos; s = e + 1) {
    before.push_back(text.substr(s, e - s));
  }
  for (std::size_t s = 0, e; (e = out.find('\n', s)) != std::string::npos; s = e + 1) {
    after.push_back(out.substr(s, e - s));
  }
  ASSERT_EQ(after.size(), before.size());
  int changed = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (before[i] == after[i]) continue;
    ++changed;
    if (before[i].starts_with("cd =")) {
      EXPECT_EQ(after[i].substr(0, 9), "cd = 0.54");
      EXPECT_NE(after[i].find("# power on = power off"), std::string::npos);
    } else {
      EXPECT_TRUE(before[i].starts_with("# exhaust_velocity_mps defaults to")) << before[i];
      EXPECT_EQ(after[i], "exhaust_velocity_mps = 1650.25");
    }
  }
  EXPECT_EQ(changed, 2);
  EXPECT_EQ(out.find("about 1790 m/s"), std::string::npos);
}

}  // namespace
}  // namespace tvc::tuner
