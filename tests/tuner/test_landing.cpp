// Landing dispersion (the Monte Carlo's touchdown points and their ellipses) and the warnings for
// a gains header made for another airframe, motor or scenario than the one flown.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "tvc/core/math.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {
namespace {

using testing::ScratchDir;

FlightMetrics LandedAt(double x, double y) {
  FlightMetrics m;
  m.landed = true;
  m.landing_x_m = x;
  m.landing_y_m = y;
  return m;
}

TEST(Landing, EllipseOfFourPointsOnTheAxes) {
  // Sample covariance (n - 1 = 3): diag(18/3, 2/3); the major axis points East.
  const std::vector<FlightMetrics> f = {LandedAt(3, 0), LandedAt(-3, 0), LandedAt(0, 1),
                                        LandedAt(0, -1)};
  const LandingDispersion d = Landings(f);
  EXPECT_EQ(d.count, 4);
  EXPECT_NEAR(d.mean_x_m, 0.0, 1e-15);
  EXPECT_NEAR(d.mean_y_m, 0.0, 1e-15);
  EXPECT_NEAR(d.major_sigma_m, std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(d.minor_sigma_m, std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(d.azimuth_deg, 90.0, 1e-9);
  EXPECT_NEAR(d.correlation, 0.0, 1e-15);
  // Every point sits at Mahalanobis distance sqrt(1.5): outside the 1-sigma ellipse, inside 2.
  EXPECT_EQ(d.inside_fraction[0], 0.0);
  EXPECT_EQ(d.inside_fraction[1], 1.0);
  EXPECT_EQ(d.inside_fraction[2], 1.0);
  EXPECT_DOUBLE_EQ(d.distance_m.max, 3.0);
  EXPECT_DOUBLE_EQ(d.distance_m.mean, 2.0);
}

TEST(Landing, MajorAxisAlongTheDiagonalAndFlightsThatDidNotLandLeftOut) {
  std::vector<FlightMetrics> f = {LandedAt(-2, -2), LandedAt(-1, -1),    LandedAt(1, 1),
                                  LandedAt(2, 2),   LandedAt(0.1, -0.1), LandedAt(-0.1, 0.1)};
  f.emplace_back();  // not landed (a flight to apogee)
  FlightMetrics bad = LandedAt(std::nan(""), 0.0);
  f.push_back(bad);
  const LandingDispersion d = Landings(f);
  EXPECT_EQ(d.count, 6);
  EXPECT_NEAR(d.azimuth_deg, 45.0, 1e-9);  // North-East, clockwise from North
  EXPECT_GT(d.correlation, 0.9);
  // Points on the opposite diagonal give 135 deg (South-East), not -45.
  for (FlightMetrics& m : f) m.landing_x_m = -m.landing_x_m;
  EXPECT_NEAR(Landings(f).azimuth_deg, 135.0, 1e-9);
}

TEST(Landing, NoLandingGivesNoFiguresAndANullReport) {
  const LandingDispersion d = Landings({FlightMetrics{}, FlightMetrics{}});
  EXPECT_EQ(d.count, 0);
  EXPECT_TRUE(std::isnan(d.mean_x_m));
  EXPECT_TRUE(LandingJson(d).is_null());
}

TEST(Landing, NormalSampleRecoversItsEllipseAndContainment) {
  // 4000 draws: major sigma 30 m toward azimuth 120 deg, minor 10 m, mean (50, -20).
  const int n = 4000;
  const double az = 120.0 * kPi / 180.0;
  const double ux = std::sin(az), uy = std::cos(az);  // unit vector of the major axis (E, N)
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<FlightMetrics> f;
  for (int k = 0; k < n; ++k) {
    const double a = 30.0 * normal(rng), b = 10.0 * normal(rng);
    f.push_back(LandedAt(50.0 + a * ux - b * uy, -20.0 + a * uy + b * ux));
  }
  const LandingDispersion d = Landings(f);
  // Standard errors: sigma / sqrt(n) for the mean (0.5 m), sigma / sqrt(2n) (1.1 %) for a sigma.
  EXPECT_NEAR(d.mean_x_m, 50.0, 2.0);
  EXPECT_NEAR(d.mean_y_m, -20.0, 2.0);
  EXPECT_NEAR(d.major_sigma_m, 30.0, 30.0 * 0.05);
  EXPECT_NEAR(d.minor_sigma_m, 10.0, 10.0 * 0.05);
  EXPECT_NEAR(d.azimuth_deg, 120.0, 2.0);
  // Containment against 1 - exp(-k^2 / 2), within 4 binomial standard errors.
  for (int k = 1; k <= 3; ++k) {
    const double p = 1.0 - std::exp(-0.5 * k * k);
    EXPECT_NEAR(d.inside_fraction[static_cast<size_t>(k - 1)], p, 4.0 * std::sqrt(p * (1 - p) / n))
        << k << "-sigma";
  }
}

TEST(Landing, SilFlightDriftsDownwindUnderItsParachutes) {
  // A steady 5 m/s wind from the North at 10 m (no gusts, no other disturbance): the rocket comes
  // down south of the pad, by at least the 10 m wind times the descent time (the wind grows with
  // height) and at most the wind at apogee times it, plus the drift at apogee.
  const Airframe airframe = LoadAirframe(TVC_DATA_DIR "/airframes/default.toml");
  Scenario scenario = LoadScenario(TVC_DATA_DIR "/scenarios/default.toml");
  scenario.nominal = true;
  Disturbances draw = SampleDisturbances(scenario, 1, 0);
  draw.wind.speed_mps = 5.0;
  draw.wind.from_direction_rad = 0.0;
  draw.wind.reference_height_m = 10.0;
  draw.wind.shear_exponent = 0.14;
  draw.wind.turbulence = false;
  const fw::Config config = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  SilOptions options;
  options.stop = StopAt::kLanding;
  options.record_truth = true;
  const FlightRecord rec = FlySil(airframe, config, draw, options);
  const FlightMetrics& m = rec.metrics;
  ASSERT_TRUE(m.landed);
  ASSERT_FALSE(m.failed());
  const double descent_s = m.flight_time_s - m.t_apogee_s;
  const double wind_at_apogee = 5.0 * std::pow(m.apogee_m / 10.0, 0.14);
  EXPECT_LT(m.landing_y_m, -0.9 * 5.0 * descent_s) << descent_s;
  EXPECT_GT(m.landing_y_m, -(wind_at_apogee * descent_s + m.drift_at_apogee_m));
  EXPECT_LT(std::abs(m.landing_x_m), 0.05 * std::abs(m.landing_y_m));
  // The truth trajectory ends at the same point.
  ASSERT_FALSE(rec.truth.empty());
  EXPECT_NEAR(rec.truth.back().p_W[0], m.landing_x_m, 1e-9);
  EXPECT_NEAR(rec.truth.back().p_W[1], m.landing_y_m, 1e-9);
  EXPECT_NEAR(BearingDeg(m.landing_x_m, m.landing_y_m), 180.0, 3.0);
}

TEST(Landing, BearingIsClockwiseFromNorth) {
  EXPECT_NEAR(BearingDeg(0.0, 1.0), 0.0, 1e-12);
  EXPECT_NEAR(BearingDeg(1.0, 0.0), 90.0, 1e-12);
  EXPECT_NEAR(BearingDeg(0.0, -1.0), 180.0, 1e-12);
  EXPECT_NEAR(BearingDeg(-1.0, 0.0), 270.0, 1e-12);
}

World DefaultWorld(const std::vector<std::string>& sets = {},
                   const std::optional<std::filesystem::path>& motor = std::nullopt) {
  World w;
  w.airframe_path = TVC_DATA_DIR "/airframes/default.toml";
  w.scenario_path = TVC_DATA_DIR "/scenarios/default.toml";
  w.airframe = LoadAirframe(w.airframe_path, sets, motor);
  w.scenario = LoadScenario(w.scenario_path);
  return w;
}

bool Mentions(const std::vector<std::string>& warnings, const std::string& text) {
  for (const std::string& w : warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(HeaderMismatch, ReferenceHeaderMatchesTheDefaultAirframe) {
  const GainsHeader header = ReadGainsHeader(ReferenceGainsHeaderPath());
  EXPECT_TRUE(HeaderMismatchWarnings(header, "tvc_gains.h", DefaultWorld()).empty());
}

TEST(HeaderMismatch, TunedHeaderFlownWithAnotherAirframeMotorOrScenario) {
  const World world = DefaultWorld();
  Provenance p;
  p.airframe_hash = world.airframe.content_hash;
  p.scenario_hash = world.scenario.content_hash;
  const GainsHeader tuned = MakeGainsHeader(world.airframe, {100, 50, 15, 15}, p);
  EXPECT_TRUE(HeaderMismatchWarnings(tuned, "tuned.h", world).empty());

  // Another C_d: the hash and the figure differ; the figure is named with both values.
  const std::vector<std::string> cd =
      HeaderMismatchWarnings(tuned, "tuned.h", DefaultWorld({"aero.cd=0.6"}));
  EXPECT_TRUE(Mentions(cd, "tuned.h was tuned for another airframe or motor")) << cd.at(0);
  EXPECT_TRUE(Mentions(cd, "kCd 0.45 in the header, 0.6 flown"));
  EXPECT_FALSE(Mentions(cd, "motor figures"));

  // Another motor: masses, v_e and the thrust curve.
  ScratchDir dir;
  const auto eng =
      dir.Write("H100.eng", "H100 38 200 P 0.15 0.35 XX\n0.1 120\n1.0 110\n2.0 90\n2.4 0\n");
  const std::vector<std::string> motor =
      HeaderMismatchWarnings(tuned, "tuned.h", DefaultWorld({}, eng));
  EXPECT_TRUE(Mentions(motor, "was generated for other motor figures"));
  EXPECT_TRUE(Mentions(motor, "kPropellantMass_kg 0.272 in the header, 0.15 flown"));
  EXPECT_TRUE(Mentions(motor, "thrust curve"));
  EXPECT_TRUE(Mentions(motor, "flies with the header's figures"));

  // Another scenario: only the hash can tell.
  World windy = world;
  windy.scenario = LoadScenario(world.scenario_path, {"wind.speed_mps=[5.0, 10.0]"});
  const std::vector<std::string> sc = HeaderMismatchWarnings(tuned, "tuned.h", windy);
  ASSERT_EQ(sc.size(), 1u);
  EXPECT_TRUE(Mentions(sc, "tuned on another scenario"));
}

}  // namespace
}  // namespace tvc::tuner
