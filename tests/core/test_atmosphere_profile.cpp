// Tests of the launch day's atmosphere (atmosphere_profile.hpp): the table form against hand
// values, the interpolant's properties, its errors, its wind added to the drawn one, and a flight
// in a profile equal to the ISA against the ISA's flight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core_test_util.hpp"
#include "tvc/core/atmosphere.hpp"
#include "tvc/core/atmosphere_profile.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/rocket_sim.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/core/wind.hpp"

namespace tvc {
namespace {

constexpr double kExact = 1e-12;  // relative: closed forms in double precision

const std::vector<std::vector<double>> kRows = {
    // height, T, p, wind speed, from
    {0.0, 290.0, 100000.0, 4.0, 90.0},      // an east wind: the air moves west
    {500.0, 287.0, 94300.0, 8.0, 180.0},    // a south wind: the air moves north
    {1500.0, 279.0, 83800.0, 12.0, 270.0},  // a west wind: the air moves east
    {3000.0, 270.0, 70000.0, 6.0, 0.0},     // a north wind: the air moves south
};

TEST(AtmosphereProfile, TableFormAtItsLevelsIsTheTable) {
  const AtmosphereProfile p = AtmosphereProfile::FromRows(kRows, "test");
  EXPECT_EQ(p.datum(), AtmosphereProfile::Datum::kPad);
  EXPECT_EQ(p.Offset(123.0), 0.0);
  const double east[] = {-4.0, 0.0, 12.0, 0.0}, north[] = {0.0, 8.0, 0.0, -6.0};
  for (std::size_t i = 0; i < kRows.size(); ++i) {
    const double h = kRows[i][0], t = kRows[i][1], pa = kRows[i][2];
    const AtmosphereState<double> s = p.At(h);
    EXPECT_NEAR(s.temperature, t, kExact * t) << i;
    EXPECT_NEAR(s.pressure, pa, 1e-12 * pa) << i;
    EXPECT_NEAR(s.density, pa / (287.05287 * t), 1e-12 * s.density) << i;
    EXPECT_NEAR(s.speed_of_sound, std::sqrt(1.4 * 287.05287 * t), kExact * 400.0) << i;
    const Eigen::Vector3d w = p.Wind(h);
    EXPECT_NEAR(w.x(), east[i], 1e-12) << i;
    EXPECT_NEAR(w.y(), north[i], 1e-12) << i;
    EXPECT_EQ(w.z(), 0.0);
  }
}

TEST(AtmosphereProfile, BetweenLevelsMonotoneAndLinearDataExact) {
  const AtmosphereProfile p = AtmosphereProfile::FromRows(kRows, "test");
  // Between two levels every quantity lies between their values (no overshoot): T falls, ln p
  // falls, the winds turn. A sample every 10 m.
  for (std::size_t i = 0; i + 1 < kRows.size(); ++i) {
    for (double h = kRows[i][0]; h <= kRows[i + 1][0]; h += 10.0) {
      const AtmosphereState<double> s = p.At(h);
      const double t_lo = std::min(kRows[i][1], kRows[i + 1][1]);
      const double t_hi = std::max(kRows[i][1], kRows[i + 1][1]);
      EXPECT_GE(s.temperature, t_lo - 1e-9);
      EXPECT_LE(s.temperature, t_hi + 1e-9);
      EXPECT_LE(s.pressure, kRows[i][2] * (1.0 + 1e-12));
      EXPECT_GE(s.pressure, kRows[i + 1][2] * (1.0 - 1e-12));
    }
  }
  // Linear data: T linear in height, the pressure exponential (ln p linear), a steady wind.
  const AtmosphereProfile lin = AtmosphereProfile::FromRows(
      {{-100.0, 300.0, 101000.0, 5.0, 45.0},
       {400.0, 296.0, 101000.0 * std::exp(-500.0 / 8000.0), 5.0, 45.0},
       {2000.0, 283.2, 101000.0 * std::exp(-2100.0 / 8000.0), 5.0, 45.0}},
      "test");
  for (double h : {-50.0, 0.0, 123.0, 999.0, 1800.0}) {
    EXPECT_NEAR(lin.Temperature(h), 300.0 - 0.008 * (h + 100.0), 1e-10);
    EXPECT_NEAR(lin.Pressure(h), 101000.0 * std::exp(-(h + 100.0) / 8000.0), 1e-8);
    EXPECT_NEAR(lin.Wind(h).x(), -5.0 * std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(lin.Wind(h).y(), -5.0 * std::sqrt(0.5), 1e-12);
  }
}

TEST(AtmosphereProfile, SmoothAcrossLevelsAndContinuedBeyond) {
  const AtmosphereProfile p = AtmosphereProfile::FromRows(kRows, "test");
  // C1 at an interior level: the one-sided slopes over 1 mm agree to their O(dh) difference
  // (curvature ~ |dT| / dx^2 ~ 1e-5 K/m^2, times 1 mm).
  for (double level : {500.0, 1500.0}) {
    const double dh = 1e-3;
    const double left = (p.Temperature(level) - p.Temperature(level - dh)) / dh;
    const double right = (p.Temperature(level + dh) - p.Temperature(level)) / dh;
    EXPECT_NEAR(left, right, 1e-6) << level;
    const double pl = (std::log(p.Pressure(level)) - std::log(p.Pressure(level - dh))) / dh;
    const double pr = (std::log(p.Pressure(level + dh)) - std::log(p.Pressure(level))) / dh;
    EXPECT_NEAR(pl, pr, 1e-9) << level;
  }
  // Above the top: T and wind held, ln p along the top's secant slope (the end slope).
  const double slope = std::log(70000.0 / 83800.0) / 1500.0;
  EXPECT_NEAR(p.Temperature(4000.0), 270.0, kExact * 270.0);
  EXPECT_NEAR(p.Pressure(4000.0), 70000.0 * std::exp(slope * 1000.0), 1e-9 * 70000.0);
  EXPECT_NEAR(p.Wind(4000.0).y(), -6.0, 1e-12);
  // Below the first level (a sounding starting below the pad is allowed; the rocket dips below 0
  // at touchdown): held and continued likewise.
  const double slope0 = std::log(94300.0 / 100000.0) / 500.0;
  EXPECT_NEAR(p.Pressure(-10.0), 100000.0 * std::exp(-slope0 * 10.0), 1e-9 * 100000.0);
  EXPECT_NEAR(p.Temperature(-10.0), 290.0, kExact * 290.0);
}

std::string ErrorOf(const std::vector<std::vector<double>>& rows) {
  try {
    AtmosphereProfile::FromRows(rows, "s.toml: atmosphere.profile");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void ExpectHas(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << message;
}

TEST(AtmosphereProfile, MalformedTablesNameTheRow) {
  ExpectHas(ErrorOf({{0, 288, 101325, 0, 0}, {0, 280, 90000, 0, 0}}),
            "s.toml: atmosphere.profile: row 2: height 0 m: the heights must ascend");
  ExpectHas(ErrorOf({{0, 288, 101325, 0, 0}, {100, NAN, 90000, 0, 0}}),
            "atmosphere.profile: row 2: not a finite number");
  ExpectHas(ErrorOf({{0, 288, 101325, 0, 0}, {100, 280, 90000, 0}}),
            "atmosphere.profile: row 2: expected 5 numbers");
  ExpectHas(ErrorOf({{10, 288, 101325, 0, 0}, {100, 280, 90000, 0, 0}}),
            "row 1: height 10 m: the first level must lie at or below the pad");
  ExpectHas(ErrorOf({{0, 288, 101325, 0, 0}, {100, 280, 102000, 0, 0}}),
            "row 2: pressure 102000 Pa: must fall with height");
  ExpectHas(ErrorOf({{0, 288, 101325, 0, 0}, {100, -1, 90000, 0, 0}}),
            "row 2: temperature -1 K: must be > 0");
  ExpectHas(ErrorOf({{0, 288, 101325, -2, 0}, {100, 280, 90000, 0, 0}}),
            "row 1: wind speed -2 m/s: must be >= 0");
  ExpectHas(ErrorOf({{0, 288, 101325, 0, 0}}), "at least two levels");
}

// The ISA at the site, sampled every `step` m from the pad to `top`, with no wind.
AtmosphereProfile IsaProfile(double site, double step, double top) {
  std::vector<std::vector<double>> rows;
  for (double h = 0.0; h <= top + 1e-9; h += step) {
    const AtmosphereState<double> s = Atmosphere(site + h);
    rows.push_back({h, s.temperature, s.pressure, 0.0, 0.0});
  }
  return AtmosphereProfile::FromRows(rows, "isa");
}

TEST(AtmosphereProfile, FlightInTheIsaAsAProfileIsTheIsaFlight) {
  Airframe a = test::DefaultAirframe();
  a.site.elevation_m = 300.0;
  const Vehicle isa = BuildVehicle(a);
  Vehicle prof = isa;
  prof.atmosphere =
      std::make_shared<const AtmosphereProfile>(IsaProfile(a.site.elevation_m, 100.0, 3000.0));
  // The profile's own error against the ISA over the flight's heights: the cubic of ln p between
  // levels 100 m apart (T is linear in geopotential height, nearly so in geometric).
  double rho_err = 0.0, a_err = 0.0;
  for (double h = 0.0; h <= 3000.0; h += 7.0) {
    const AtmosphereState<double> s = Atmosphere(a.site.elevation_m + h);
    rho_err = std::max(rho_err, std::abs(prof.atmosphere->Density(h) / s.density - 1.0));
    a_err = std::max(a_err, std::abs(prof.atmosphere->SpeedOfSound(h) / s.speed_of_sound - 1.0));
  }
  EXPECT_LT(rho_err, 1e-5);  // (dx^2 / 8) |d2 ln p / dh2| = 1250 * 2.7e-9 = 3.3e-6 at most
  EXPECT_LT(a_err, 1e-8);
  const NominalFlight f_isa = FlyNominal(isa, RocketSim::kDefaultStep, StopAt::kApogee);
  const NominalFlight f_prof = FlyNominal(prof, RocketSim::kDefaultStep, StopAt::kApogee);
  // Tolerance: drag is linear in the density, and the drag's share of the climb's energy is below
  // 1, so the apogee moves by less than the density's largest relative error; the speed of
  // sound's enters through C_d(M) (dC_d/dM M / C_d < 10 on any curve), far smaller. Twice that.
  const double apogee = f_isa.events.apogee_m;
  EXPECT_GT(apogee, 100.0);
  EXPECT_NEAR(f_prof.events.apogee_m, apogee, 2.0 * (rho_err + 10.0 * a_err) * apogee);
  EXPECT_NEAR(f_prof.events.max_speed, f_isa.events.max_speed,
              2.0 * (rho_err + 10.0 * a_err) * f_isa.events.max_speed);
}

TEST(AtmosphereProfile, WindOfTheProfilePlusTheDrawnWind) {
  // A west wind of 10 m/s at every level; the draw adds 3 m/s from the north (no shear).
  const AtmosphereProfile p =
      AtmosphereProfile::FromRows({{0, 288, 101325, 10, 270}, {2000, 275, 79500, 10, 270}}, "test");
  WindDraw d;
  d.speed_mps = 3.0;
  d.from_direction_rad = 0.0;
  d.shear_exponent = 0.0;
  WindField w(d, Rng(1, 0), &p, 0.0);
  for (double h : {0.0, 5.0, 300.0, 1900.0}) {
    w.Step(0.01, h, 30.0);
    EXPECT_NEAR(w.wind_W().x(), 10.0, 1e-12) << h;
    EXPECT_NEAR(w.wind_W().y(), -3.0, 1e-12) << h;
    EXPECT_NEAR(w.wind_W().z(), 0.0, 1e-12) << h;
    EXPECT_NEAR(w.SteadyWind(h).x(), 10.0, 1e-12);
  }
  // A calm profile with turbulence: the same wind as without a profile, the turbulence's axes
  // those of the draw (the turbulence stream is the same).
  const AtmosphereProfile calm =
      AtmosphereProfile::FromRows({{0, 288, 101325, 0, 0}, {2000, 275, 79500, 0, 0}}, "test");
  d.turbulence = true;
  d.shear_exponent = 0.14;
  WindField with(d, Rng(7, 3), &calm, 0.0);
  WindField without(d, Rng(7, 3));
  for (int i = 0; i < 500; ++i) {
    const double h = 0.5 * i;
    with.Step(0.01, h, 40.0);
    without.Step(0.01, h, 40.0);
    EXPECT_NEAR((with.wind_W() - without.wind_W()).norm(), 0.0, 1e-12) << h;
  }
}

TEST(AtmosphereProfile, ScenarioWithoutAtmosphereFliesAsBefore) {
  // The default scenario's draw carries no atmosphere; a draw given one of the ISA at the site
  // (calm) flies the same flight to the profile's error (the SIL with the flight computer).
  const Airframe a = test::DefaultAirframe();
  const Scenario s;
  Disturbances d = SampleDisturbances(s, 1, 0);
  EXPECT_EQ(d.atmosphere, nullptr);
  SilOptions o;
  o.record_log = o.record_truth = false;
  o.stop = StopAt::kApogee;
  const fw::Config config = fw::DefaultConfig();
  const FlightRecord base = FlySil(a, config, d, o);
  d.atmosphere =
      std::make_shared<const AtmosphereProfile>(IsaProfile(a.site.elevation_m, 50.0, 2500.0));
  const FlightRecord with = FlySil(a, config, d, o);
  EXPECT_NEAR(with.metrics.apogee_m, base.metrics.apogee_m, 1e-4 * base.metrics.apogee_m);
}

}  // namespace
}  // namespace tvc
