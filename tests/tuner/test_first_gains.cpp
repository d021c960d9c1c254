// Starting gains from an airframe's own figures (tune/first_gains.hpp), and a start that misses
// the margins never standing in a feasible winner's way (tune/optimize.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/tune/first_gains.hpp"
#include "tvc/tuner/tune/optimize.hpp"

namespace tvc::tuner {
namespace {

Scenario DefaultScenario() { return LoadScenario(TVC_DATA_DIR "/scenarios/default.toml"); }

std::vector<std::string> CorpusAirframes() {
  std::ifstream list(TVC_DATA_DIR "/corpus.txt");
  std::vector<std::string> out;
  std::string line;
  while (std::getline(list, line)) {
    std::istringstream in(line.substr(0, line.find('#')));
    std::string airframe;
    if (in >> airframe) out.push_back(TVC_DATA_DIR "/" + airframe);
  }
  return out;
}

// The rule as first_gains.hpp states it, from the airframe's loop timing: the dead time, the
// crossover where it costs 20 deg, the PD lead of 70 deg there, the least stiffness cancelled.
TEST(FirstGains, TheRuleIsTheStatedLoopShape) {
  const Airframe a = LoadAirframe(TVC_DATA_DIR "/airframes/finless_F39T.toml");
  const Scenario s = DefaultScenario();
  const Gains fallback = GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  const fw::Config base = ConfigForAirframe(a, fallback);
  const FirstGainsReport r = FirstGains(a, s, base, fallback, a.tuning);
  const LoopTiming t = TimingFor(a, s, base, 0.0);
  const double T = 1.0 / t.control_rate_hz;
  const double cutoff = 0.8 * 0.5 * t.control_rate_hz;
  const double tau = (t.sensor_latency_ticks + 1) * T + t.time_constant_s +
                     std::sqrt(2.0) / (2.0 * std::numbers::pi * cutoff);
  EXPECT_NEAR(r.dead_time_s, tau, 1e-12);
  const double wc = 0.35 / tau;
  EXPECT_NEAR(r.crossover_hz, wc / (2.0 * std::numbers::pi), 1e-12);
  double least = std::numeric_limits<double>::infinity();
  for (const FlightCondition& c : NominalConditions(a, base))
    least = std::min(least, c.aero_stiffness_per_s2);
  ASSERT_LT(least, 0.0);  // finless: the airframe diverges by itself
  const double lead = 70.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(r.gains.kp_per_s2, wc * wc * std::cos(lead) - least, 1e-9);
  EXPECT_NEAR(r.gains.kd_per_s, wc * std::sin(lead), 1e-12);
  EXPECT_NEAR(r.gains.ki_per_s3, 0.1 * wc * r.gains.kp_per_s2, 1e-9);
  EXPECT_EQ(r.gains.cutoff_hz, cutoff);
  EXPECT_EQ(r.gains.integral_limit_radps2, fallback.integral_limit_radps2);  // left alone
}

// On every corpus airframe the rule's gains close a stable loop at rail exit, max q and burnout:
// a start the search can improve on, not one it must first rescue.
TEST(FirstGains, CloseAStableLoopOnEveryCorpusAirframe) {
  const Scenario s = DefaultScenario();
  const Gains fallback = GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  const std::vector<std::string> corpus = CorpusAirframes();
  ASSERT_GE(corpus.size(), 6u);
  for (const std::string& path : corpus) {
    SCOPED_TRACE(path);
    const Airframe a = LoadAirframe(path);
    const fw::Config base = ConfigForAirframe(a, fallback);
    const FirstGainsReport r = FirstGains(a, s, base, fallback, a.tuning);
    const MarginReport m =
        MarginsAtKeyConditions(a, s, WithGains(base, r.gains, "first gains"), 0.0);
    for (const Margins& x : m.margins) EXPECT_TRUE(x.stable) << x.spectral_radius;
  }
}

// A small tuning run on `a`'s own bounds and margin limits, one thread, to apogee.
TuneOptions Small(const Airframe& a, int flights, int max_evals) {
  TuneOptions o;
  o.flights = flights;
  o.validation_flights = flights;
  o.max_evals = max_evals;
  o.threads = 1;
  o.bounds = a.tuning;
  o.margin_limits = a.margin_limits;
  o.sil.stop = StopAt::kApogee;
  return o;
}

// The finless airframe from the default rocket's tuned header: that start misses the margins
// there, so it is flown and reported but the winner is the best feasible candidate flown.
TEST(Tuner, AStartThatMissesTheMarginsNeverStandsInForTheWinner) {
  const Airframe a = LoadAirframe(TVC_DATA_DIR "/airframes/finless_F39T.toml");
  const Scenario s = DefaultScenario();
  const Gains start = GainsFromHeader(ReadGainsHeader(TVC_DATA_DIR "/examples/default_gains.h"));
  TuneOptions o = Small(a, 4, 20);
  o.seed = 3;
  const TuneResult r = Tune(a, s, start, o, nullptr, nullptr);
  ASSERT_FALSE(r.start_feasible);
  ASSERT_TRUE(r.best_feasible);
  EXPECT_TRUE(r.best_margins.meets(a.margin_limits));
  EXPECT_FALSE(r.start_margins.meets(a.margin_limits));
  double best_feasible = std::numeric_limits<double>::infinity();
  for (const TraceEntry& t : r.trace)
    if (t.shortfall <= 0.0) best_feasible = std::min(best_feasible, t.score);
  EXPECT_EQ(r.best_training, best_feasible);
  EXPECT_TRUE(r.diagnosis.empty());
}

// No gains meet the margins on the shipped finless.toml (the default rocket without its fins:
// its gimbal holds 1.7 deg of angle of attack at max q): the result says which limit binds and
// gives the authority and actuator figures.
TEST(Tuner, NoFeasibleCandidateGivesADiagnosis) {
  const Airframe a = LoadAirframe(TVC_DATA_DIR "/airframes/finless.toml");
  const Scenario s = DefaultScenario();
  const Gains start = GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  const TuneResult r = Tune(a, s, start, Small(a, 2, 6), nullptr, nullptr);
  ASSERT_FALSE(r.best_feasible);
  ASSERT_GE(r.diagnosis.size(), 3u);
  EXPECT_EQ(r.diagnosis[0].rfind("binding: ", 0), 0u) << r.diagnosis[0];
  EXPECT_NE(r.diagnosis[0].find("max_q"), std::string::npos) << r.diagnosis[0];
  EXPECT_NE(r.diagnosis[1].find("T l = "), std::string::npos) << r.diagnosis[1];
  EXPECT_NE(r.diagnosis[1].find("destabilising"), std::string::npos) << r.diagnosis[1];
  EXPECT_NE(r.diagnosis[2].find("servo bandwidth 6.37 Hz"), std::string::npos) << r.diagnosis[2];
}

}  // namespace
}  // namespace tvc::tuner
