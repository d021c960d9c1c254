// Real flights as their teams give them: the power-on drag curve (flown while the motor burns),
// thrust-curve CSV motors with their stated masses, and one of RocketPy's documented real flights
// (data/realflights, docs/REALFLIGHTS.md) flown from its pre-flight inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io_test_util.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/core/thrust_curve.hpp"
#include "tvc/core/translational.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/formats/airframe_writer.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ScratchDir;

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const std::filesystem::path kFlights = std::filesystem::path(TVC_DATA_DIR) / "realflights";

// The default airframe's text with its motor named absolutely (to be written anywhere) and no
// aero.cd (each test gives its own drag).
std::string LoadAirframeText() {
  std::string t =
      testing::ReadText(std::filesystem::path(TVC_DATA_DIR) / "airframes" / "default.toml");
  t = testing::Replace(t, "\"../motors/", "\"" + std::string(TVC_DATA_DIR) + "/motors/");
  return testing::Replace(t, "cd = 0.45", "# cd");
}

// Passive (the gimbal held centred), to apogee, with the truth of every tick.
FlightRecord FlyPassive(const Airframe& a, const Scenario& s,
                        std::optional<SilTestHooks::FreeStart> start = std::nullopt) {
  fw::Config off = fw::DefaultConfig();
  off.control_enabled = false;
  SilOptions o;
  o.stop = StopAt::kApogee;
  o.record_truth = true;
  o.test.free_start = start;
  return FlySil(a, off, SampleDisturbances(s, 1, 0), o);
}

void ExpectSameTruth(const FlightRecord& a, const FlightRecord& b) {
  ASSERT_EQ(a.truth.size(), b.truth.size());
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(a.truth[i].p_W[k], b.truth[i].p_W[k]) << "tick " << i;
      ASSERT_EQ(a.truth[i].v_W[k], b.truth[i].v_W[k]) << "tick " << i;
    }
  }
  EXPECT_EQ(a.metrics.apogee_m, b.metrics.apogee_m);
  EXPECT_EQ(a.metrics.t_apogee_s, b.metrics.t_apogee_s);
}

// Cavour (PoliTo, EuRoC 2023): two RASAero curves, a Cesaroni L995's thrust points as CSV.
Airframe Cavour() { return LoadAirframe(kFlights / "cavour" / "airframe.toml"); }
Scenario CavourIsa() { return LoadScenario(kFlights / "cavour" / "scenario_isa.toml"); }

TEST(PowerOnDrag, EqualCurvesFlyBitForBitAsOneCurve) {
  Airframe one = Cavour();
  one.aero.cd_mach_power_on.clear();
  Airframe two = one;
  two.aero.cd_mach_power_on = two.aero.cd_mach;
  ExpectSameTruth(FlyPassive(one, CavourIsa()), FlyPassive(two, CavourIsa()));
}

// After burnout only the power-off curve acts: a free start past the burn flies the same bit for
// bit whatever the power-on curve; during the burn the power-on curve is the one flown.
TEST(PowerOnDrag, APowerOnCurveChangesOnlyTheBurnsDrag) {
  Airframe off_only = Cavour();
  off_only.aero.cd_mach_power_on.clear();
  Airframe doubled = off_only;
  doubled.aero.cd_mach_power_on = off_only.aero.cd_mach;
  for (auto& p : doubled.aero.cd_mach_power_on) p[1] *= 2.0;
  const double burn = BuildVehicle(off_only).burn_time;
  const SilTestHooks::FreeStart coasting{200.0, 0.05, 0.3, 0.0, burn + 0.5};
  ExpectSameTruth(FlyPassive(off_only, CavourIsa(), coasting),
                  FlyPassive(doubled, CavourIsa(), coasting));

  // Under thrust, 1 s into the burn at 150 m/s: the first tick's speed change differs by the
  // extra drag, Delta C_d q A / m over the tick (q and m change by < 1 % within it).
  const SilTestHooks::FreeStart burning{150.0, 0.0, 0.0, 0.0, 1.0};
  const FlightRecord a = FlyPassive(off_only, CavourIsa(), burning);
  const FlightRecord b = FlyPassive(doubled, CavourIsa(), burning);
  ASSERT_GE(a.truth.size(), 2u);
  const Vehicle v = BuildVehicle(off_only);
  const TruthRow& r0 = a.truth[0];
  const TruthRow& r1a = a.truth[1];
  const TruthRow& r1b = b.truth[1];
  const double dt = r1a.t_s - r0.t_s;
  const double speed = std::hypot(r0.v_W[0], r0.v_W[1], r0.v_W[2]);
  const double rho = Atmosphere(off_only.site.elevation_m + r0.p_W[2]).density;
  const double cd_off = v.cd * v.drag_curve.Ratio(r0.mach);
  const double expected = cd_off * 0.5 * rho * speed * speed * v.reference_area / r0.mass_kg * dt;
  const double seen = r1a.v_W[2] - r1b.v_W[2];  // the doubled curve slows it by one more C_d
  EXPECT_NEAR(seen, expected, 0.02 * expected);
  // And the whole flight: the burn's extra drag costs apogee.
  EXPECT_LT(FlyPassive(doubled, CavourIsa()).metrics.apogee_m,
            FlyPassive(off_only, CavourIsa()).metrics.apogee_m);
}

// The fit's point-mass model takes the same law: the power-on curve while the thrust is positive,
// the power-off one before ignition and after burnout, both multiples of the one fitted C_d.
TEST(PowerOnDrag, ThePointMassModelFliesThePowerOnCurveUnderThrustOnly) {
  Airframe a = Cavour();
  a.aero.cd_mach_power_on = a.aero.cd_mach;
  for (auto& p : a.aero.cd_mach_power_on) p[1] *= 1.5;
  const Vehicle v = BuildVehicle(a);
  const TranslationalModel on = v.Translational();
  TranslationalModel off = on;
  off.drag_curve_power_on = nullptr;
  const TranslationalParams<double> prm{v.cd, v.exhaust_velocity, 1.0, 0.0};
  const Vec3<double> p(0.0, 0.0, 500.0), vel(0.0, 0.0, 200.0), axis(0.0, 0.0, 1.0), calm(0, 0, 0);
  const double g = isa::Gravity(a.site.elevation_m + 500.0, false);
  for (const double t : {0.5, 2.0, v.burn_time + 0.1, v.burn_time + 5.0}) {
    const double a_on = TranslationalAccel(on, prm, t, p, vel, axis, calm).z();
    const double a_off = TranslationalAccel(off, prm, t, p, vel, axis, calm).z();
    if (t < v.burn_time) {
      // Drag deceleration (thrust and gravity taken out) 1.5 times the power-off one.
      std::size_t hint = 0;
      const MotorSample<double> m = MotorAt(v.curve, 1.0, t, hint);
      const double mass = v.mass.Mass(m.impulse, v.exhaust_velocity);
      const double drag_off = m.thrust / mass - g - a_off;
      const double drag_on = m.thrust / mass - g - a_on;
      EXPECT_NEAR(drag_on / drag_off, 1.5, 1e-9) << t;
    } else {
      EXPECT_EQ(a_on, a_off) << t;
    }
  }
}

TEST(PowerOnDrag, KeysAreCheckedAndRoundTrip) {
  ScratchDir dir;
  const std::string base = LoadAirframeText();
  const auto with = [&](const std::string& aero) {
    std::string t = base;
    t.replace(t.find("[aero]"), 6, "[aero]\n" + aero);
    return t;
  };
  // A power-on curve needs a power-off curve beside it.
  const std::string e = ErrorOf([&] {
    LoadAirframe(dir.Write("a.toml", with("cd_mach_power_on = [[0.1, 0.5], [0.5, 0.6]]")));
  });
  EXPECT_TRUE(Contains(e, "aero.cd_mach_power_on")) << e;
  EXPECT_TRUE(Contains(e, "power-off curve")) << e;
  dir.Write("on.csv", "Mach,Cd\n0.1,0.5\n0.05,0.6\n");
  const std::string f = ErrorOf([&] {
    LoadAirframe(dir.Write("b.toml", with("cd_mach = [[0.1, 0.4], [0.5, 0.5]]\n"
                                          "cd_mach_power_on_file = \"on.csv\"")));
  });
  EXPECT_TRUE(Contains(f, "aero.cd_mach_power_on_file")) << f;
  EXPECT_TRUE(Contains(f, "point 2")) << f;
  // Given both ways and scaled: read, multiplied by cd_scale, written back inline.
  dir.Write("on2.csv", "0.1,0.5\n0.5,0.7\n");
  const Airframe a = LoadAirframe(dir.Write("c.toml", with("cd_mach = [[0.1, 0.4], [0.5, 0.5]]\n"
                                                           "cd_mach_power_on_file = \"on2.csv\"\n"
                                                           "cd_scale = 2.0")));
  ASSERT_EQ(a.aero.cd_mach_power_on.size(), 2u);
  EXPECT_DOUBLE_EQ(a.aero.cd_mach_power_on[1][1], 1.4);
  const Vehicle v = BuildVehicle(a);
  EXPECT_DOUBLE_EQ(v.cd * v.drag_curve_power_on.Ratio(0.5), 1.4);
  EXPECT_DOUBLE_EQ(v.cd * v.drag_curve.Ratio(0.5), 1.0);
  const std::string text = AirframeToml(a);
  const Airframe b = LoadAirframe(dir.Write("d.toml", text));
  EXPECT_EQ(b.aero.cd_mach_power_on, a.aero.cd_mach_power_on);
  EXPECT_EQ(AirframeToml(b), text);
}

TEST(ThrustCsv, ReadsRocketPysFiles) {
  // hedy's: a header line of names, thrust from t = 0.
  const MotorData h = LoadMotorFile(kFlights / "hedy" / "hedy_thrust_euroc_launch.csv");
  ASSERT_EQ(h.time_s.size(), 11u);
  EXPECT_EQ(h.time_s.front(), 0.0);
  EXPECT_EQ(h.thrust_n.front(), 1060.0);
  EXPECT_EQ(h.thrust_n.back(), 0.0);
  EXPECT_EQ(h.designation, "hedy_thrust_euroc_launch");
  // A curve that starts later gets (0, 0) before it, as a RASP file does.
  const MotorData m = ParseThrustCsv("# test stand\n0.1,50\n0.2;80\n0.5\t0\n", "m.csv");
  ASSERT_EQ(m.time_s.size(), 4u);
  EXPECT_EQ(m.time_s[0], 0.0);
  EXPECT_EQ(m.thrust_n[0], 0.0);
  EXPECT_EQ(m.thrust_n[2], 80.0);
}

TEST(ThrustCsv, BadRowsAreNamedByFileAndLine) {
  const auto err = [](const std::string& text) {
    return ErrorOf([&] { ParseThrustCsv(text, "s.csv"); });
  };
  EXPECT_TRUE(Contains(err("time,thrust\n0,10\n0.1,abc\n"), "s.csv:3: expected two numbers"));
  EXPECT_TRUE(Contains(err("0,10\n0.2,20\n0.1,5\n"), "s.csv:3: time 0.1 s must be above"));
  EXPECT_TRUE(Contains(err("0,10\n0.2,-1\n"), "s.csv:2: thrust must not be negative"));
  EXPECT_TRUE(Contains(err("-0.1,10\n0.2,1\n"), "s.csv:1: time must not be negative"));
  EXPECT_TRUE(Contains(err("0,10\n"), "at least 2 points"));
  EXPECT_TRUE(Contains(err("0,0\n1,0\n"), "never rises above zero"));
  EXPECT_TRUE(Contains(err("0,1,2\n1,2,3\n"), "s.csv:2: expected two numbers"));
  EXPECT_TRUE(Contains(err("0,10\n1,nan\n"), "s.csv:2: expected two numbers"));
}

TEST(ThrustCsv, TheBurnTimeCutsTheCurveAsRocketPysDoes) {
  // 0-1 s at 100 N, down to 0 at 2 s; cut at 1.5 s: the thrust there 50 N, none after.
  const MotorData raw = ParseThrustCsv("0,100\n1,100\n2,0\n", "c.csv");
  ThrustCsvFigures f;
  f.propellant_mass_kg = 0.1;
  f.length_m = 0.3;
  f.diameter_m = 0.05;
  f.burn_time_s = 1.5;
  const MotorData m = ThrustCsvMotor(raw, f);
  ASSERT_EQ(m.time_s.size(), 3u);
  EXPECT_DOUBLE_EQ(m.time_s.back(), 1.5);
  EXPECT_DOUBLE_EQ(m.thrust_n.back(), 50.0);
  const ThrustCurve c(m.time_s, m.thrust_n);
  EXPECT_DOUBLE_EQ(c.total_impulse(), 100.0 + 0.5 * (100.0 + 50.0) * 0.5);
  EXPECT_EQ(m.loaded_kg, m.propellant_kg);  // dry mass 0: the casing in the rocket's mass
  f.burn_time_s = 2.5;
  EXPECT_TRUE(Contains(ErrorOf([&] { ThrustCsvMotor(raw, f); }), "must lie in (0,"));
}

TEST(ThrustCsv, TheAirframeStatesTheMasses) {
  ScratchDir dir;
  dir.Write("t.csv", "time,thrust\n0,0\n0.1,80\n1.0,60\n1.2,0\n");
  std::string text = LoadAirframeText();
  const auto motor_table = [&](const std::string& keys) {
    std::string t = text;
    const auto at = t.find("[motor]");
    const auto end = t.find("\n[", at + 1);
    return t.substr(0, at) + "[motor]\nfile = \"t.csv\"\nposition_m = 1.45\n" + keys + "\n" +
           t.substr(end + 1);
  };
  const std::string e = ErrorOf([&] {
    LoadAirframe(dir.Write("a.toml", motor_table("length_m = 0.2\ncasing_radius_m = 0.019")));
  });
  EXPECT_TRUE(Contains(e, "motor.propellant_mass_kg")) << e;
  EXPECT_TRUE(Contains(e, "states no masses")) << e;
  const Airframe a = LoadAirframe(dir.Write(
      "b.toml", motor_table("propellant_mass_kg = 0.06\ndry_mass_kg = 0.04\nlength_m = 0.2\n"
                            "casing_radius_m = 0.019\nburn_time_s = 1.1\ncg_from_nozzle_m = 0.1")));
  EXPECT_DOUBLE_EQ(a.motor_data.propellant_kg, 0.06);
  EXPECT_DOUBLE_EQ(a.motor_data.loaded_kg, 0.10);
  EXPECT_DOUBLE_EQ(a.motor_data.length_m, 0.2);
  EXPECT_DOUBLE_EQ(a.motor_data.diameter_m, 0.038);
  EXPECT_DOUBLE_EQ(a.motor_data.time_s.back(), 1.1);
  EXPECT_NEAR(a.motor_data.thrust_n.back(), 30.0, 1e-12);
  EXPECT_NEAR(BuildVehicle(a).liftoff.mass - a.mass.mass_kg, 0.10, 1e-12);
  // Written back with its keys, the same motor.
  Airframe named = a;
  named.motor.file = (dir.path() / "t.csv").string();
  const std::string written = AirframeToml(named);
  const Airframe b = LoadAirframe(dir.Write("c.toml", written));
  EXPECT_EQ(b.motor_data.time_s, a.motor_data.time_s);
  EXPECT_EQ(b.motor_data.loaded_kg, a.motor_data.loaded_kg);
  EXPECT_EQ(AirframeToml(b), written);
  // The mass keys belong to a CSV motor only.
  const std::string g = ErrorOf([&] {
    std::string t = text;
    t.replace(t.find("[motor]"), 7, "[motor]\npropellant_mass_kg = 0.1");
    LoadAirframe(dir.Write("d.toml", t));
  });
  EXPECT_TRUE(Contains(g, "motor.propellant_mass_kg")) << g;
  EXPECT_TRUE(Contains(g, "only with a thrust-curve CSV motor")) << g;
}

// Cavour (PoliTo Rocket Team, EuRoC 2023; measured apogee 2789 m AGL, the team's altimeter) from
// its pre-flight inputs only, on its launch day's ERA5 column: within two sigma of the measured,
// sigma the root sum square of what the inputs' stated uncertainty moves the apogee by (the
// RASAero C_d +-10 %, the motor's total impulse +-3 %, each flown here) and the altimeter's 1 %.
TEST(RealFlights, CavourFromItsPreFlightInputsOnItsLaunchDay) {
  const Airframe a = Cavour();
  const Scenario day = LoadScenario(kFlights / "cavour" / "scenario.toml");
  const double measured = 2789.0;
  const double h = FlyPassive(a, day).metrics.apogee_m;
  Airframe draggy = a;
  draggy.aero.cd *= 1.10;  // both curves are multiples of it
  Airframe strong = a;
  for (double& f : strong.motor_data.thrust_n) f *= 1.03;
  const double d_cd = FlyPassive(draggy, day).metrics.apogee_m - h;
  const double d_impulse = FlyPassive(strong, day).metrics.apogee_m - h;
  EXPECT_LT(d_cd, 0.0);
  EXPECT_GT(d_impulse, 0.0);
  const double sigma =
      std::sqrt(d_cd * d_cd + d_impulse * d_impulse + (0.01 * measured) * (0.01 * measured));
  EXPECT_NEAR(h, measured, 2.0 * sigma) << "sigma " << sigma << " m";
  // The day's air is not the ISA's: a warm October afternoon (296 K at the pad against ISA's
  // 287 K) is thinner, and the flight goes higher than on ISA with the same surface wind.
  EXPECT_GT(h, FlyPassive(a, CavourIsa()).metrics.apogee_m);
}

// A liquid engine's tanks empty at constant flows (motor.constant_mass_flow): half way through the
// burn half the propellant is gone, whatever the thrust did; burnt with the impulse instead, a
// thrust falling over the burn (hedy's) has burnt more than half by then.
TEST(ThrustCsv, AConstantMassFlowBurnsThePropellantEvenly) {
  Airframe liquid = LoadAirframe(kFlights / "hedy" / "airframe.toml");
  ASSERT_TRUE(liquid.motor.constant_mass_flow);
  Airframe solid = liquid;
  solid.motor.constant_mass_flow = false;
  const Vehicle v = BuildVehicle(liquid);
  const double dry =
      liquid.mass.mass_kg + (liquid.motor_data.loaded_kg - liquid.motor_data.propellant_kg);
  const double m_p = liquid.motor_data.propellant_kg;
  const Scenario calm = LoadScenario(kFlights / "hedy" / "scenario_isa.toml");
  const FlightRecord a = FlyPassive(liquid, calm);
  const FlightRecord b = FlyPassive(solid, calm);
  bool checked = false;
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    const double t = a.truth[i].t_s - v.ignition_time_s;
    if (t < 0.5 * v.burn_time) continue;
    const double expected = dry + m_p * (1.0 - t / v.burn_time);
    EXPECT_NEAR(a.truth[i].mass_kg, expected, 1e-9 * expected);
    EXPECT_LT(b.truth[i].mass_kg, a.truth[i].mass_kg);
    checked = true;
    break;
  }
  EXPECT_TRUE(checked);
  // The point-mass model burns it the same way.
  const TranslationalModel model = v.Translational();
  const double t_half = 0.5 * v.burn_time;
  EXPECT_NEAR(model.mass.Mass(model.mass.DepletionImpulse(t_half, 0.0, 1.0), v.exhaust_velocity),
              dry + 0.5 * m_p, 1e-9);
}

// Every real flight's airframe loads and writes back as the same rocket (its power-on curve and
// CSV motor included), flown bit for bit the same to apogee.
TEST(RealFlights, EveryAirframeLoadsBackAsTheSameRocket) {
  ScratchDir dir;
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kFlights)) {
    const std::filesystem::path file = entry.path() / "airframe.toml";
    if (!std::filesystem::exists(file)) continue;
    const std::string what = entry.path().filename().string();
    Airframe a = LoadAirframe(file);
    a.motor.file = (entry.path() / a.motor.file).string();
    const std::string text = AirframeToml(a);
    const Airframe b = LoadAirframe(dir.Write(what + ".toml", text));
    EXPECT_EQ(AirframeToml(b), text) << what;
    const Scenario s = LoadScenario(entry.path() / "scenario_isa.toml");
    EXPECT_EQ(FlyPassive(a, s).metrics.apogee_m, FlyPassive(b, s).metrics.apogee_m) << what;
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

}  // namespace
}  // namespace tvc::tuner
