// Motor files: multi-motor RASP files picked by designation, RockSim .rse with its mass and CG
// columns, the airframe's motor defaults from the file, and bad files named with their line.
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.hpp"
#include "tvc/core/rasp.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ScratchDir;

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const std::filesystem::path kData = std::filesystem::path(TVC_SOURCE_DIR) / "tests" / "data";
const std::filesystem::path kMotors = kData / "motors";
const std::filesystem::path kShipped = std::filesystem::path(TVC_DATA_DIR) / "motors";

TEST(MotorFiles, MultiMotorRaspPicksByDesignationAndMaker) {
  const auto all = LoadAllMotors(kMotors / "ork_examples.eng");
  EXPECT_EQ(all.size(), 10u);
  const MotorData g = LoadMotorFile(kMotors.string() + "/ork_examples.eng:G64");
  EXPECT_EQ(g.designation, "G64");
  EXPECT_EQ(g.maker, "AT");
  EXPECT_DOUBLE_EQ(g.diameter_m, 0.029);
  EXPECT_DOUBLE_EQ(g.propellant_kg, 0.0625);
  // Case does not matter; two makers of a C6 need the maker.
  EXPECT_EQ(LoadMotorFile(kMotors.string() + "/ork_examples.eng:h242t").designation, "H242T");
  const std::string e = ErrorOf([&] { LoadMotorFile(kMotors.string() + "/ork_examples.eng:C6"); });
  EXPECT_TRUE(Contains(e, "C6 appears under 2 makers (ES AP)")) << e;
  EXPECT_DOUBLE_EQ(LoadMotorFile(kMotors.string() + "/ork_examples.eng:AP:C6").diameter_m, 0.013);
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadMotorFile(kMotors / "ork_examples.eng"); }),
                       "holds 10 motors; name one as"));
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadMotorFile(kMotors.string() + "/ork_examples.eng:Z9"); }),
                       "no motor Z9 among its 10 motors"));
}

TEST(MotorFiles, RseCarriesItsMassAndCentreOfMass) {
  const MotorData r = LoadMotorFile(kMotors / "synthetic_d12.rse");
  const MotorData e = LoadMotorFile(kShipped / "Estes_D12.eng");
  EXPECT_EQ(r.designation, "D12");  // "D12-5" without its delay
  EXPECT_EQ(r.maker, "Estes");
  EXPECT_DOUBLE_EQ(r.diameter_m, e.diameter_m);
  EXPECT_DOUBLE_EQ(r.length_m, e.length_m);
  EXPECT_NEAR(r.loaded_kg, e.loaded_kg, 1e-12);
  EXPECT_NEAR(r.propellant_kg, e.propellant_kg, 1e-12);
  ASSERT_EQ(r.time_s.size(), e.time_s.size());
  for (std::size_t i = 0; i < r.time_s.size(); ++i) {
    EXPECT_DOUBLE_EQ(r.time_s[i], e.time_s[i]);
    EXPECT_DOUBLE_EQ(r.thrust_n[i], e.thrust_n[i]);
  }
  // The file's CG at ignition is 38 mm from the forward end: 32 mm forward of the nozzle.
  ASSERT_TRUE(r.cg_from_nozzle_m.has_value());
  EXPECT_NEAR(*r.cg_from_nozzle_m, 0.032, 1e-12);
  EXPECT_NEAR(r.mass_kg.front(), 0.0426, 1e-12);
  EXPECT_NEAR(r.mass_kg.back(), 0.0426 - 0.0211, 1e-9);
  EXPECT_FALSE(e.cg_from_nozzle_m.has_value());
}

TEST(MotorFiles, AirframeMotorDefaultsComeFromTheNewFile) {
  // With --motor, the airframe's casing radius and CG (for its own I59WN-P) give way to the new
  // file's: the .rse's CG, half its diameter.
  const Airframe a =
      LoadAirframe(std::filesystem::path(TVC_DATA_DIR) / "airframes" / "default.toml", {},
                   kMotors / "synthetic_d12.rse");
  EXPECT_NEAR(a.motor.cg_from_nozzle_m, 0.032, 1e-12);
  EXPECT_NEAR(a.motor.casing_radius_m, 0.012, 1e-12);
  EXPECT_FALSE(a.motor.exhaust_velocity_mps.has_value());
  // An .eng without a CG: half its length.
  const Airframe b =
      LoadAirframe(std::filesystem::path(TVC_DATA_DIR) / "airframes" / "default.toml", {},
                   kShipped / "AeroTech_G80T.eng");
  EXPECT_NEAR(b.motor.cg_from_nozzle_m, 0.062, 1e-12);
  EXPECT_NEAR(b.motor.casing_radius_m, 0.0145, 1e-12);
  // A multi-motor file picked by designation, as --motor FILE:DESIGNATION.
  const Airframe c =
      LoadAirframe(std::filesystem::path(TVC_DATA_DIR) / "airframes" / "default.toml", {},
                   kMotors.string() + "/ork_examples.eng:J570W");
  EXPECT_EQ(c.motor_data.designation, "J570W");
  EXPECT_GT(BuildVehicle(c).total_impulse, 1000.0);
}

TEST(MotorFiles, EveryShippedMotorLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kShipped)) {
    if (entry.path().extension() != ".eng") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const MotorData m = LoadMotorFile(entry.path());
    EXPECT_GT(m.propellant_kg, 0.0);
    ++n;
  }
  EXPECT_GE(n, 9);
}

TEST(MotorFiles, BadRseFilesNameFileAndLine) {
  std::string e = ErrorOf([&] { LoadMotorFile(kMotors / "bad_xml.rse"); });
  EXPECT_TRUE(Contains(e, "bad_xml.rse:28: not well-formed XML")) << e;
  e = ErrorOf([&] { LoadMotorFile(kMotors / "bad_missing_dia.rse"); });
  EXPECT_TRUE(Contains(e, "bad_missing_dia.rse:4: <engine> has no dia=")) << e;
  e = ErrorOf([&] { LoadMotorFile(kMotors / "bad_time.rse"); });
  EXPECT_TRUE(Contains(e, "bad_time.rse:12: time must be strictly increasing")) << e;
  ScratchDir dir;
  const auto empty = dir.Write("empty.rse", "  \n");
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadMotorFile(empty); }), "empty motor file"));
  const auto other = dir.Write("other.rse", "<?xml version='1.0'?>\n<svg/>\n");
  EXPECT_TRUE(
      Contains(ErrorOf([&] { LoadMotorFile(other); }), "other.rse:1: no <engine-database>"));
}

TEST(MotorFiles, RaspMotorsEndAtTheNextHeader) {
  // Two motors without a ';' between them; a header left without points fails on its line.
  const auto two = ParseRaspAll(
      "A 10 20 0 0.01 0.02 M\n0.1 1\n0.2 0\nB 10 20 0 0.01 0.02 M\n"
      "0.1 2\n0.3 0\n",
      "two.eng");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].designation, "B");
  EXPECT_DOUBLE_EQ(two[1].thrust_n[1], 2.0);
  const std::string e = ErrorOf([&] {
    ParseRaspAll("A 10 20 0 0.01 0.02 M\n0.1 1\n0.2 0\n;\nB 10 20 0 0.01 0.02 M\n;\n", "x.eng");
  });
  EXPECT_TRUE(Contains(e, "x.eng:5: B: the thrust curve needs at least 2 points")) << e;
}

// Repeated time points as OpenRocket reads them: two points at t = 0 keep the second, an exact
// repeat is dropped, the last two at one time with one of them zero keep the other; any other
// repeat is an error on its line.
TEST(MotorFiles, RepeatedTimePointsAreReadAsOpenRocketReadsThem) {
  const std::string head = "X 10 20 0 0.01 0.02 M\n";
  const MotorData start = ParseRasp(head + "0 0\n0 5\n1 4\n2 0\n", "x.eng");
  EXPECT_EQ(start.time_s, (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_EQ(start.thrust_n, (std::vector<double>{5.0, 4.0, 0.0}));
  const MotorData repeat = ParseRasp(head + "0.5 5\n1 4\n1 4\n2 0\n", "x.eng");
  EXPECT_EQ(repeat.time_s, (std::vector<double>{0.0, 0.5, 1.0, 2.0}));
  const MotorData end = ParseRasp(head + "0.5 5\n1 4\n2 3\n2 0\n", "x.eng");
  EXPECT_EQ(end.time_s, (std::vector<double>{0.0, 0.5, 1.0, 2.0}));
  EXPECT_EQ(end.thrust_n.back(), 3.0);
  const MotorData end_zero_first = ParseRasp(head + "0.5 5\n1 4\n2 0\n2 3\n", "x.eng");
  EXPECT_EQ(end_zero_first.thrust_n.back(), 3.0);
  EXPECT_TRUE(Contains(ErrorOf([&] { ParseRasp(head + "0.5 5\n1 4\n1 3\n2 0\n", "x.eng"); }),
                       "x.eng:4: X: time must be strictly increasing"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ParseRasp(head + "0.5 5\n1 4\n0.9 3\n2 0\n", "x.eng"); }),
                       "x.eng:4: X: time must be strictly increasing"));
}

// A library read as found: a malformed motor is left out and named, the others are read; asking
// for the malformed one gives its own error and line.
TEST(MotorFiles, AMalformedMotorInALibraryDoesNotHideTheOthers) {
  ScratchDir dir;
  const auto lib = dir.Write("lib.eng",
                             "A 10 20 0 0.01 0.02 M\n0.1 1\n0.2 0\n;\n"
                             "B 10 20 0 0.01 0.02 M\n0.1 1\n0.05 2\n0.3 0\n;\n"
                             "C 10 20 0 0.01 0.02 M\n0.1 3\n0.2 0\n;\n");
  std::vector<RaspSkipped> skipped;
  const auto all = LoadAllMotors(lib, &skipped);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].designation, "A");
  EXPECT_EQ(all[1].designation, "C");
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].designation, "B");
  EXPECT_TRUE(Contains(skipped[0].message, "lib.eng:7: B: time must be strictly increasing"))
      << skipped[0].message;
  EXPECT_DOUBLE_EQ(LoadMotorFile(lib.string() + ":C").thrust_n[1], 3.0);
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadMotorFile(lib.string() + ":B"); }), "lib.eng:7: B:"));
  // The file strictly (no designation asked for, several motors): the first error.
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadMotorFile(lib); }), "lib.eng:7"));
}

// OpenRocket's own motor file, as found: every motor but the one whose time goes back is read,
// and a motor is found under OpenRocket's names (without the delay suffix).
TEST(MotorFiles, OpenRocketsMotorLibraryReadsAsFound) {
  std::vector<RaspSkipped> skipped;
  const auto all = LoadAllMotors(kMotors / "RASAero_Motors.eng", &skipped);
  EXPECT_EQ(all.size() + skipped.size(), 889u);  // its header lines
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].designation, "I315SK");
  EXPECT_TRUE(Contains(skipped[0].message, "RASAero_Motors.eng:8710:")) << skipped[0].message;
  const std::string file = (kMotors / "RASAero_Motors.eng").string();
  const MotorData j = LoadMotorFile(file + ":J144_pp");  // ends "5.8 6.12" then "5.8 0"
  EXPECT_DOUBLE_EQ(j.time_s.back(), 5.8);
  EXPECT_DOUBLE_EQ(j.thrust_n.back(), 6.12);
  EXPECT_EQ(LoadMotorFile(file + ":ES:B6").designation, "B6-0");
  EXPECT_TRUE(SameDesignation("C6-P", "c6"));
  EXPECT_FALSE(SameDesignation("H128W-14A", "H128W"));
}

}  // namespace
}  // namespace tvc::tuner
