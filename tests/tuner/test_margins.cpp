// Stability margins of the discrete attitude loop: closed forms, the frequency response against
// the closed loop's eigenvalues, and the linear margins against the SIL's first loss of control.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/campaign/objective.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"

namespace tvc::tuner {
namespace {

Airframe DefaultAirframe() { return LoadAirframe(TVC_DATA_DIR "/airframes/default.toml"); }
Scenario DefaultScenario() { return LoadScenario(TVC_DATA_DIR "/scenarios/default.toml"); }
// The hand-chosen reference gains (fixed; the committed header changes with every tuning).
fw::Config DefaultGains() { return ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath())); }

// A rigid body with no aerodynamics, an instant actuator, no sensor delay, no filter and pure
// proportional-derivative control on the rate: the loop has a closed form. The SIL's airframe sees
// the nozzle's mean angle over each physics step h, so the first step of a tick sees
// (d_{k-1} + d_k) / 2 and the others d_k: q_{k+1} = q_k + B (T d_k - h/2 (d_k - d_{k-1})), so
// P(z) = B (T - h/2 (1 - z^-1)) / (z - 1); with the command gain I'/(T l) = 1 / B,
// L(z) = (T - h/2 (1 - z^-1)) / (z - 1) (Kp T / (1 - z^-1) + Kd).
TEST(Margins, OpenLoopOfARigidBodyHasTheClosedForm) {
  FlightCondition c;
  c.speed_mps = 50.0;
  c.thrust_n = 100.0;
  c.mass_kg = 2.0;
  c.inertia_kgm2 = 0.4;
  c.moment_arm_m = 0.5;
  c.control_per_s2 = c.thrust_n * c.moment_arm_m / c.inertia_kgm2;
  fw::Config config = DefaultGains();
  config.kp_per_s2 = 80.0;
  config.ki_per_s3 = 0.0;
  config.kd_per_s = 12.0;
  config.cutoff_hz = 0.0;  // an invalid design: the firmware's pass-through
  LoopTiming t;
  t.time_constant_s = 0.0;
  t.sensor_latency_ticks = 0;
  t.step_s = 0.002;  // five steps per tick: the tick map is their product
  const double T = 0.01;
  for (double w : {0.3, 3.0, 30.0, 200.0}) {
    const std::complex<double> z = std::polar(1.0, w * T);
    const std::complex<double> expected =
        (T - 0.5 * t.step_s * (1.0 - 1.0 / z)) / (z - 1.0) *
        (double{config.kp_per_s2} * T / (1.0 - 1.0 / z) + double{config.kd_per_s});
    const std::complex<double> got = OpenLoop(config, c, t, w);
    EXPECT_LT(std::abs(got - expected), 1e-9 * std::abs(expected)) << "w " << w;
  }
}

// The frequency-response margins are where the closed loop's eigenvalues cross the unit circle:
// a loop gain just below the gain margin is stable, just above it unstable; whole ticks of extra
// delay below the delay margin are stable, above it unstable.
TEST(Margins, GainAndDelayMarginsAreTheClosedLoopsStabilityBoundary) {
  const Airframe a = DefaultAirframe();
  const fw::Config config = DefaultGains();
  const MarginReport r = MarginsAtKeyConditions(a, DefaultScenario(), config, 0.0);
  ASSERT_EQ(r.conditions.size(), 3u);
  for (size_t i = 0; i < r.conditions.size(); ++i) {
    const FlightCondition& c = r.conditions[i];
    const Margins& m = r.margins[i];
    SCOPED_TRACE(c.name);
    ASSERT_TRUE(m.stable);
    ASSERT_TRUE(std::isfinite(m.gain_margin_db));
    LoopTiming t = r.timing;
    const double k = std::pow(10.0, m.gain_margin_db / 20.0);
    t.gain = k * 0.995;
    EXPECT_LT(ClosedLoopSpectralRadius(config, c, t), 1.0);
    t.gain = k * 1.005;
    EXPECT_GT(ClosedLoopSpectralRadius(config, c, t), 1.0);
    if (std::isfinite(m.gain_margin_low_db)) {
      const double k_low = std::pow(10.0, -m.gain_margin_low_db / 20.0);
      t.gain = k_low * 1.005;
      EXPECT_LT(ClosedLoopSpectralRadius(config, c, t), 1.0);
      t.gain = k_low * 0.995;
      EXPECT_GT(ClosedLoopSpectralRadius(config, c, t), 1.0);
    }
    t.gain = 1.0;
    const double ticks = m.delay_margin_s * t.control_rate_hz;
    ASSERT_GT(ticks, 0.2);
    const double below = std::floor(ticks - 0.02), above = std::ceil(ticks + 0.02);
    t.extra_delay_s = below / t.control_rate_hz;
    EXPECT_LT(ClosedLoopSpectralRadius(config, c, t), 1.0) << below << " ticks";
    t.extra_delay_s = above / t.control_rate_hz;
    EXPECT_GT(ClosedLoopSpectralRadius(config, c, t), 1.0) << above << " ticks";
  }
}

TEST(Margins, StepResponseSettlesAtTheReference) {
  const MarginReport r =
      MarginsAtKeyConditions(DefaultAirframe(), DefaultScenario(), DefaultGains(), 0.0);
  for (const FlightCondition& c : r.conditions) {
    // The flight path follows the tilt in a few seconds (the thrust's and the normal force's
    // turn), then the angle of attack is gone and the integral holds the tilt at the reference.
    const std::vector<double> y = StepResponse(DefaultGains(), c, r.timing, 30.0);
    EXPECT_NEAR(y.back(), 1.0, 0.02) << c.name;
  }
}

TEST(Margins, ShortfallsAreNegativeOnlyWhenEveryLimitIsMet) {
  Margins m;
  m.stable = true;
  m.gain_margin_db = 8.0;
  m.gain_margin_low_db = 20.0;
  m.phase_margin_deg = 45.0;
  m.delay_margin_s = 0.025;
  const MarginLimits lim;  // 6 dB, 40 deg, 2 ticks
  for (double v : MarginShortfalls({m}, lim, 100.0)) EXPECT_LT(v, 0.0);
  m.delay_margin_s = 0.015;  // 1.5 ticks
  const std::vector<double> s = MarginShortfalls({m}, lim, 100.0);
  EXPECT_NEAR(s[3], 0.25, 1e-12);
  m.stable = false;
  m.spectral_radius = 1.2;
  for (double v : MarginShortfalls({m}, lim, 100.0)) EXPECT_GT(v, 0.0);
}

TEST(Margins, BadLimitsNameTheFileAndKey) {
  for (const char* set :
       {"tuning.min_gain_margin_db=-1", "tuning.min_phase_margin_deg=nan",
        "tuning.min_delay_margin_ticks=-0.5", "tuning.min_phase_margin_deg=200"}) {
    try {
      LoadAirframe(TVC_DATA_DIR "/airframes/default.toml", {set});
      ADD_FAILURE() << set << " was accepted";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      const std::string key = std::string(set).substr(0, std::string(set).find('='));
      EXPECT_NE(msg.find("default.toml"), std::string::npos) << msg;
      EXPECT_NE(msg.find(key), std::string::npos) << msg;
    }
  }
}

// The SIL flight (nominal scenario: no wind, sensor noise on, 1 ms physics step so the delay
// hook has 1 ms resolution) with the extra delay or loop gain `x`: does the loop diverge? A
// diverging attitude loop grows until the nozzle reaches its +-5 deg stop and then rings in a
// limit cycle of about a degree of tilt (the gimbal's limit bounds it; the 30 deg loss-of-control
// test never trips), so "lost" is: the gimbal saturated for at least 0.1 s of the powered ascent
// (a nominal flight never saturates).
bool SilLost(const Airframe& a, const fw::Config& config, double delay_s, double gain) {
  Scenario s = DefaultScenario();
  s.nominal = true;
  const FlightSet set = MakeFlightSet(s, 1, 0, 1);
  SilOptions o;
  o.stop = StopAt::kApogee;
  o.end_once_judged = true;
  o.step_s = 0.001;
  o.extra_delay_s = delay_s;
  o.command_gain = gain;
  const FlightMetrics m = FlySil(a, config, set.draws[0], o).metrics;
  return m.failed() || m.gimbal_saturated_time_s >= 0.1;
}

// The growth (e-folds) of the loop's least-damped mode over the worst stretch of the powered
// ascent, frozen-condition: the largest sum over consecutive ticks of ln(spectral radius).
double WorstGrowth(const fw::Config& config, const std::vector<FlightCondition>& along, int stride,
                   const LoopTiming& t) {
  double best = 0.0, run = 0.0;
  for (const FlightCondition& c : along) {
    run = std::max(0.0, run + stride * std::log(ClosedLoopSpectralRadius(config, c, t)));
    best = std::max(best, run);
  }
  return best;
}

// The linear margins against the SIL. The flight condition changes along the ascent, so the SIL
// loses control at the extra delay (or gain) where the loop first diverges somewhere AND has the
// time to grow from the noise's level (a few hundredths of a degree of nozzle) to the 5 deg stop,
// ln(5 / 0.005) = 6.9 e-folds at most. So the first-loss delay lies between the smallest linear
// delay margin along the ascent (below it the loop decays everywhere) and the delay at which the
// frozen-condition growth over the worst stretch reaches 6.9 e-folds, both from the linear model;
// widened by the SIL's 1 ms delay resolution (0.01 in gain).
TEST(Margins, SilFirstLossOfControlAgreesWithTheLinearMargins) {
  const Airframe a = DefaultAirframe();
  const fw::Config config = DefaultGains();
  const LoopTiming timing = TimingFor(a, DefaultScenario(), config, 0.001);
  const std::vector<FlightCondition> all = NominalConditions(a, config);
  constexpr int kStride = 10;
  std::vector<FlightCondition> along;
  for (size_t i = 0; i < all.size(); i += kStride) along.push_back(all[i]);
  double dm = 1e9, gm = 1e9;
  for (const Margins& m : MarginsAlong(config, timing, along)) {
    ASSERT_TRUE(m.stable);
    dm = std::min(dm, m.delay_margin_s);
    gm = std::min(gm, std::pow(10.0, m.gain_margin_db / 20.0));
  }
  constexpr double kEfolds = 6.9;
  LoopTiming t = timing;
  double delay_hi = dm;
  for (t.extra_delay_s = dm; WorstGrowth(config, along, kStride, t) < kEfolds;
       t.extra_delay_s += 0.0005)
    delay_hi = t.extra_delay_s + 0.0005;
  t.extra_delay_s = 0.0;
  double gain_hi = gm;
  for (t.gain = gm; WorstGrowth(config, along, kStride, t) < kEfolds; t.gain += 0.01)
    gain_hi = t.gain + 0.01;

  // First loss in the SIL, by bisection between a delay (gain) that holds and one that does not.
  auto first_loss = [&](double lo, double hi, double resolution, bool is_delay) {
    EXPECT_FALSE(SilLost(a, config, is_delay ? lo : 0.0, is_delay ? 1.0 : lo));
    EXPECT_TRUE(SilLost(a, config, is_delay ? hi : 0.0, is_delay ? 1.0 : hi));
    while (hi - lo > resolution) {
      const double mid = 0.5 * (lo + hi);
      (SilLost(a, config, is_delay ? mid : 0.0, is_delay ? 1.0 : mid) ? hi : lo) = mid;
    }
    return hi;
  };
  const double sil_delay = first_loss(0.0, 0.06, 0.0005, true);
  const double sil_gain = first_loss(1.0, 4.0, 0.01, false);
  std::printf("delay margin: linear %.1f ms (growth band to %.1f ms), SIL first loss %.1f ms\n",
              1e3 * dm, 1e3 * delay_hi, 1e3 * sil_delay);
  std::printf("gain margin: linear x%.3f (band to x%.3f), SIL first loss x%.3f\n", gm, gain_hi,
              sil_gain);
  EXPECT_GE(sil_delay, dm - 0.001);
  EXPECT_LE(sil_delay, delay_hi + 0.001);
  EXPECT_GE(sil_gain, gm - 0.01);
  EXPECT_LE(sil_gain, gain_hi + 0.01);
}

}  // namespace
}  // namespace tvc::tuner
