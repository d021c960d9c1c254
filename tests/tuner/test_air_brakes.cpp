// Passive, scheduled air brakes (the airframe's [air_brakes], core air_brakes.hpp): the schedule
// and C_d grid as read, their drag in the 6-DoF model and the fit's point-mass model as RocketPy
// combines it, camoes's brakes (data/realflights/camoes) against their expected effect, and the
// keys' errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io_test_util.hpp"
#include "tvc/core/air_brakes.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/core/translational.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/formats/airframe_writer.hpp"
#include "tvc/tuner/formats/config_files.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ScratchDir;

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const std::filesystem::path kCamoes =
    std::filesystem::path(TVC_DATA_DIR) / "realflights" / "camoes";

Airframe Camoes() { return LoadAirframe(kCamoes / "airframe.toml"); }
Scenario CamoesIsa() { return LoadScenario(kCamoes / "scenario_isa.toml"); }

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

// A 2 x 2 grid: C_b = 0.5 + 0.4 level + 0.1 Mach on deployment {0, 1} x Mach {0.2, 1.0}.
const std::vector<std::array<double, 3>> kGrid = {
    {1.0, 1.0, 1.0}, {0.0, 0.2, 0.52}, {1.0, 0.2, 0.92}, {0.0, 1.0, 0.6}};

TEST(AirBrakes, TheScheduleIsPiecewiseLinearWithStepsAndHeldEnds) {
  const AirBrakes b(kGrid, {{2.0, 0.0}, {2.0, 1.0}, {4.0, 1.0}, {6.0, 0.5}, {6.0, 0.0}}, 1.0,
                    false);
  EXPECT_EQ(b.Deployment(0.0), 0.0);   // held before the first point
  EXPECT_EQ(b.Deployment(1.99), 0.0);  // before the step
  EXPECT_EQ(b.Deployment(2.0), 1.0);   // at a step: its second level
  EXPECT_EQ(b.Deployment(3.0), 1.0);
  EXPECT_DOUBLE_EQ(b.Deployment(5.0), 0.75);
  EXPECT_NEAR(b.Deployment(5.999), 0.5, 1e-3);
  EXPECT_EQ(b.Deployment(6.0), 0.0);
  EXPECT_EQ(b.Deployment(60.0), 0.0);
}

TEST(AirBrakes, TheGridIsBilinearAndHeldAtItsEdges) {
  const AirBrakes b(kGrid, {{0.0, 1.0}}, 1.0, false);
  const auto plane = [](double level, double mach) { return 0.5 + 0.4 * level + 0.1 * mach; };
  for (const double level : {0.0, 0.3, 1.0}) {
    for (const double mach : {0.2, 0.55, 1.0}) {
      EXPECT_NEAR(b.Coefficient(level, mach), plane(level, mach), 1e-12) << level << " " << mach;
    }
  }
  EXPECT_NEAR(b.Coefficient(0.5, 0.05), plane(0.5, 0.2), 1e-12);  // below the lowest Mach
  EXPECT_NEAR(b.Coefficient(0.5, 2.0), plane(0.5, 1.0), 1e-12);   // above the highest
}

// RocketPy's law: retracted (level 0) the rocket's C_d stands; deployed, the brakes' C_d on the
// rocket's area (times A_b / A) is added, or replaces it with override_rocket_drag.
TEST(AirBrakes, DeployedTheyAddToOrReplaceTheRocketsDrag) {
  const std::vector<std::array<double, 2>> half_from_1s = {{1.0, 0.0}, {1.0, 0.5}};
  const AirBrakes added(kGrid, half_from_1s, 0.25, false);
  const AirBrakes replaced(kGrid, half_from_1s, 0.25, true);
  const double cb = 0.5 + 0.4 * 0.5 + 0.1 * 0.6;
  EXPECT_EQ(added.DragCoefficient(0.4, 0.5, 0.6, 1.0), 0.4);
  EXPECT_EQ(replaced.DragCoefficient(0.4, 0.5, 0.6, 1.0), 0.4);
  EXPECT_NEAR(added.DragCoefficient(0.4, 2.0, 0.6, 1.0), 0.4 + 0.25 * cb, 1e-12);
  EXPECT_NEAR(replaced.DragCoefficient(0.4, 2.0, 0.6, 1.0), 0.25 * cb, 1e-12);
  EXPECT_NEAR(replaced.DragCoefficient(0.4, 2.0, 0.6, 1.2), 1.2 * 0.25 * cb, 1e-12);
}

// Brakes that never deploy (a schedule of zeros) fly the same bit for bit as none: the rocket's
// drag is left untouched, as for every airframe without [air_brakes].
TEST(AirBrakes, RetractedBrakesFlyBitForBitAsNone) {
  Airframe none = Camoes();
  none.air_brakes = {};
  Airframe retracted = Camoes();
  for (auto& p : retracted.air_brakes.schedule) p[1] = 0.0;
  const FlightRecord a = FlyPassive(none, CamoesIsa());
  const FlightRecord b = FlyPassive(retracted, CamoesIsa());
  ASSERT_EQ(a.truth.size(), b.truth.size());
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.truth[i].p_W[k], b.truth[i].p_W[k]) << "tick " << i;
  }
  EXPECT_EQ(a.metrics.apogee_m, b.metrics.apogee_m);
}

// camoes's brakes, fully out 6 s after ignition (the schedule's 1 from 3.8 s to 11.4 s), at
// 200 m/s straight up: the first tick's speed change exceeds the brakeless one's by
// (C_b A_b / A - C_d) q A / m over the tick (override: the brakes' C_d replaces the rocket's; q
// and m change by well under 1 % within the tick). The whole flight: lower, as RocketPy has it.
TEST(AirBrakes, CamoesBrakesSlowItByTheirDragCoefficient) {
  const Airframe with = Camoes();
  ASSERT_FALSE(with.air_brakes.cd.empty());
  ASSERT_TRUE(with.air_brakes.override_rocket_drag);
  Airframe without = with;
  without.air_brakes = {};
  const SilTestHooks::FreeStart deployed{200.0, 0.0, 0.0, 0.0, 6.0};
  const FlightRecord a = FlyPassive(without, CamoesIsa(), deployed);
  const FlightRecord b = FlyPassive(with, CamoesIsa(), deployed);
  ASSERT_GE(a.truth.size(), 2u);
  const Vehicle v = BuildVehicle(with);
  const TruthRow& r0 = a.truth[0];
  const double dt = a.truth[1].t_s - r0.t_s;
  const double speed = std::hypot(r0.v_W[0], r0.v_W[1], r0.v_W[2]);
  const double rho = Atmosphere(with.site.elevation_m + r0.p_W[2]).density;
  ASSERT_EQ(v.air_brakes.Deployment(6.0), 1.0);
  const double cd_rocket = v.cd * v.drag_curve.Ratio(r0.mach);
  const double cd_brakes = v.air_brakes.Coefficient(1.0, r0.mach) * v.air_brakes.area_ratio();
  EXPECT_GT(cd_brakes, cd_rocket);
  const double expected =
      (cd_brakes - cd_rocket) * 0.5 * rho * speed * speed * v.reference_area / r0.mass_kg * dt;
  const double seen = a.truth[1].v_W[2] - b.truth[1].v_W[2];
  EXPECT_NEAR(seen, expected, 0.02 * expected);
  EXPECT_LT(FlyPassive(with, CamoesIsa()).metrics.apogee_m,
            FlyPassive(without, CamoesIsa()).metrics.apogee_m);
}

// The fit's point-mass model takes the same law, its brakes' C_d scaled with the fitted C_d.
TEST(AirBrakes, ThePointMassModelFliesTheBrakes) {
  const Airframe a = Camoes();
  const Vehicle v = BuildVehicle(a);
  const TranslationalModel with = v.Translational();
  ASSERT_NE(with.air_brakes, nullptr);
  TranslationalModel without = with;
  without.air_brakes = nullptr;
  const Vec3<double> p(0.0, 0.0, 500.0), vel(0.0, 0.0, 200.0), axis(0.0, 0.0, 1.0), calm(0, 0, 0);
  const double mach = 200.0 / SpeedOfSound(a.site.elevation_m + 500.0);
  const double rho = AirDensity(a.site.elevation_m + 500.0);
  for (const double scale : {1.0, 1.3}) {
    const TranslationalParams<double> prm{scale * v.cd, v.exhaust_velocity, 1.0, 0.0};
    for (const double t : {2.0, 6.0, 25.0}) {
      const double a_with = TranslationalAccel(with, prm, t, p, vel, axis, calm).z();
      const double a_without = TranslationalAccel(without, prm, t, p, vel, axis, calm).z();
      const double level = v.air_brakes.Deployment(t);
      if (!(level > 0.0)) {
        EXPECT_EQ(a_with, a_without) << t;
        continue;
      }
      std::size_t hint = 0;
      const MotorSample<double> m = MotorAt(v.curve, 1.0, t, hint);
      const double mass = v.mass.Mass(m.impulse, v.exhaust_velocity);
      const double cd_rocket = prm.cd * v.drag_curve.Ratio(mach);
      const double cd_brakes =
          scale * v.air_brakes.Coefficient(level, mach) * v.air_brakes.area_ratio();
      const double expected =
          (cd_brakes - cd_rocket) * 0.5 * rho * 200.0 * 200.0 * v.reference_area / mass;
      EXPECT_NEAR(a_without - a_with, expected, 1e-9 * std::abs(expected)) << t;
    }
  }
}

TEST(AirBrakes, KeysAreCheckedAndRoundTrip) {
  ScratchDir dir;
  std::string base =
      testing::ReadText(std::filesystem::path(TVC_DATA_DIR) / "airframes" / "default.toml");
  base = testing::Replace(base, "\"../motors/", "\"" + std::string(TVC_DATA_DIR) + "/motors/");
  const std::string grid = "cd = [[0, 0.1, 0.5], [1, 0.1, 0.9], [0, 0.8, 0.6], [1, 0.8, 1.0]]\n";
  const std::string schedule = "schedule = [[1.0, 0], [1.0, 1], [3.0, 0.5]]\n";
  int n = 0;
  const auto error = [&](const std::string& brakes) {
    const std::string name = "e" + std::to_string(++n) + ".toml";
    return ErrorOf([&] { LoadAirframe(dir.Write(name, base + "\n[air_brakes]\n" + brakes)); });
  };
  const auto expect = [&](const std::string& e, const std::string& key, const std::string& what) {
    EXPECT_TRUE(Contains(e, key)) << e;
    EXPECT_TRUE(Contains(e, what)) << e;
    EXPECT_TRUE(Contains(e, ".toml")) << e;  // the file is named
  };
  expect(error(schedule), "air_brakes.schedule", "needs air_brakes.cd");
  expect(error(grid), "air_brakes.cd", "needs air_brakes.schedule");
  expect(error("override_rocket_drag = true\n"), "air_brakes.override_rocket_drag", "needs");
  expect(error("cd = [[0, 0.1, 0.5], [1, 0.1, 0.9], [0, 0.8, 0.6]]\n" + schedule), "air_brakes.cd",
         "not a full grid");
  expect(
      error("cd = [[0, 0.1, 0.5], [1.5, 0.1, 0.9], [0, 0.8, 0.6], [1.5, 0.8, 1.0]]\n" + schedule),
      "air_brakes.cd", "row 2: deployment must be in [0, 1]");
  expect(error("cd = [[0, 0.1, 0.5], [1, 0.1, 0.9], [0, 0.8, -0.6], [1, 0.8, 1.0]]\n" + schedule),
         "air_brakes.cd", "row 3: C_d must be positive");
  expect(error("cd = [[0, 0.1, 0.5], [1, 0.1], [0, 0.8, 0.6], [1, 0.8, 1.0]]\n" + schedule),
         "air_brakes.cd", "row 2: expected [deployment, Mach, C_d]");
  expect(error(grid + "schedule = [[1.0, 0], [3.0, 1.2]]\n"), "air_brakes.schedule",
         "point 2: deployment must be in [0, 1]");
  expect(error(grid + "schedule = [[3.0, 0], [1.0, 1]]\n"), "air_brakes.schedule",
         "point 2: times must not decrease");
  expect(error(grid + "schedule = [[1.0, 0], [1.0, 1], [1.0, 0.5]]\n"), "air_brakes.schedule",
         "point 3: a time may be given at most twice");
  expect(error(grid + schedule + "reference_area_m2 = -1\n"), "air_brakes.reference_area_m2", "");

  // Read, then written back the same; the brakes' own area sets A_b / A.
  const Airframe a =
      LoadAirframe(dir.Write("ok.toml", base + "\n[air_brakes]\n" + grid + schedule +
                                            "reference_area_m2 = 0.002\noverride_rocket_drag = "
                                            "true\n"));
  ASSERT_EQ(a.air_brakes.cd.size(), 4u);
  ASSERT_EQ(a.air_brakes.schedule.size(), 3u);
  EXPECT_TRUE(a.air_brakes.override_rocket_drag);
  const Vehicle v = BuildVehicle(a);
  EXPECT_DOUBLE_EQ(v.air_brakes.area_ratio(), 0.002 / v.reference_area);
  EXPECT_EQ(v.air_brakes.Deployment(2.0), 0.75);
  const std::string text = AirframeToml(a);
  const Airframe b = LoadAirframe(dir.Write("back.toml", text));
  EXPECT_EQ(b.air_brakes.cd, a.air_brakes.cd);
  EXPECT_EQ(b.air_brakes.schedule, a.air_brakes.schedule);
  EXPECT_EQ(b.air_brakes.reference_area_m2, a.air_brakes.reference_area_m2);
  EXPECT_EQ(AirframeToml(b), text);
  // Without [air_brakes] nothing is written for them.
  EXPECT_FALSE(Contains(AirframeToml(LoadAirframe(dir.Write("none.toml", base))), "air_brakes"));
}

}  // namespace
}  // namespace tvc::tuner
