// Tests of the C_d / v_e fit (tvc/tuner/fit/fit.hpp) on SIL flights whose truth is known: the
// default airframe flown with C_d 20 % above and v_e 8 % below the file's values, sensor noise on,
// no other disturbance; the fit starts from (and is pulled toward) the file's values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "tvc/core/atmosphere.hpp"
#include "tvc/core/atmosphere_profile.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/fit/fit.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/flight_log.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"

namespace tvc::tuner {
namespace {

const std::string kAirframe = std::string(TVC_DATA_DIR) + "/airframes/default.toml";
const std::string kScenario = std::string(TVC_DATA_DIR) + "/scenarios/default.toml";
constexpr double kFileCd = 0.45;
constexpr double kTrueCd = 1.2 * kFileCd;
// The file's v_e is the motor's total impulse over its propellant mass.
constexpr double kFileVe = 1789.36;
constexpr double kTrueVe = 0.92 * kFileVe;

LoggedFlight SilLog(uint64_t seed, const std::vector<std::string>& airframe_sets = {},
                    double baro_port_cp = 0.0,
                    std::shared_ptr<const AtmosphereProfile> atmosphere = nullptr) {
  std::vector<std::string> sets = {"aero.cd=" + std::to_string(kTrueCd),
                                   "motor.exhaust_velocity_mps=" + std::to_string(kTrueVe)};
  sets.insert(sets.end(), airframe_sets.begin(), airframe_sets.end());
  const Airframe truth = LoadAirframe(kAirframe, sets);
  Scenario scenario = LoadScenario(kScenario);
  scenario.nominal = true;
  scenario.sensors.baro_port_cp = baro_port_cp;
  scenario.atmosphere.profile = atmosphere;
  const fw::Config config = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  SilOptions options;
  options.stop = StopAt::kApogee;
  options.record_log = true;
  const FlightRecord record = FlySil(truth, config, SampleDisturbances(scenario, seed, 0), options);
  return ParseFlightLog(record.log, "sil");
}

TEST(FitTest, RecoversDragAndExhaustVelocityFromSilLog) {
  const LoggedFlight log = SilLog(1);
  const Airframe file = LoadAirframe(kAirframe);
  const FitResult r = FitFlight(file, log);
  const FitParameter& cd = r.Get("cd");
  const FitParameter& ve = r.Get("exhaust_velocity_mps");
  // The acceptance bounds: C_d within 2 %, v_e within 3 % of the truth.
  EXPECT_NEAR(cd.value, kTrueCd, 0.02 * kTrueCd);
  EXPECT_NEAR(ve.value, kTrueVe, 0.03 * kTrueVe);
  EXPECT_TRUE(cd.identifiable);
  EXPECT_TRUE(r.converged);
  // An honest sigma: the truth within 2 sigma of the fit (one flight: a normal posterior misses
  // with odds 1 in 20; the 100-flight study in docs/VALIDATION.md puts 92-97 % there).
  EXPECT_LT(std::abs(cd.value - kTrueCd), 2.0 * cd.sigma);
  EXPECT_LT(std::abs(ve.value - kTrueVe), 2.0 * ve.sigma);
  // The accelerometer's pad offset is fitted as a nuisance parameter within its prior.
  const FitParameter& offset = r.Get("accel_offset_mps2");
  EXPECT_TRUE(offset.fitted);
  EXPECT_TRUE(offset.nuisance);
  EXPECT_LT(std::abs(offset.value - offset.prior), 3.0 * offset.prior_sigma);
  // So is the altitude's zero, with the standard error of the fresh pad samples before the
  // window as its prior: the barometer's 0.25 m over the square root of their count (the
  // sample standard deviation of about a hundred samples is good to about 7 %, so 25 %).
  const FitParameter& pad = r.Get("pad_altitude_m");
  EXPECT_TRUE(pad.fitted);
  EXPECT_TRUE(pad.nuisance);
  int pad_samples = 0;
  for (std::size_t i = 0; i < log.time_s.size() && log.time_s[i] < r.t_start_s; ++i)
    if (i == 0 || log.altitude_agl_m[i] != log.altitude_agl_m[i - 1]) ++pad_samples;
  ASSERT_GT(pad_samples, 50);
  EXPECT_NEAR(pad.prior_sigma, 0.25 / std::sqrt(pad_samples), 0.25 * 0.25 / std::sqrt(pad_samples));
  EXPECT_LT(std::abs(pad.value - pad.prior), 3.0 * pad.prior_sigma);
  // The altitude residual is the barometer's noise (0.25 m RMS in the default scenario), give or
  // take the model's missing normal force: within a factor 2.
  EXPECT_LT(r.channels.at(0).rms, 0.5);
  // Apogee: the model's apogee and the logged maximum differ by the barometer noise at apogee
  // (a few sigma of 0.25 m) plus the sample spacing: 2 m.
  EXPECT_NEAR(r.predicted_apogee_m, r.logged_apogee_m, 2.0);
  // The model describes this flight: no misfit note (residuals within 3 times their noise,
  // measured quantities within 4 prior sigmas).
  for (const std::string& note : r.notes)
    EXPECT_EQ(note.find("does not describe"), std::string::npos) << note;
}

TEST(FitTest, FitsInTheLaunchDaysAir) {
  // A hot, high-pressure-low day: 313 K and 95000 Pa at the pad, a 7 K/km lapse, calm. Its
  // density is 0.86 of the ISA's at the site: a fit in the ISA reads the same drag as a C_d that
  // much lower; in the day's air (FitOptions::atmosphere, as `fit --scenario` gives it) it
  // recovers C_d to the ISA fit's own 2 %.
  std::vector<std::vector<double>> rows;
  for (double h = 0.0; h <= 2000.0; h += 250.0) {
    const double t = 313.0 - 0.007 * h;
    const double p = 95000.0 * std::pow(t / 313.0, 9.80665 / (287.05287 * 0.007));
    rows.push_back({h, t, p, 0.0, 0.0});
  }
  const auto day =
      std::make_shared<const AtmosphereProfile>(AtmosphereProfile::FromRows(rows, "day"));
  const LoggedFlight log = SilLog(7, {}, 0.0, day);
  const Airframe file = LoadAirframe(kAirframe);
  FitOptions in_day;
  in_day.atmosphere = day;
  const FitResult r = FitFlight(file, log, in_day);
  EXPECT_NEAR(r.Get("cd").value, kTrueCd, 0.02 * kTrueCd);
  const double ratio = day->Density(0.0) / Atmosphere(file.site.elevation_m).density;
  EXPECT_NEAR(ratio, 0.86, 0.01);
  const FitResult isa = FitFlight(file, log);
  // The drag's mean density over the climb, not the pad's: the ratio within 3 %.
  EXPECT_NEAR(isa.Get("cd").value / kTrueCd, ratio, 0.03);
  std::printf("true C_d %.4f: in the day's air %.4f, in the ISA %.4f (density ratio %.4f)\n",
              kTrueCd, r.Get("cd").value, isa.Get("cd").value, ratio);
}

TEST(FitTest, AltitudeOnlyStillRecoversDrag) {
  LoggedFlight log = SilLog(2);
  FitOptions options;
  options.use_axial_accel = false;
  const FitResult r = FitFlight(LoadAirframe(kAirframe), log, options);
  const FitParameter& cd = r.Get("cd");
  const FitParameter& ve = r.Get("exhaust_velocity_mps");
  EXPECT_NEAR(cd.value, kTrueCd, 0.02 * kTrueCd);
  // An honest sigma: the truth within 2 sigma of the fit (one flight: a normal posterior misses
  // with odds 1 in 20; the 100-flight study in docs/VALIDATION.md puts 96-97 % there).
  EXPECT_LT(std::abs(cd.value - kTrueCd), 2.0 * cd.sigma);
  EXPECT_LT(std::abs(ve.value - kTrueVe), 2.0 * ve.sigma);
  EXPECT_FALSE(r.Get("accel_offset_mps2").fitted);
  EXPECT_EQ(r.axis_source, "flight path");
}

TEST(FitTest, CoarselyQuantisedAccelerometerIsWeightedByItsRoundingError) {
  // A high-g accelerometer with 0.53 m/s^2 steps (an AltOS TeleMetrum's) over noise of 0.012
  // m/s^2: most rows repeat their neighbours, so the high-frequency noise estimate is near zero;
  // the channel's noise is its rounding error, step / sqrt(12).
  LoggedFlight log = SilLog(3);
  constexpr double kStep = 0.53;
  for (double& a : *log.axial_accel_mps2) a = kStep * std::round(a / kStep);
  const FitResult r = FitFlight(LoadAirframe(kAirframe), log);
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_EQ(r.channels[1].name, "axial_accel");
  EXPECT_NEAR(r.channels[1].noise_sigma, kStep / std::sqrt(12.0), 1e-9);
  const FitParameter& cd = r.Get("cd");
  const FitParameter& ve = r.Get("exhaust_velocity_mps");
  EXPECT_NEAR(cd.value, kTrueCd, 0.02 * kTrueCd);
  EXPECT_NEAR(ve.value, kTrueVe, 0.03 * kTrueVe);
  EXPECT_LT(std::abs(cd.value - kTrueCd), 2.0 * cd.sigma);
  EXPECT_LT(std::abs(ve.value - kTrueVe), 2.0 * ve.sigma);
}

// A drag curve in the airframe: the 6-DoF flight and the fit's point mass use the same C_d(Mach)
// (the default rocket reaches Mach 0.3, so the curve here rises 60 % from Mach 0.1 to 0.3).
TEST(FitTest, FitScalesTheAirframesDragCurve) {
  const std::string curve = "aero.cd_mach=[[0, 1.0], [0.1, 1.0], [0.3, 1.6]]";
  const LoggedFlight log = SilLog(4, {curve});
  const FitResult with = FitFlight(LoadAirframe(kAirframe, {curve}), log);
  const FitParameter& cd = with.Get("cd");
  EXPECT_LT(std::abs(cd.value - kTrueCd), 2.0 * cd.sigma);
  EXPECT_LT(std::abs(with.Get("exhaust_velocity_mps").value - kTrueVe),
            2.0 * with.Get("exhaust_velocity_mps").sigma);
  // Fitted as a constant instead, C_d lands between the curve's low- and high-speed values and
  // the altitude residual grows beyond the barometer's noise.
  const FitResult without = FitFlight(LoadAirframe(kAirframe), log);
  EXPECT_GT(without.Get("cd").value, 1.1 * kTrueCd);
  EXPECT_LT(without.Get("cd").value, 1.6 * kTrueCd);
  EXPECT_GT(without.channels.at(0).rms, 1.5 * with.channels.at(0).rms);
}

// A static port that reads C_p q high (altitude low by C_p V^2 / 2 g0: 13 m at burnout for
// C_p 0.03). Fitted, C_p and C_d are recovered and the altitude residual is the barometer's
// noise (0.25 m); held at zero, the residual is many times that.
TEST(FitTest, BaroPortErrorIsFittedOnRequest) {
  constexpr double kTrueCp = 0.03;
  const LoggedFlight log = SilLog(5, {}, kTrueCp);
  FitOptions options;
  options.fit_baro_port = true;
  const FitResult r = FitFlight(LoadAirframe(kAirframe), log, options);
  const FitParameter& cp = r.Get("baro_port_cp");
  EXPECT_TRUE(cp.fitted);
  EXPECT_LT(std::abs(cp.value - kTrueCp), 2.0 * cp.sigma);
  EXPECT_LT(cp.sigma, 0.01 * kTrueCp);
  // C_d and C_p are correlated through the speed; 3 sigma (odds 1 in 370) for this second check.
  const FitParameter& cd = r.Get("cd");
  EXPECT_LT(std::abs(cd.value - kTrueCd), 3.0 * cd.sigma);
  EXPECT_LT(r.channels.at(0).rms, 1.5 * 0.25);
  const FitResult held = FitFlight(LoadAirframe(kAirframe), log);
  EXPECT_FALSE(held.Get("baro_port_cp").fitted);
  EXPECT_GT(held.channels.at(0).rms, 10.0 * 0.25);
  // ... and the report says so, and what to try.
  const auto noted = [](const FitResult& f, const std::string& text) {
    for (const std::string& n : f.notes)
      if (n.find(text) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(noted(held, "altitude residual")) << held.notes.size();
  EXPECT_TRUE(noted(held, "try --fit-baro-port"));
  EXPECT_FALSE(noted(r, "does not describe this flight"));
}

// The robust loss: barometer spikes (one fresh sample in 50 reading 40 m high, 160 sigma, as a
// gust on the static port or a bad conversion gives) leave the fit where the clean log puts it,
// within a sigma, with sigmas within 10 % of the clean fit's: the Huber loss discounts them and
// the channel's scale is taken from the clipped residuals. A plain least-squares fit of the same
// log moves further.
TEST(FitTest, BarometerSpikesDoNotPullTheFit) {
  LoggedFlight log = SilLog(6);
  const FitResult clean = FitFlight(LoadAirframe(kAirframe), log);
  int fresh = 0, spikes = 0;
  const std::vector<double> original = log.altitude_agl_m;
  for (std::size_t i = 1; i < log.altitude_agl_m.size(); ++i) {
    if (original[i] == original[i - 1]) {
      log.altitude_agl_m[i] = log.altitude_agl_m[i - 1];  // a held copy keeps its spike
    } else if (++fresh % 20 == 0) {
      log.altitude_agl_m[i] += 40.0;
      ++spikes;
    }
  }
  ASSERT_GT(spikes, 15);
  const FitResult spiked = FitFlight(LoadAirframe(kAirframe), log);
  FitOptions plain;
  plain.huber_k = 1e9;
  const FitResult ls = FitFlight(LoadAirframe(kAirframe), log, plain);
  for (const char* name : {"cd", "exhaust_velocity_mps"}) {
    const FitParameter& c = clean.Get(name);
    const FitParameter& p = spiked.Get(name);
    EXPECT_LT(std::abs(p.value - c.value), c.sigma) << name;
    EXPECT_NEAR(p.sigma, c.sigma, 0.1 * c.sigma) << name;
    EXPECT_GT(std::abs(ls.Get(name).value - c.value), std::abs(p.value - c.value)) << name;
  }
}

TEST(FitTest, RejectsLogWithoutAscent) {
  LoggedFlight log = SilLog(1);
  for (double& a : log.altitude_agl_m) a = 0.0;
  EXPECT_THROW(FitFlight(LoadAirframe(kAirframe), log), std::runtime_error);
}

}  // namespace
}  // namespace tvc::tuner

namespace tvc::tuner {
namespace {

// A model the solver cannot evaluate is explained in the log's and the model's terms, not the
// solver's alone. An airframe of 1e-12 kg flown against a real rocket's log: its flight stays
// finite, its derivatives do not, and the message points at the airframe's figures.
TEST(FitTest, AModelThatCannotBeEvaluatedIsExplained) {
  const LoggedFlight log = SilLog(1);
  struct Case {
    const char* set;
    const char* says;
  } cases[] = {
      {"mass.mass_kg=1e-12",
       "fit: the model's sensitivities are not finite at C_d 0.45, exhaust velocity 1789 m/s: "
       "the airframe flies far from the logged flight (its mass, motor and C_d"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set);
    std::string e;
    try {
      FitFlight(LoadAirframe(kAirframe, {c.set}), log);
    } catch (const std::runtime_error& x) {
      e = x.what();
    }
    EXPECT_NE(e.find(c.says), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace tvc::tuner
