// OpenRocket import against OpenRocket's own stored results for its two example designs
// (tests/data/openrocket, provenance in tests/data/README.md): mass properties at ignition,
// centre of pressure, the geometry drag estimate, and every stored simulation flown passive on the
// same motor and launch conditions.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zip.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <pugixml.hpp>
#include <sstream>

#include "io_test_util.hpp"
#include "tvc/core/barrowman.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/drag_estimate.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/ork_import.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
using testing::ScratchDir;

const std::filesystem::path kData = std::filesystem::path(TVC_SOURCE_DIR) / "tests" / "data";
const std::filesystem::path kSimple = kData / "openrocket" / "simple_model_rocket.ork";
const std::filesystem::path kDual = kData / "openrocket" / "dual_parachute_deployment.ork";
const std::filesystem::path kMotors = kData / "motors" / "ork_examples.eng";

// One stored simulation's time series: column name -> values per datapoint.
struct Series {
  std::map<std::string, std::vector<double>> col;
  std::size_t size() const { return col.begin()->second.size(); }
  double at(const std::string& name, std::size_t i) const { return col.at(name)[i]; }
};

Series StoredSeries(const std::filesystem::path& ork, int simulation) {
  const std::string xml = ReadOrkXml(ork);
  pugi::xml_document doc;
  EXPECT_TRUE(doc.load_buffer(xml.data(), xml.size()));
  int k = 0;
  for (pugi::xml_node s : doc.child("openrocket").child("simulations").children("simulation")) {
    if (++k != simulation) continue;
    const pugi::xml_node b = s.child("flightdata").child("databranch");
    std::vector<std::string> names;
    std::stringstream ts(b.attribute("types").value());
    for (std::string n; std::getline(ts, n, ',');) names.push_back(n);
    Series out;
    for (pugi::xml_node d : b.children("datapoint")) {
      std::stringstream vs(d.child_value());
      std::size_t i = 0;
      for (std::string v; std::getline(vs, v, ',') && i < names.size(); ++i) {
        out.col[names[i]].push_back(v == "NaN" ? NAN : std::stod(v));
      }
    }
    return out;
  }
  ADD_FAILURE() << "no simulation " << simulation;
  return {};
}

// "<prefix><n>.toml" (built by appending: GCC 12 warns falsely on "a" + to_string(n) + ".toml").
std::string NameOf(const char* prefix, int n) {
  std::string s = prefix;
  s += std::to_string(n);
  s += ".toml";
  return s;
}

// The imported airframe, loaded as the tool loads it.
Airframe Imported(const ScratchDir& dir, const std::filesystem::path& ork, int simulation,
                  std::string* scenario_path = nullptr) {
  ImportOptions o;
  o.simulation = simulation;
  o.motors = kMotors;
  o.out = dir.path() / NameOf("a", simulation);
  const ImportResult r = ImportOrk(ork, o);
  dir.Write(o.out.filename().string(), r.airframe_toml);
  if (!r.motor_file_text.empty())
    dir.Write(r.motor_file_path.filename().string(), r.motor_file_text);
  if (scenario_path) {
    *scenario_path = dir.Write(NameOf("s", simulation), r.scenario_toml);
  }
  return LoadAirframe(o.out);
}

TEST(OrkImport, ListsWhatItCannotMap) {
  ImportOptions o;
  o.motors = kMotors;
  o.out = "x.toml";
  const ImportResult simple = ImportOrk(kSimple, o);
  // The parachute opens at the motor's ejection charge (the A8-3's: 3 s after burnout), said
  // and written to the scenario.
  EXPECT_TRUE(Contains(simple.airframe_toml,
                       "# note: parachute \"Parachute\": opened by the "
                       "motor's ejection charge"))
      << simple.airframe_toml;
  EXPECT_TRUE(Contains(simple.scenario_toml, "[recovery]\nejection_delay_s = 3 "))
      << simple.scenario_toml;
  // The dual-deployment design's G64W is the file's G64: said, not hidden.
  o.simulation = 6;
  const ImportResult dual = ImportOrk(kDual, o);
  bool noted = false;
  for (const auto& n : dual.notes) noted = noted || Contains(n, "G64W matched AT G64");
  EXPECT_TRUE(noted);
}

// OpenRocket's own motor library, as found, for every stored simulation of both designs: each
// simulation's motor is found in it (no "not in" note, no motor to give by hand).
TEST(OrkImport, OpenRocketsMotorLibraryServesEveryStoredSimulation) {
  const std::filesystem::path library =
      std::filesystem::path(TVC_SOURCE_DIR) / "tests" / "data" / "motors" / "RASAero_Motors.eng";
  for (const auto& [ork, count] : {std::pair{kSimple, 5}, std::pair{kDual, 6}}) {
    for (int sim = 1; sim <= count; ++sim) {
      SCOPED_TRACE(ork.filename().string() + " simulation " + std::to_string(sim));
      ImportOptions o;
      o.simulation = sim;
      o.motors = library;
      o.out = "x.toml";
      const ImportResult r = ImportOrk(ork, o);
      for (const std::string& u : r.unmapped) EXPECT_FALSE(Contains(u, "motor ")) << u;
      EXPECT_TRUE(Contains(r.airframe_toml, "RASAero_Motors.eng:")) << r.airframe_toml;
    }
  }
}

// The simple model rocket's design with `edit` applied to its XML, imported from a scratch file.
ImportResult ImportEdited(const ScratchDir& dir, const std::function<void(std::string&)>& edit,
                          const char* name) {
  std::string xml = ReadOrkXml(kSimple);
  edit(xml);
  ImportOptions o;
  o.motors = kMotors;
  o.simulation = 2;
  o.out = dir.path() / "x.toml";
  return ImportOrk(dir.Write(name, xml), o);
}

// The fin set element of the simple model rocket, and the text with its fin count set to n.
std::string FinSetWith(const std::string& xml, int n, const std::string& name) {
  const size_t a = xml.find("<trapezoidfinset>");
  const size_t b = xml.find("</trapezoidfinset>") + std::string("</trapezoidfinset>").size();
  std::string fin = xml.substr(a, b - a);
  for (const char* tag : {"instancecount", "fincount"}) {
    const std::string open = std::string("<") + tag + ">";
    const size_t i = fin.find(open) + open.size();
    fin.replace(i, fin.find('<', i) - i, std::to_string(n));
  }
  const size_t i = fin.find("<name>") + 6;
  fin.replace(i, fin.find('<', i) - i, name);
  return fin;
}

// Three single-fin sets of one planform at one station (as designs often draw them) are one set
// of three: the same rocket as the design's own three-fin set, mass and fins.
TEST(OrkImport, SingleFinSetsOfOnePlanformAreOneFinSet) {
  ScratchDir dir;
  const ImportResult whole = ImportEdited(
      dir, [](std::string&) {}, "whole.ork");
  const ImportResult split = ImportEdited(
      dir,
      [](std::string& xml) {
        const size_t a = xml.find("<trapezoidfinset>");
        const size_t b = xml.find("</trapezoidfinset>") + std::string("</trapezoidfinset>").size();
        xml.replace(a, b - a,
                    FinSetWith(xml, 1, "A") + FinSetWith(xml, 1, "B") + FinSetWith(xml, 1, "C"));
      },
      "split.ork");
  EXPECT_NEAR(split.airframe.mass.mass_kg, whole.airframe.mass.mass_kg, 1e-12);
  EXPECT_NEAR(split.airframe.mass.cg_m, whole.airframe.mass.cg_m, 1e-12);
  EXPECT_TRUE(Contains(split.airframe_toml, "count = 3")) << split.airframe_toml;
  bool noted = false;
  for (const auto& n : split.notes) noted = noted || Contains(n, "one set of 3 fins");
  EXPECT_TRUE(noted);
  // Two fins alone fly their lift averaged over roll, noted.
  const ImportResult two = ImportEdited(
      dir,
      [](std::string& xml) {
        const size_t a = xml.find("<trapezoidfinset>");
        const size_t b = xml.find("</trapezoidfinset>") + std::string("</trapezoidfinset>").size();
        xml.replace(a, b - a, FinSetWith(xml, 2, "Canards"));
      },
      "two.ork");
  EXPECT_TRUE(Contains(two.airframe_toml, "count = 2")) << two.airframe_toml;
  bool averaged = false;
  for (const auto& n : two.notes)
    averaged = averaged || Contains(n, "\"Canards\": 2 fins, flown with their lift averaged");
  EXPECT_TRUE(averaged);
}

// A payload section drawn as its own stage on a booster that holds the motor, separating at the
// ejection charge, flies the ascent as one rocket: the same mass and CG as the one-stage design.
// A stage that separates earlier (staging) is refused, naming it.
TEST(OrkImport, StagesFlownTogetherAreOneRocketAndStagingIsRefused) {
  ScratchDir dir;
  const ImportResult whole = ImportEdited(
      dir, [](std::string&) {}, "whole.ork");
  const auto split_at = [](const std::string& event) {
    return [event](std::string& xml) {
      const size_t at = xml.find("</nosecone>") + std::string("</nosecone>").size();
      xml.insert(at,
                 "</subcomponents></stage><stage><name>Booster</name>"
                 "<separationconfiguration><separationevent>" +
                     event + "</separationevent></separationconfiguration><subcomponents>");
    };
  };
  const ImportResult two = ImportEdited(dir, split_at("ejection"), "two.ork");
  EXPECT_NEAR(two.airframe.mass.mass_kg, whole.airframe.mass.mass_kg, 1e-12);
  EXPECT_NEAR(two.airframe.mass.cg_m, whole.airframe.mass.cg_m, 1e-12);
  bool said = false;
  for (const auto& u : two.unmapped) said = said || Contains(u, "stage \"Booster\": flown with");
  EXPECT_TRUE(said);
  const std::string e = ErrorOf([&] { ImportEdited(dir, split_at("burnout"), "staged.ork"); });
  EXPECT_TRUE(Contains(e, "stage \"Booster\": separates at \"burnout\"")) << e;
}

// The airframe an import wrote, loaded as the tool loads it.
Airframe Loaded(const ScratchDir& dir, const ImportResult& r, const char* name) {
  return LoadAirframe(dir.Write(name, r.airframe_toml));
}

// The XML with `text` inserted after the first `tag`.
std::function<void(std::string&)> InsertAfter(const std::string& tag, const std::string& text) {
  return [tag, text](std::string& xml) { xml.insert(xml.find(tag) + tag.size(), text); };
}

// OpenRocket's C_d overrides, as its BarrowmanCalculator applies them: a part's stated C_d
// replaces its estimated drag; one that covers its subcomponents stands for theirs too; a stage's
// is added to its parts' (or stands for all of them).
TEST(OrkImport, StatedDragCoefficientsReplaceTheEstimateAsOpenRocketApplies) {
  ScratchDir dir;
  const auto cd_at = [](const Airframe& a, double mach) {
    return EstimateDrag(a, mach, mach * 340.294, 1.4607e-5).total();
  };
  const Airframe plain = Loaded(dir,
                                ImportEdited(
                                    dir, [](std::string&) {}, "p.ork"),
                                "p.toml");
  ASSERT_TRUE(plain.body_sections.empty());

  // The nose stated at 0.1: one stretch over the nose, stated; the fins and lug keep their drag.
  const Airframe nose = Loaded(
      dir, ImportEdited(dir, InsertAfter("<nosecone>", "<overridecd>0.1</overridecd>"), "n.ork"),
      "n.toml");
  ASSERT_EQ(nose.body_sections.size(), 1u);
  EXPECT_EQ(nose.body_sections[0].from_m, 0.0);
  EXPECT_NEAR(nose.body_sections[0].to_m, plain.nose.length_m, 1e-9);
  EXPECT_EQ(nose.body_sections[0].cd, 0.1);
  EXPECT_FALSE(nose.fin_sets[0].cd);
  Airframe by_hand = plain;
  by_hand.body_sections = {{0.0, plain.nose.length_m, std::nullopt, 0.1}};
  EXPECT_EQ(cd_at(nose, 0.3), cd_at(by_hand, 0.3));

  // The body tube stated at 0.2 for itself and its subcomponents: the fins and the lug state 0.
  const Airframe tube =
      Loaded(dir,
             ImportEdited(dir,
                          InsertAfter("<bodytube>",
                                      "<overridecd>0.2</overridecd>"
                                      "<overridesubcomponentscd>true</overridesubcomponentscd>"),
                          "t.ork"),
             "t.toml");
  ASSERT_EQ(tube.body_sections.size(), 1u);
  EXPECT_EQ(tube.body_sections[0].cd, 0.2);
  EXPECT_EQ(tube.fin_sets[0].cd, 0.0);
  ASSERT_FALSE(tube.protuberances.empty());
  for (const ProtuberanceParams& q : tube.protuberances) EXPECT_EQ(q.cd, 0.0);

  // The stage stated at 0.45 for everything in it (the older single flag): 0.45 at every Mach.
  const Airframe stage =
      Loaded(dir,
             ImportEdited(dir,
                          InsertAfter("<stage>",
                                      "<overridecd>0.45</overridecd>"
                                      "<overridesubcomponents>true</overridesubcomponents>"),
                          "s.ork"),
             "s.toml");
  for (double mach : {0.05, 0.3, 0.8, 1.2}) EXPECT_DOUBLE_EQ(cd_at(stage, mach), 0.45);
  for (const auto& [mach, cd] : stage.aero.cd_mach) EXPECT_DOUBLE_EQ(cd, 0.45) << mach;

  // The stage stated at 0.05 alone: added to the parts' estimate at every Mach.
  const Airframe added = Loaded(
      dir, ImportEdited(dir, InsertAfter("<stage>", "<overridecd>0.05</overridecd>"), "a.ork"),
      "a.toml");
  for (double mach : {0.1, 0.6}) EXPECT_NEAR(cd_at(added, mach), cd_at(plain, mach) + 0.05, 1e-12);

  // A finish of its own on the fins: their friction alone changes.
  const Airframe rough = Loaded(
      dir, ImportEdited(dir, InsertAfter("<trapezoidfinset>", "<finish>rough</finish>"), "r.ork"),
      "r.toml");
  EXPECT_EQ(rough.fin_sets[0].surface_roughness_m, 500e-6);
  EXPECT_GT(cd_at(rough, 0.3), cd_at(plain, 0.3));

  // An impossible override is refused, naming the part.
  for (const char* bad : {"nan", "-0.2", "1e9"}) {
    const std::string e = ErrorOf([&] {
      ImportEdited(dir,
                   InsertAfter("<nosecone>", std::string("<overridecd>") + bad + "</overridecd>"),
                   "bad.ork");
    });
    EXPECT_TRUE(Contains(e, "C_d override")) << e;
    EXPECT_TRUE(Contains(e, "nosecone \"")) << e;
  }
}

// Pods, boosters and tube fins change the rocket the SIL would fly: refused with the component's
// name, never left out with a note.
TEST(OrkImport, PodsAreRefusedNamingTheComponent) {
  ScratchDir dir;
  const std::string e = ErrorOf([&] {
    ImportEdited(
        dir,
        [](std::string& xml) {
          const size_t at = xml.find("<trapezoidfinset>");
          xml.insert(at, "<podset><name>Side pods</name><subcomponents/></podset>");
        },
        "pods.ork");
  });
  EXPECT_TRUE(Contains(e, "podset \"Side pods\": pods and boosters are not modelled")) << e;
}

TEST(OrkImport, MassPropertiesMatchOpenRocketsAtIgnition) {
  // OpenRocket's first datapoint: the rocket with its loaded motor. Stored to 3 significant
  // figures (0.5 % rounding); components are summed from materials here as there, the fins' and
  // shells' inertia approximated (see ork_import.cpp): 2 % on mass and CG, 10 % on inertia.
  for (const auto& [ork, sim] : {std::pair{kSimple, 1}, std::pair{kDual, 1}}) {
    SCOPED_TRACE(ork.filename().string());
    ScratchDir dir;
    const Airframe a = Imported(dir, ork, sim);
    const Vehicle v = BuildVehicle(a);
    const Series s = StoredSeries(ork, sim);
    EXPECT_NEAR(v.liftoff.mass, s.at("Mass", 0), 0.02 * s.at("Mass", 0));
    EXPECT_NEAR(v.liftoff.cg_m, s.at("CG location", 0), 0.02 * s.at("CG location", 0));
    const double it = s.at("Longitudinal moment of inertia", 0);
    std::printf(
        "  %s at ignition: mass %.4f vs %.3f kg, CG %.4f vs %.3f m, I_t %.4f vs %.3f kg m^2\n",
        ork.filename().c_str(), v.liftoff.mass, s.at("Mass", 0), v.liftoff.cg_m,
        s.at("CG location", 0), v.liftoff.inertia_transverse, it);
    EXPECT_NEAR(v.liftoff.inertia_transverse, it, 0.10 * it);
  }
}

// A cluster's motors and tubes sit off the axis: their offsets are in the roll inertia. Against
// OpenRocket's stored rotational moment of inertia at ignition and after burnout (3 figures):
// 10 % as for the transverse one (the shells' and fins' inertia approximated alike). The four-motor
// cluster is 8 % low at ignition (16 % without the offsets): the propellant is still flown on the
// axis (its 43 g at 14.8 mm would be 6 % of the total).
TEST(OrkImport, AClustersOffsetsAreInItsRollInertia) {
  const std::filesystem::path library = kData / "motors" / "RASAero_Motors.eng";
  for (const auto& [file, sim] :
       {std::pair{"clustered_motors.ork", 3}, std::pair{"airstart_timing.ork", 1},
        std::pair{"simple_model_rocket.ork", 3}}) {
    SCOPED_TRACE(file);
    ScratchDir dir;
    ImportOptions o;
    o.simulation = sim;
    o.motors = library;
    o.out = dir.path() / "a.toml";
    const ImportResult r = ImportOrk(kData / "openrocket" / file, o);
    dir.Write("a.toml", r.airframe_toml);
    if (!r.motor_file_text.empty())
      dir.Write(r.motor_file_path.filename().string(), r.motor_file_text);
    const Vehicle v = BuildVehicle(LoadAirframe(o.out));
    const Series s = StoredSeries(kData / "openrocket" / file, sim);
    const double ia0 = s.at("Rotational moment of inertia", 0);
    std::size_t end = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.at("Thrust", i) > 0.0) end = i + 1;
    const double ia1 = s.at("Rotational moment of inertia", end);
    const double ours1 = v.mass.Properties(v.total_impulse, v.exhaust_velocity).inertia_axial;
    std::printf("  %s roll inertia: at ignition %.3g vs %.3g, after burnout %.3g vs %.3g kg m^2\n",
                file, v.liftoff.inertia_axial, ia0, ours1, ia1);
    EXPECT_NEAR(v.liftoff.inertia_axial, ia0, 0.10 * ia0);
    EXPECT_NEAR(ours1, ia1, 0.10 * ia1);
  }
  // A motor mount off the axis would pitch the rocket with its thrust: refused, naming it.
  ScratchDir dir;
  const std::string e = ErrorOf([&] {
    ImportEdited(dir, InsertAfter("<innertube>", "<radialposition>0.01</radialposition>"),
                 "offaxis.ork");
  });
  EXPECT_TRUE(Contains(e, "a motor mount off the rocket's axis (radial position 0.01 m)")) << e;
}

TEST(OrkImport, BarrowmanCpMatchesOpenRocketsAtLowMach) {
  // OpenRocket's CP at Mach 0.1 and near-zero angle of attack (its body lift vanishes there and
  // the fins' Prandtl-Glauert factor is 0.995): the same Barrowman sums, to the stored 1 mm.
  for (const auto& [ork, sim] : {std::pair{kSimple, 5}, std::pair{kDual, 4}}) {
    SCOPED_TRACE(ork.filename().string());
    ScratchDir dir;
    const Airframe a = Imported(dir, ork, sim);
    const Series s = StoredSeries(ork, sim);
    std::size_t best = 0;
    double err = 1e9;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!(s.at("Vertical velocity", i) > 0.0) || std::isnan(s.at("CP location", i)) ||
          !(s.at("Angle of attack", i) < 0.01)) {
        continue;
      }
      const double e = std::abs(s.at("Mach number", i) - 0.1);
      if (e < err) err = e, best = i;
    }
    EXPECT_NEAR(Barrowman(a).cp_m, s.at("CP location", best), 0.0015);
  }
}

TEST(DragEstimate, WithinTenPercentOfOpenRocketsStoredCurves) {
  // At the Mach number, speed and Reynolds number of OpenRocket's own coasting datapoints
  // (rounded to 3 figures there), our implementation of the published method against its
  // figures. The bar: 10 % at Mach 0.3 (the simple rocket peaks at Mach 0.28).
  struct Case {
    std::filesystem::path ork;
    int sim;
    double mach;
  };
  for (const Case& c :
       {Case{kDual, 4, 0.3}, Case{kSimple, 5, 0.28}, Case{kDual, 4, 0.1}, Case{kDual, 3, 0.9}}) {
    SCOPED_TRACE(c.ork.filename().string() + " M " + std::to_string(c.mach));
    ScratchDir dir;
    const Airframe a = Imported(dir, c.ork, c.sim);
    const Series s = StoredSeries(c.ork, c.sim);
    std::size_t best = 0;
    double err = 1e9;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.at("Thrust", i) != 0.0 || !(s.at("Vertical velocity", i) > 0.0)) continue;
      const double e = std::abs(s.at("Mach number", i) - c.mach);
      if (e < err) err = e, best = i;
    }
    if (c.mach > 0.5 && err > 0.02) continue;  // no coasting point there (the J570W burns past it)
    ASSERT_LT(err, 0.02);
    const double v = s.at("Total velocity", best);
    const double nu = v * a.body.length_m / s.at("Reynolds number", best);
    const DragBreakdown d = EstimateDrag(a, s.at("Mach number", best), v, nu);
    const double ours = d.total(), theirs = s.at("Drag coefficient", best);
    std::printf(
        "  %s M %.3f: C_d %.4f (friction %.4f, pressure %.4f, base %.4f); OpenRocket %.3f "
        "(%.3f, %.3f, %.3f)\n",
        c.ork.filename().c_str(), s.at("Mach number", best), ours, d.friction, d.pressure, d.base,
        theirs, s.at("Friction drag coefficient", best), s.at("Pressure drag coefficient", best),
        s.at("Base drag coefficient", best));
    EXPECT_NEAR(ours, theirs, 0.10 * theirs);
  }
}

TEST(OrkImport, AFlightComputerConfiguredForAnotherMotorStillWaitsForApogee) {
  // The committed header's I59 figures (about 59 N for 8 s) on the H999N flight (about 1 kN
  // for 0.33 s), as `tvc-tune sim` flies it: the clipped accelerometer takes the I59's thrust,
  // the vertical filter's speed ran at 10 m/s against 190 at burnout, every barometer reading
  // was gated and the filter restarted keeping that speed: a false apogee, the drogue 0.74 s
  // after launch at 143 m (the true apogee 897 m at 12.2 s). The barometer's restart takes its
  // speed from the barometer: the drogue within the window around the true apogee.
  ScratchDir dir;
  std::string scenario;
  (void)Imported(dir, kDual, 4, &scenario);
  WorldArgs args;
  args.airframe = (dir.path() / NameOf("a", 4)).string();
  args.scenario = scenario;
  const World w = LoadWorld(args);
  fw::Config config = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  config.control_enabled = false;
  SilOptions options = MakeSilOptions(args, StopAt::kLanding);
  const Disturbances draw = SampleDisturbances(w.scenario, args.seed, 0);
  const FlightMetrics m = FlySil(w.airframe, config, draw, options).metrics;
  EXPECT_EQ(m.drogue, Deployment::kOnTime);
  EXPECT_NE(m.main, Deployment::kEarly);
  EXPECT_NE(m.main, Deployment::kMissed);
  EXPECT_FALSE(m.pyro_on_pad);
  EXPECT_GT(m.apogee_m, 850.0);  // no drogue opened in the climb
}

TEST(OrkImport, TheH242TDifferenceIsTheMotorCurve) {
  // OpenRocket's stored thrust for the H242T flight integrates to a larger impulse than our
  // motor file's H242T (ThrustCurve.org holds several H242T curves; OpenRocket picked another by
  // its digest): the apogee difference follows from the motor data, not the model.
  const Series s = StoredSeries(kDual, 2);
  double impulse = 0.0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    impulse +=
        0.5 * (s.at("Thrust", i) + s.at("Thrust", i - 1)) * (s.at("Time", i) - s.at("Time", i - 1));
  }
  ScratchDir dir;
  const Vehicle v = BuildVehicle(Imported(dir, kDual, 2));
  std::printf("  H242T impulse: OpenRocket %.1f N s, motor file %.1f N s\n", impulse,
              v.total_impulse);
  EXPECT_GT(impulse / v.total_impulse - 1.0, 0.03);
  // The five other motors of this design integrate to within 1 % of OpenRocket's.
  for (int sim : {1, 3, 4, 5, 6}) {
    const Series t = StoredSeries(kDual, sim);
    double i_or = 0.0;
    for (std::size_t i = 1; i < t.size(); ++i) {
      i_or += 0.5 * (t.at("Thrust", i) + t.at("Thrust", i - 1)) *
              (t.at("Time", i) - t.at("Time", i - 1));
    }
    ScratchDir d2;
    const Vehicle w = BuildVehicle(Imported(d2, kDual, sim));
    EXPECT_NEAR(w.total_impulse, i_or, 0.01 * i_or) << "simulation " << sim;
  }
}

TEST(OrkImport, BadFilesFailWithOneLine) {
  ScratchDir dir;
  ImportOptions o;
  o.out = dir.path() / "x.toml";
  const auto text = dir.Write("text.ork", "hello");
  EXPECT_TRUE(Contains(ErrorOf([&] { ImportOrk(text, o); }), "text.ork: neither a zip"));
  const auto xml = dir.Write("other.ork", "<?xml version='1.0'?><svg/>");
  EXPECT_TRUE(Contains(ErrorOf([&] { ImportOrk(xml, o); }), "no <openrocket> document"));
  const auto broken = dir.Write("broken.ork", "<?xml version='1.0'?><openrocket><rocket>");
  EXPECT_TRUE(Contains(ErrorOf([&] { ImportOrk(broken, o); }), "not well-formed XML"));
  o.simulation = 9;
  EXPECT_TRUE(Contains(ErrorOf([&] { ImportOrk(kSimple, o); }), "stores 5 simulations"));
}

// An archive of `bytes` (deflated) as rocket.ork.
void WriteZip(const std::filesystem::path& path, const std::string& bytes) {
  int error = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  ASSERT_NE(z, nullptr);
  zip_source_t* s = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
  ASSERT_GE(zip_file_add(z, "rocket.ork", s, ZIP_FL_OVERWRITE), 0);
  ASSERT_EQ(zip_close(z), 0);
}

// A small archive that inflates past the limit is refused before it is read whole; a count in
// the design that no rocket has ("1e53 fins", "1e9 rail buttons") is refused naming it.
TEST(OrkImport, HostileSizesAreRefusedWithinBoundedMemory) {
  ScratchDir dir;
  ImportOptions o;
  o.out = dir.path() / "x.toml";
  const auto bomb = dir.path() / "bomb.ork";
  WriteZip(bomb, std::string(std::size_t{80} << 20, ' '));  // 80 MiB of spaces, 80 kB deflated
  EXPECT_LT(std::filesystem::file_size(bomb), std::uintmax_t{1} << 20);
  const std::string e = ErrorOf([&] { ImportOrk(bomb, o); });
  EXPECT_TRUE(Contains(e, "bomb.ork: rocket.ork inflates to more than 32 MiB")) << e;

  for (const char* count : {"1e53", "-3", "2.5", "1000000000"}) {
    SCOPED_TRACE(count);
    const std::string fins = ErrorOf([&] {
      ImportEdited(
          dir,
          [&](std::string& xml) {
            const size_t i = xml.find("<fincount>") + 10;
            xml.replace(i, xml.find('<', i) - i, count);
          },
          "fins.ork");
    });
    EXPECT_TRUE(Contains(fins, std::string(": fincount ") + count + " is not a whole number in"))
        << fins;
  }
  const std::string lugs = ErrorOf([&] {
    ImportEdited(
        dir,
        [](std::string& xml) {
          const size_t i = xml.find("<launchlug>") + 11;
          xml.insert(i, "<instancecount>1e9</instancecount>");
        },
        "lugs.ork");
  });
  EXPECT_TRUE(Contains(lugs, "instancecount 1e9 is not a whole number in [1, 1000]")) << lugs;
}

// The peak resident memory (MiB) that `fn` adds and its wall time (s), run in a child process whose
// peak is reset first (Linux's clear_refs), and the message of the exception it threw.
struct Cost {
  double mib = -1.0, seconds = -1.0;
  std::string error;
};
Cost CostOf(const std::function<void()>& fn) {
  int out[2];
  if (pipe(out) != 0) return {};
  const pid_t child = fork();
  if (child == 0) {
    close(out[0]);
    std::ofstream("/proc/self/clear_refs") << "5";
    const auto status_kib = [](const char* key) {
      std::ifstream status("/proc/self/status");
      for (std::string line; std::getline(status, line);)
        if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::string(key).size()));
      return -1.0;
    };
    const double before = status_kib("VmRSS:");
    const auto t0 = std::chrono::steady_clock::now();
    std::string error;
    try {
      fn();
    } catch (const std::exception& e) {
      error = e.what();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double kib = status_kib("VmHWM:") - before;
    const std::string msg = std::to_string(kib / 1024.0) + " " + std::to_string(s) + " " + error;
    (void)!write(out[1], msg.data(), msg.size());
    _exit(0);
  }
  close(out[1]);
  std::string msg;
  char buf[4096];
  for (ssize_t n; (n = read(out[0], buf, sizeof buf)) > 0;) msg.append(buf, static_cast<size_t>(n));
  close(out[0]);
  waitpid(child, nullptr, 0);
  Cost c;
  std::istringstream in(msg);
  in >> c.mib >> c.seconds;
  std::getline(in >> std::ws, c.error);
  return c;
}

// Designs too large or too deep are refused before they are read, in bounded memory: a zip bomb,
// 10^5 components, a tree 40 deep, 2.1 million empty elements, a free-form fin of 2000 points and
// 1001 stored simulations. Each within 100 MiB (the figures are printed; time is for the record).
TEST(OrkImport, WideDeepAndLargeDesignsAreRefusedWithinBoundedMemory) {
  ScratchDir dir;
  ImportOptions o;
  o.out = dir.path() / "x.toml";
  const std::string head = "<?xml version='1.0'?><openrocket><rocket><name>R</name><subcomponents>";
  const std::string tail = "</subcomponents></rocket></openrocket>";
  std::string wide = head + "<stage><subcomponents>";
  for (int i = 0; i < 100000; ++i) wide += "<masscomponent><mass>0.001</mass></masscomponent>";
  wide += "</subcomponents></stage>" + tail;
  std::string deep = head;
  for (int i = 0; i < 40; ++i) deep += "<stage><subcomponents>";
  for (int i = 0; i < 40; ++i) deep += "</subcomponents></stage>";
  deep += tail;
  std::string many = head + "<stage><subcomponents><nosecone>";
  for (int i = 0; i < 2100000; ++i) many += "<x/>";
  many += "</nosecone></subcomponents></stage>" + tail;
  std::string points = ReadOrkXml(kSimple);
  {
    std::string fin = "<freeformfinset><name>Many</name><finpoints>";
    for (int i = 0; i < 2000; ++i) fin += "<point x='" + std::to_string(i * 1e-4) + "' y='0.01'/>";
    fin += "</finpoints></freeformfinset>";
    points.insert(points.find("<trapezoidfinset>"), fin);
  }
  std::string sims = ReadOrkXml(kSimple);
  {
    const size_t a = sims.find("<simulation ");
    const size_t b = sims.find("</simulation>", a) + 13;
    std::string one = sims.substr(a, b - a);
    const size_t d = one.find("<databranch");  // the stored rows: 1001 copies would pass 32 MiB
    one.erase(d, one.find("</databranch>") + 13 - d);
    std::string more;
    for (int i = 0; i < 1001; ++i) more += one;
    sims.replace(a, b - a, more);
  }
  const auto bomb = dir.path() / "bomb.ork";
  WriteZip(bomb, std::string(std::size_t{80} << 20, ' '));
  const struct {
    const char* what;
    std::function<void()> run;
    const char* error;
  } cases[] = {
      {"zip bomb (80 MiB)", [&] { ImportOrk(bomb, o); }, "inflates to more than 32 MiB"},
      {"10^5 components", [&] { ImportOrkBytes(wide, "wide.ork", o); },
       "wide.ork: more than 10000 components"},
      {"40 deep", [&] { ImportOrkBytes(deep, "deep.ork", o); }, ": nested more than 32 deep"},
      {"2.1e6 elements", [&] { ImportOrkBytes(many, "many.ork", o); },
       "many.ork: rocket.ork holds more than 1000000 XML elements"},
      {"2000 fin points", [&] { ImportOrkBytes(points, "points.ork", o); },
       "freeformfinset \"Many\": more than 1000 fin points"},
      {"1001 simulations", [&] { ImportOrkBytes(sims, "sims.ork", o); },
       "more than 1000 stored simulations"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const Cost cost = CostOf(c.run);
    std::printf("  %-18s refused in %.3f s, peak %.1f MiB: %s\n", c.what, cost.seconds, cost.mib,
                cost.error.c_str());
    EXPECT_TRUE(Contains(cost.error, c.error)) << cost.error;
    EXPECT_GT(cost.mib, 0.0);
#if !defined(__SANITIZE_ADDRESS__)  // AddressSanitizer's shadow and quarantine add their own
    EXPECT_LT(cost.mib, 100.0);
#endif
  }
}

}  // namespace
}  // namespace tvc::tuner

namespace tvc::tuner {
namespace {

const std::filesystem::path kLibrary = kData / "motors" / "RASAero_Motors.eng";

// One stored simulation of a shipped example, imported with OpenRocket's own motor library and
// flown passive as `tvc-tune sim --control off` flies it.
struct ExampleFlight {
  OrkSimulation stored;
  Vehicle vehicle;
  FlightMetrics flown;
  std::vector<std::string> unmapped;
  Airframe airframe;
  double ejection_s = -1.0;  // the ejection charge, from launch (-1: none)
};

ExampleFlight FlyExample(const std::filesystem::path& ork, int sim) {
  ScratchDir dir;
  ImportOptions o;
  o.simulation = sim;
  o.motors = kLibrary;
  o.out = dir.path() / "a.toml";
  const ImportResult r = ImportOrk(ork, o);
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
  const Disturbances draw = SampleDisturbances(w.scenario, args.seed, 0);
  ExampleFlight f{r.simulations.at(sim - 1), BuildVehicle(w.airframe),
                  FlySil(w.airframe, config, draw, MakeSilOptions(args, StopAt::kApogee)).metrics,
                  r.unmapped, w.airframe};
  if (w.scenario.recovery.ejection_delay_s)
    f.ejection_s = f.vehicle.burn_time + *w.scenario.recovery.ejection_delay_s;
  return f;
}

// Every stored simulation of OpenRocket's nine shipped examples but the pods design (refused,
// PodsAreRefused...): the imported rocket's mass without motor and its CG at ignition against
// OpenRocket's per-step rows (stored to 3 figures), the motors' mass, the drag coefficient at a
// coasting point, apogee and time to apogee against its results. The bars: 1 % on the rocket's
// mass, 3 % on the rest, for every design the SIL flies as OpenRocket does; each exception is
// asserted as what it is.
TEST(OrkImport, EveryShippedExampleMatchesOpenRocketsStoredFlights) {
  enum class Why {
    kNone,
    kMotorCurve,   // OpenRocket's curve of that name is another (TheH242TDifferenceIs...)
    kMotorData,    // the library's motor of that name is another motor (its mass differs)
    kAirStart,     // OpenRocket's AirStart extension starts the flight aloft
    kPayloadAway,  // the payload stage separates at the ejection charge, before apogee
  };
  struct Example {
    const char* file;
    std::vector<Why> sims;
  };
  using W = Why;
  const Example examples[] = {
      {"simple_model_rocket.ork", {W::kNone, W::kNone, W::kNone, W::kNone, W::kNone}},
      {"dual_parachute_deployment.ork",
       {W::kNone, W::kMotorCurve, W::kNone, W::kNone, W::kNone, W::kNone}},
      {"3d_printable_nose_cone_and_fins.ork",
       {W::kNone, W::kMotorData, W::kNone, W::kNone, W::kNone}},
      {"arc_payload_rocket.ork", {W::kMotorData}},
      {"airstart_timing.ork", {W::kNone, W::kNone, W::kNone, W::kNone, W::kNone}},
      {"clustered_motors.ork", {W::kNone, W::kNone, W::kNone, W::kNone, W::kNone}},
      {"deployable_payload.ork", {W::kNone, W::kNone, W::kPayloadAway, W::kNone, W::kNone}},
      {"simulation_extensions.ork", {W::kMotorData, W::kMotorData, W::kAirStart}},
  };
  std::printf(
      "  | design | sim | motors | rocket without motor | CG at ignition | motors at ignition | "
      "C_d coasting | apogee | time to apogee |\n");
  int within = 0, flown = 0;
  for (const Example& e : examples) {
    const std::filesystem::path ork = kData / "openrocket" / e.file;
    for (int sim = 1; sim <= static_cast<int>(e.sims.size()); ++sim) {
      SCOPED_TRACE(std::string(e.file) + " simulation " + std::to_string(sim));
      const Why why = e.sims[static_cast<std::size_t>(sim - 1)];
      const ExampleFlight f = FlyExample(ork, sim);
      const Series s = StoredSeries(ork, sim);
      const double motor0 = s.at("Motor mass", 0);
      const double dry0 = s.at("Mass", 0) - motor0, cg0 = s.at("CG location", 0);
      const double dry = f.vehicle.mass.rocket_mass;
      const double motor = f.vehicle.liftoff.mass - dry;
      // The coasting point nearest Mach 0.2 (or the fastest below it), where C_d is the geometry's.
      std::size_t c = 0;
      double err = 1e9;
      for (std::size_t i = 0; i < s.size(); ++i) {
        if (s.at("Thrust", i) != 0.0 || !(s.at("Vertical velocity", i) > 0.0)) continue;
        const double d = std::abs(s.at("Mach number", i) - 0.2);
        if (d < err) err = d, c = i;
      }
      const double v = s.at("Total velocity", c);
      const double nu = v * f.airframe.body.length_m / s.at("Reynolds number", c);
      const double cd = EstimateDrag(f.airframe, s.at("Mach number", c), v, nu).total();
      const double cd_or = s.at("Drag coefficient", c);
      const double da = f.flown.apogee_m / *f.stored.apogee_m - 1.0;
      const double dt = f.flown.t_apogee_s / *f.stored.time_to_apogee_s - 1.0;
      std::printf(
          "  | %s | %d | %s | %.3f / %.3f kg | %.3f / %.3f m | %.3f / %.3f kg | %.3f / %.3f at M "
          "%.2f | %.1f / %.1f m (%+.1f %%) | %.2f / %.2f s (%+.1f %%) |\n",
          e.file, sim, f.stored.motors.c_str(), dry, dry0, f.vehicle.liftoff.cg_m, cg0, motor,
          motor0, cd, cd_or, s.at("Mach number", c), f.flown.apogee_m, *f.stored.apogee_m, 100 * da,
          f.flown.t_apogee_s, *f.stored.time_to_apogee_s, 100 * dt);
      ++flown;
      EXPECT_NEAR(dry, dry0, 0.01 * dry0 + 0.001);  // + the stored figures' rounding
      switch (why) {
        case W::kNone:
          EXPECT_NEAR(motor, motor0, 0.03 * motor0);
          EXPECT_NEAR(f.vehicle.liftoff.cg_m, cg0, 0.03 * cg0);
          EXPECT_NEAR(cd, cd_or, 0.03 * cd_or);
          EXPECT_LT(std::abs(da), 0.03);
          EXPECT_LT(std::abs(dt), 0.03);
          within += std::abs(da) < 0.03 && std::abs(dt) < 0.03;
          break;
        case W::kMotorCurve:  // the motor's impulse differs: apogee off, the rocket the same
          EXPECT_GT(std::abs(da), 0.03);
          EXPECT_NEAR(motor, motor0, 0.03 * motor0);
          break;
        case W::kMotorData:  // another motor of that name: its mass differs by more than 3 %
          EXPECT_GT(std::abs(motor / motor0 - 1.0), 0.03);
          break;
        case W::kAirStart: {
          bool said = false;
          for (const std::string& u : f.unmapped) said = said || Contains(u, "AirStart");
          EXPECT_TRUE(said);
          EXPECT_GT(*f.stored.apogee_m, 1.1 * f.flown.apogee_m);
          break;
        }
        case W::kPayloadAway:  // the ejection charge fires before apogee and drops the booster
          EXPECT_LT(f.ejection_s, *f.stored.time_to_apogee_s);
          EXPECT_LT(std::abs(da), 0.03);
          break;
      }
    }
  }
  std::printf("  %d of %d stored simulations within 3 %% on apogee and time without exception\n",
              within, flown);
}

}  // namespace
}  // namespace tvc::tuner
