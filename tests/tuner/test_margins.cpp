// Stability margins of the discrete attitude loop: closed forms, the frequency response against
// the closed loop's eigenvalues, and the linear margins against the SIL's first loss of control.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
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

// Margins read off loops built to have closed-form margins, on shapes the rocket loops reach on
// airframes unlike the default one. Each loop is L(w) = |L(w)| e^{j phi(w)} with its gain
// crossovers and phase crossovers known exactly.
using Response = std::function<std::complex<double>(double)>;
constexpr double kDeg = std::numbers::pi / 180.0;

// The phase above 0 deg at the crossover: L = (w_c / w) e^{j (theta0 - w tau)}, +20 deg at w_c.
// L lies 160 deg from -1 (lead reaches -1 first), so the phase margin is 160 deg, not -160; a
// delay reaches -1 after 200 deg of lag: DM = 200 deg / w_c.
TEST(MarginsOfResponse, PhaseAboveZeroIsTheAngleToMinusOne) {
  const double wc = 10.0, tau = 0.01;
  const double theta0 = 20.0 * kDeg + wc * tau;
  const Response L = [&](double w) { return std::polar(wc / w, theta0 - w * tau); };
  const Margins m = MarginsOfResponse(L, 0.1, 100.0, 0.0);
  EXPECT_NEAR(m.phase_margin_deg, 160.0, 1e-3);
  EXPECT_NEAR(m.delay_margin_s, 200.0 * kDeg / wc, 1e-6);
  EXPECT_NEAR(m.crossover_hz, wc / (2 * std::numbers::pi), 1e-6);
  EXPECT_TRUE(std::isinf(m.gain_margin_db));  // the phase never reaches -180 deg below 100 rad/s
  EXPECT_EQ(m.left_out, 0);
}

// The phase below -360 deg: L = (w_c / w) e^{-j (pi/2 + w tau)}, -400 deg at w_c (40 deg past a
// full turn): 140 deg from -1, and 140 deg of lag to the next -540 deg. The phase passes -180 deg
// at w1 = (pi/2) / tau, where |L| > 1 (a downward gain margin w_c / w1), and -540 deg at
// w2 = (5 pi / 2) / tau, where |L| < 1 (an upward one, w2 / w_c).
TEST(MarginsOfResponse, PhaseBelowMinus360DegreesWrapsToTheNearestMinusOne) {
  const double wc = 10.0;
  const double tau = (400.0 - 90.0) * kDeg / wc;
  const Response L = [&](double w) {
    return std::polar(wc / w, -(0.5 * std::numbers::pi + w * tau));
  };
  const Margins m = MarginsOfResponse(L, 0.5, 50.0, 0.0);
  const double w1 = 0.5 * std::numbers::pi / tau, w2 = 2.5 * std::numbers::pi / tau;
  EXPECT_NEAR(m.phase_margin_deg, 140.0, 1e-3);
  EXPECT_NEAR(m.delay_margin_s, 140.0 * kDeg / wc, 1e-6);
  EXPECT_NEAR(m.gain_margin_low_db, 20.0 * std::log10(wc / w1), 1e-4);
  EXPECT_NEAR(m.gain_margin_db, 20.0 * std::log10(w2 / wc), 1e-4);
  EXPECT_NEAR(m.phase_crossover_hz, w2 / (2 * std::numbers::pi), 1e-6);
}

// Three gain crossovers, w1 < w2 < w3: ln|L| = -s (x - x1)(x - x2)(x - x3), x = ln w, is zero
// exactly there. The phase -90 deg - a exp(-(x - x2)^2) dips at w2: the smallest phase margin is
// at w2, the smallest delay margin (PM_i / w_i) at w3. Gain crossovers below the demanded
// frequency are left out, and counted.
TEST(MarginsOfResponse, SeveralCrossoversTheSmallestMarginCounts) {
  const double w[3] = {2.0, 5.0, 20.0};
  const double a = 1.2;
  auto phase = [&](double x) {
    return -0.5 * std::numbers::pi - a * std::exp(-std::pow(x - std::log(w[1]), 2));
  };
  const Response L = [&](double om) {
    const double x = std::log(om);
    const double lm = -0.5 * (x - std::log(w[0])) * (x - std::log(w[1])) * (x - std::log(w[2]));
    return std::polar(std::exp(lm), phase(x));
  };
  double pm[3], dm[3];
  for (int i = 0; i < 3; ++i) {
    pm[i] = 180.0 + phase(std::log(w[i])) / kDeg;
    dm[i] = (std::numbers::pi + phase(std::log(w[i]))) / w[i];
  }
  ASSERT_LT(pm[1], std::min(pm[0], pm[2]));  // the loop is built so
  ASSERT_LT(dm[2], std::min(dm[0], dm[1]));
  const Margins all = MarginsOfResponse(L, 0.2, 200.0, 0.0);
  EXPECT_NEAR(all.phase_margin_deg, pm[1], 1e-3);
  EXPECT_NEAR(all.delay_margin_s, dm[2], 1e-6);
  EXPECT_NEAR(all.crossover_hz, w[2] / (2 * std::numbers::pi), 1e-6);
  EXPECT_TRUE(std::isinf(all.gain_margin_db));  // the phase stays above -180 deg
  EXPECT_EQ(all.left_out, 0);
  // Demanded from 8 rad/s: w1 and w2 left out, w3's margins alone.
  const Margins fast = MarginsOfResponse(L, 0.2, 200.0, 8.0 / (2 * std::numbers::pi));
  EXPECT_EQ(fast.left_out, 2);
  EXPECT_NEAR(fast.phase_margin_deg, pm[2], 1e-3);
  EXPECT_NEAR(fast.delay_margin_s, dm[2], 1e-6);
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
  o.margin.extra_delay_s = delay_s;
  o.margin.command_gain = gain;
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
// time to grow from the noise's level (a few hundredths of a degree of nozzle) to the gimbal's
// stop, ln(5 / 0.005) = 6.9 e-folds at most. So the first-loss delay lies between the smallest
// linear delay margin along the ascent (below it the loop decays everywhere, but for the slow
// crossovers the margins leave out, which cannot grow that much in the ascent) and the delay at
// which the frozen-condition growth over the worst stretch reaches 6.9 e-folds, both from the
// linear model; widened by the SIL's 1 ms delay resolution (0.01 in gain).
void ExpectFirstLossWithinTheLinearBand(const Airframe& a, const fw::Config& config) {
  const LoopTiming timing0 = TimingFor(a, DefaultScenario(), config, 0.001);
  const std::vector<FlightCondition> all = NominalConditions(a, config);
  LoopTiming timing = timing0;
  timing.lowest_demanded_hz = LowestDemandedHz(all);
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
  // How far the band is searched: 100 ms of extra delay, three times the gain margin. A short
  // controlled ascent may not give the loop the time to grow 6.9 e-folds even there: then the
  // SIL must hold there too.
  const double delay_cap = dm + 0.1, gain_cap = 3.0 * gm;
  // The first point of a grid from `from` in steps of `step` where the growth reaches 6.9
  // e-folds (or `cap`), found on a grid ten times coarser first.
  LoopTiming t = timing;
  auto band_end = [&](double LoopTiming::*x, double from, double step, double cap) {
    double at = from;
    for (t.*x = from + 10 * step; t.*x < cap && WorstGrowth(config, along, kStride, t) < kEfolds;
         t.*x += 10 * step)
      at = t.*x;
    for (t.*x = at; t.*x < cap && WorstGrowth(config, along, kStride, t) < kEfolds; t.*x += step)
      at = t.*x + step;
    t.extra_delay_s = 0.0;
    t.gain = 1.0;
    return std::min(at, cap);
  };
  const double delay_hi = band_end(&LoopTiming::extra_delay_s, dm, 0.0005, delay_cap);
  const double gain_hi = band_end(&LoopTiming::gain, gm, 0.01, gain_cap);

  // First loss in the SIL, by bisection between a delay (gain) that holds and one that does not.
  auto lost = [&](double x, bool is_delay) {
    return SilLost(a, config, is_delay ? x : 0.0, is_delay ? 1.0 : x);
  };
  auto first_loss = [&](double lo, double hi, double resolution, bool is_delay) {
    EXPECT_FALSE(lost(lo, is_delay));
    EXPECT_TRUE(lost(hi, is_delay));
    while (hi - lo > resolution) {
      const double mid = 0.5 * (lo + hi);
      (lost(mid, is_delay) ? hi : lo) = mid;
    }
    return hi;
  };
  if (delay_hi >= delay_cap) {
    std::printf(
        "%s: delay margin: linear %.1f ms, the loop grows less than %.1f e-folds up to "
        "%.1f ms: the SIL holds there: %s\n",
        a.name.c_str(), 1e3 * dm, kEfolds, 1e3 * delay_cap, lost(delay_cap, true) ? "no" : "yes");
    EXPECT_FALSE(lost(delay_cap, true));
  } else {
    const double sil_delay = first_loss(0.0, std::max(0.06, delay_hi + 0.02), 0.0005, true);
    std::printf(
        "%s: delay margin: linear %.1f ms (growth band to %.1f ms), SIL first loss "
        "%.1f ms\n",
        a.name.c_str(), 1e3 * dm, 1e3 * delay_hi, 1e3 * sil_delay);
    EXPECT_GE(sil_delay, dm - 0.001);
    EXPECT_LE(sil_delay, delay_hi + 0.001);
  }
  // The gain's lower end within 1 % (0.01 at least): a loop this near its gain margin rings at
  // the phase crossover with almost no damping, and the sensor noise's ringing, amplified by
  // about 1 / zeta, reaches the gimbal's stop through the deadband and resolution before the
  // linear boundary itself.
  const double gain_tolerance = std::max(0.01, 0.01 * gm);
  if (gain_hi >= gain_cap) {
    std::printf(
        "%s: gain margin: linear x%.3f, the loop grows less than %.1f e-folds up to x%.3f: "
        "the SIL holds there: %s\n",
        a.name.c_str(), gm, kEfolds, gain_cap, lost(gain_cap, false) ? "no" : "yes");
    EXPECT_FALSE(lost(gain_cap, false));
  } else {
    const double sil_gain = first_loss(1.0, std::max(4.0, gain_hi + 0.5), 0.01, false);
    std::printf("%s: gain margin: linear x%.3f (band to x%.3f), SIL first loss x%.3f\n",
                a.name.c_str(), gm, gain_hi, sil_gain);
    EXPECT_GE(sil_gain, gm - gain_tolerance);
    EXPECT_LE(sil_gain, gain_hi + 0.01);
  }
}

TEST(Margins, SilFirstLossOfControlAgreesWithTheLinearMargins) {
  ExpectFirstLossWithinTheLinearBand(DefaultAirframe(), DefaultGains());
}

// The same on every airframe of the tuning corpus (data/corpus.txt), with its committed header.
TEST(Margins, SilFirstLossAgreesWithTheLinearMarginsOnEveryCorpusAirframe) {
  std::ifstream list(TVC_DATA_DIR "/corpus.txt");
  ASSERT_TRUE(list) << "data/corpus.txt";
  std::string line;
  int count = 0;
  while (std::getline(list, line)) {
    std::istringstream in(line.substr(0, line.find('#')));
    std::string airframe, header;
    if (!(in >> airframe >> header)) continue;
    SCOPED_TRACE(airframe);
    ++count;
    const Airframe a = LoadAirframe(TVC_DATA_DIR "/" + airframe);
    const fw::Config config = ConfigFromHeader(ReadGainsHeader(TVC_DATA_DIR "/" + header));
    ExpectFirstLossWithinTheLinearBand(a, config);
  }
  EXPECT_GE(count, 2);
}

}  // namespace
}  // namespace tvc::tuner
