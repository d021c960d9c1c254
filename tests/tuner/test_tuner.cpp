// Monte Carlo, objectives and the tuner: determinism across threads, penalties, bad input.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/campaign/objective.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/tune/optimize.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;

Airframe DefaultAirframe() { return LoadAirframe(TVC_DATA_DIR "/airframes/default.toml"); }
Scenario DefaultScenario() { return LoadScenario(TVC_DATA_DIR "/scenarios/default.toml"); }

SilOptions ToApogee() {
  SilOptions o;
  o.stop = StopAt::kApogee;
  return o;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(MonteCarlo, OneAndTwoThreadsGiveTheSameFlightsBitForBit) {
  const Airframe a = DefaultAirframe();
  const Scenario s = DefaultScenario();
  const FlightSet set = MakeFlightSet(s, 42, 0, 8);
  const fw::Config c = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  const std::vector<FlightMetrics> one = FlyAll(a, c, set, ToApogee(), 1);
  const std::vector<FlightMetrics> two = FlyAll(a, c, set, ToApogee(), 2);
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(SameBits(one[i].tilt_rms_deg, two[i].tilt_rms_deg)) << i;
    EXPECT_TRUE(SameBits(one[i].apogee_m, two[i].apogee_m)) << i;
    EXPECT_TRUE(SameBits(one[i].drift_at_apogee_m, two[i].drift_at_apogee_m)) << i;
  }
}

TEST(MonteCarlo, ResetFlightsAreTheSameOnOneAndTwoThreads) {
  // fc_reset drawn per flight from (seed, i): the reset tick, and so the flight, is the same
  // whichever thread flies it.
  const Airframe a = DefaultAirframe();
  const Scenario s = LoadScenario(TVC_DATA_DIR "/scenarios/default.toml", {"faults.fc_reset=0.5"});
  const FlightSet set = MakeFlightSet(s, 42, 0, 8);
  const fw::Config c = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  SilOptions o;
  o.stop = StopAt::kLanding;
  const std::vector<FlightMetrics> one = FlyAll(a, c, set, o, 1);
  const std::vector<FlightMetrics> two = FlyAll(a, c, set, o, 2);
  ASSERT_EQ(one.size(), two.size());
  int reset = 0;
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].faults, two[i].faults) << i;
    reset += one[i].faults != 0;
    ASSERT_EQ(one[i].event_count, two[i].event_count) << i;
    for (int e = 0; e < one[i].event_count; ++e)
      EXPECT_TRUE(SameBits(one[i].events[static_cast<size_t>(e)].t_s,
                           two[i].events[static_cast<size_t>(e)].t_s))
          << i;
    EXPECT_TRUE(SameBits(one[i].landing_x_m, two[i].landing_x_m)) << i;
  }
  EXPECT_GT(reset, 0);
  EXPECT_LT(reset, 8);
}

TEST(MonteCarlo, FlightIDependsOnlyOnSeedAndI) {
  const Scenario s = DefaultScenario();
  const FlightSet a = MakeFlightSet(s, 7, 0, 5);
  const FlightSet b = MakeFlightSet(s, 7, 3, 2);  // flights 3 and 4 alone
  EXPECT_EQ(a.draws[3].wind.speed_mps, b.draws[0].wind.speed_mps);
  EXPECT_EQ(a.draws[4].vehicle.misalignment_rad, b.draws[1].vehicle.misalignment_rad);
  EXPECT_NE(a.draws[0].wind.speed_mps, a.draws[1].wind.speed_mps);
}

TEST(MonteCarlo, SummaryStatistics) {
  const Stat s = Summarise({4.0, 1.0, 3.0, 2.0, 5.0});
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_DOUBLE_EQ(s.p95, 4.8);  // linear between the 4th and 5th order statistics
}

TEST(Objective, FailedFlightsArePenalisedAndSaturationCosts) {
  Objective o;
  FlightMetrics good;
  good.tilt_rms_deg = 1.0;
  good.tilt_max_deg = 2.0;
  FlightMetrics saturated = good;
  saturated.gimbal_saturated_fraction = 0.5;
  FlightMetrics lost = good;
  lost.loss_of_control = true;
  EXPECT_DOUBLE_EQ(FlightScore(o, good), 1.0);
  EXPECT_DOUBLE_EQ(FlightScore(o, saturated), 1.0 + 0.5 * o.saturation_penalty_deg);
  EXPECT_DOUBLE_EQ(FlightScore(o, lost), o.failure_penalty_deg);
  o.kind = ObjectiveKind::kTiltMax;
  EXPECT_DOUBLE_EQ(Score(o, {good, good}), 2.0);
}

TEST(Objective, UnknownNamesAreRejectedWithTheKnownOnes) {
  EXPECT_EQ(ParseObjective("tilt_p95"), ObjectiveKind::kTiltP95);
  try {
    ParseObjective("wobble");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tilt_rms"), std::string::npos);
  }
}

TEST(Tuner, BoundsOutOfOrderAreRejected) {
  // No search range is out of order, empty, non-positive or not finite: it cannot be built.
  EXPECT_THROW(SearchBounds(5.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SearchBounds(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SearchBounds(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SearchBounds(1.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(MarginLimits(-1.0, 40.0, 2.0), std::invalid_argument);
  EXPECT_THROW(MarginLimits(6.0, 180.0, 2.0), std::invalid_argument);
  EXPECT_THROW(MarginLimits(6.0, 40.0, std::nan("")), std::invalid_argument);
  EXPECT_NO_THROW(MarginLimits(0.0, 0.0, 0.0));  // every limit off
  TuningBounds b;
  b.kd = {1.0, 2e4};  // beyond the header's range of Kd, (0, 1e4]
  EXPECT_THROW(CheckBoundsWithinFigures(b), std::runtime_error);
  EXPECT_THROW(CheckAlgorithm("simulated_annealing"), std::runtime_error);
}

TuneOptions Small(int threads) {
  TuneOptions o;
  o.flights = 3;
  o.validation_flights = 3;
  o.max_evals = 10;
  o.seed = 5;
  o.threads = threads;
  o.sil = ToApogee();
  return o;
}

// The same run on 1 and 2 threads writes the same header, byte for byte.
TEST(Tuner, SameSeedSameHeaderOnOneOrTwoThreads) {
  const Airframe a = DefaultAirframe();
  const Scenario s = DefaultScenario();
  const Gains start = GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  std::string text[2];
  for (int threads : {1, 2}) {
    const TuneResult r = Tune(a, s, start, Small(threads), nullptr, nullptr);
    ASSERT_TRUE(r.validated);
    EXPECT_LE(r.best_training, r.start_training);  // the start is the first candidate
    Provenance p;
    p.training_score = r.best_training;
    p.validation_score = r.best_validation;
    text[threads - 1] = FormatGainsHeader(MakeGainsHeader(a, r.best, p));
  }
  EXPECT_EQ(text[0], text[1]);
}

// The integral limit is searched only when [tuning] integral_limit gives bounds; otherwise every
// candidate flies the firmware's fallback, and the search is the four gains'.
TEST(Tuner, TheIntegralLimitIsATuningVariableOnlyWhenBounded) {
  const Airframe a = DefaultAirframe();
  const Scenario s = DefaultScenario();
  const Gains start = GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  EXPECT_EQ(start.integral_limit_radps2, 8.0);  // the reference header leaves it out
  EXPECT_FALSE(a.tuning.integral_limit.has_value());
  EXPECT_EQ(SearchedFigures(a.tuning).size(), 4u);
  TuneOptions o = Small(1);
  o.bounds = a.tuning;
  for (const TraceEntry& t : Tune(a, s, start, o, nullptr, nullptr).trace)
    EXPECT_EQ(t.gains.integral_limit_radps2, 8.0);

  const Airframe tuned =
      LoadAirframe(TVC_DATA_DIR "/airframes/default.toml", {"tuning.integral_limit=[2.0, 20.0]"});
  ASSERT_TRUE(tuned.tuning.integral_limit.has_value());
  EXPECT_EQ(SearchedFigures(tuned.tuning).size(), 5u);
  o.bounds = tuned.tuning;
  const TuneResult r = Tune(tuned, s, start, o, nullptr, nullptr);
  bool moved = false;
  for (const TraceEntry& t : r.trace) {
    EXPECT_GE(t.gains.integral_limit_radps2, 2.0 * (1.0 - 1e-12));
    EXPECT_LE(t.gains.integral_limit_radps2, 20.0 * (1.0 + 1e-12));
    moved = moved || t.gains.integral_limit_radps2 != 8.0;
  }
  EXPECT_TRUE(moved);
  // Bounds outside the figure's own range, or out of order, are refused naming the key.
  TuningBounds b;
  b.integral_limit = SearchBounds(1.0, 2e4);
  EXPECT_NE(ErrorOf([&] { CheckBoundsWithinFigures(b); }).find("tuning.integral_limit: bounds"),
            std::string::npos);
  EXPECT_THROW(
      LoadAirframe(TVC_DATA_DIR "/airframes/default.toml", {"tuning.integral_limit=[5.0, 3.0]"}),
      std::runtime_error);
}

TEST(Tuner, AStopRequestEndsTheSearchWithTheBestSoFarAndNoValidation) {
  const Airframe a = DefaultAirframe();
  const Scenario s = DefaultScenario();
  const Gains start = GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  std::atomic<bool> stop{true};
  const TuneResult r = Tune(a, s, start, Small(1), &stop, nullptr);
  EXPECT_TRUE(r.interrupted);
  EXPECT_FALSE(r.validated);
  EXPECT_EQ(r.best.kp_per_s2, start.kp_per_s2);
}

// One source for the servo rate: the airframe's gimbal.update_hz, through the header. (That the
// header reads back into the configuration a candidate is scored with, every figure of it:
// ConfigTable.ConfigToHeaderTextToConfigIsTheIdentity.)
TEST(Gains, TheServoRateIsTheAirframes) {
  const Airframe a = DefaultAirframe();
  const Gains g{120.0, 80.0, 14.0, 20.0};
  const fw::Config flashed =
      ConfigFromHeader(ParseGainsHeader(FormatGainsHeader(MakeGainsHeader(a, g, {})), "test"));
  EXPECT_EQ(flashed.servo_update_hz, static_cast<float>(a.gimbal.update_hz));
  Airframe analog = a;
  analog.gimbal.update_hz = 50.0;
  EXPECT_EQ(ConfigForAirframe(analog, g).servo_update_hz, 50.0f);
  EXPECT_EQ(std::string(flashed.provenance).rfind("tool=tvc-tune ", 0), 0u);
}

}  // namespace
}  // namespace tvc::tuner
