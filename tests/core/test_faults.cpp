// Fault injection: the per-flight draw, the injector's effect on the samples, and SIL flights
// with every kind, judged against the truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core_test_util.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/faults.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/config.hpp"

namespace tvc {
namespace {

FaultScenario AllKinds(double probability) {
  FaultScenario f;
  for (int k = 0; k < kFaultKindCount; ++k)
    if (FaultSupported(static_cast<FaultKind>(k)))
      f.kinds[static_cast<size_t>(k)].probability = probability;
  return f;
}

TEST(Faults, DrawDependsOnlyOnSeedAndFlightAndEachKindOnItsOwn) {
  const FaultScenario all = AllKinds(0.5);
  FaultScenario one = all;
  one.kinds[static_cast<size_t>(FaultKind::kBaroStuck)].probability = 0.0;
  int active = 0;
  for (uint64_t i = 0; i < 200; ++i) {
    const FaultDraw a = SampleFaults(all, 3, i);
    const FaultDraw b = SampleFaults(all, 3, i);
    const FaultDraw c = SampleFaults(one, 3, i);
    EXPECT_EQ(a.mask(), b.mask());
    EXPECT_FALSE(c[FaultKind::kBaroStuck].active);
    for (int k = 0; k < kFaultKindCount; ++k) {
      const auto kind = static_cast<FaultKind>(k);
      if (kind == FaultKind::kBaroStuck) continue;
      // Switching one kind off leaves every other kind's draw as it was.
      EXPECT_EQ(a[kind].active, c[kind].active);
      EXPECT_EQ(a[kind].onset_s, c[kind].onset_s);
      if (!a[kind].active) continue;
      ++active;
      EXPECT_GE(a[kind].onset_s, 1.0);
      EXPECT_LT(a[kind].onset_s, 20.0);
      EXPECT_GE(a[kind].end_s - a[kind].onset_s, 0.5);
      EXPECT_LT(a[kind].end_s - a[kind].onset_s, 5.0);
    }
    EXPECT_GE(a[FaultKind::kFcReset].reset_fraction, 0.0);
    EXPECT_LT(a[FaultKind::kFcReset].reset_fraction, 1.0);
    EXPECT_EQ(a[FaultKind::kFcReset].reset_fraction, b[FaultKind::kFcReset].reset_fraction);
  }
  // 13 kinds at p = 0.5 over 200 flights: 1300 expected, binomial sigma 25.5; 5 sigma.
  EXPECT_NEAR(active, 1300, 128);
  EXPECT_EQ(SampleFaults(FaultScenario{}, 3, 0).mask(), 0u);
}

TEST(Faults, ForcedKindKeepsTheDrawnWindow) {
  const FaultScenario all = AllKinds(1.0);
  for (uint64_t i = 0; i < 20; ++i) {
    FaultDraw forced;
    ForceFault(all, 5, i, FaultKind::kImuFreeze, forced);
    const FaultDraw drawn = SampleFaults(all, 5, i);
    EXPECT_EQ(forced.mask(), 1u << static_cast<int>(FaultKind::kImuFreeze));
    EXPECT_EQ(forced[FaultKind::kImuFreeze].onset_s, drawn[FaultKind::kImuFreeze].onset_s);
    EXPECT_EQ(forced[FaultKind::kImuFreeze].end_s, drawn[FaultKind::kImuFreeze].end_s);
  }
}

fw::Inputs Sample(float altitude, float gyro_x) {
  fw::Inputs in{};
  in.imu.accel_mps2[2] = 9.8f;
  in.imu.gyro_radps[0] = gyro_x;
  in.imu.quat_wxyz[0] = 1.0f;
  in.imu.valid = true;
  in.baro = {altitude, true, true};
  return in;
}

TEST(Faults, InjectorActsOnlyInsideItsWindow) {
  FaultDraw d;
  FaultScenario s;
  for (FaultKind k : {FaultKind::kBaroStuck, FaultKind::kImuFreeze, FaultKind::kLoopOverrun})
    ForceFault(s, 1, 0, k, d);
  d[FaultKind::kBaroStuck].onset_s = d[FaultKind::kImuFreeze].onset_s = 1.0;
  d[FaultKind::kBaroStuck].end_s = d[FaultKind::kImuFreeze].end_s = 2.0;
  d[FaultKind::kLoopOverrun].onset_s = 3.0;
  d[FaultKind::kLoopOverrun].end_s = 13.0;
  FaultInjector inj(d);
  int skipped = 0;
  for (int k = 0; k < 1500; ++k) {
    const double t = 0.01 * k;
    fw::Inputs in = Sample(static_cast<float>(t), static_cast<float>(t));
    inj.Sensors(t, in);
    if (t < 1.0 || t >= 2.0) {
      EXPECT_FLOAT_EQ(in.baro.altitude_m, static_cast<float>(t));
      EXPECT_FLOAT_EQ(in.imu.gyro_radps[0], static_cast<float>(t));
    } else {  // held at the last reading before onset (the barometer) and at onset (the IMU)
      EXPECT_NEAR(in.baro.altitude_m, 0.99f, 1e-5f) << t;
      EXPECT_NEAR(in.imu.gyro_radps[0], 1.0f, 1e-5f) << t;
    }
    if (inj.SkipTick(t)) {
      ++skipped;
      EXPECT_TRUE(t >= 3.0 && t < 13.0) << t;
    }
  }
  // 1000 ticks in the window at loop_overrun_fraction 0.5: sigma 15.8, 5 sigma.
  EXPECT_NEAR(skipped, 500, 80);
}

TEST(Faults, EveryKindAloneNeverFiresEarlyOrOnThePadNorMissesADeployment) {
  // Each injectable kind alone on three flights of the default disturbances, flown to landing:
  // none of them takes out both the barometer and the IMU for long (i2c_failure drops half the
  // reads of each), so every deployment must come, and none early.
  const Airframe a = test::DefaultAirframe();
  const Scenario s = test::ClubFieldScenario();
  FaultScenario fs;
  SilOptions o;
  o.stop = StopAt::kLanding;
  int flights = 0;
  for (int k = 0; k < kFaultKindCount; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    if (!FaultSupported(kind)) continue;
    for (uint64_t i = 0; i < 3; ++i) {
      Disturbances d = SampleDisturbances(s, 31, static_cast<uint64_t>(3 * k) + i);
      ForceFault(fs, 31, static_cast<uint64_t>(3 * k) + i, kind, d.faults);
      const FlightMetrics m = FlySil(a, fw::DefaultConfig(), d, o).metrics;
      SCOPED_TRACE(std::string(FaultName(kind)) + " flight " + std::to_string(i));
      ++flights;
      EXPECT_EQ(m.faults, 1u << k);
      EXPECT_FALSE(m.pyro_on_pad);
      EXPECT_TRUE(m.landed);
      EXPECT_EQ(m.drogue, Deployment::kOnTime);
      EXPECT_NE(m.main, Deployment::kMissed);
      EXPECT_NE(m.main, Deployment::kEarly);
      EXPECT_FALSE(m.loss_of_control);
    }
  }
  EXPECT_EQ(flights, 39);
}

int CountEvents(const FlightMetrics& m, const char* name) {
  int n = 0;
  for (int i = 0; i < m.event_count; ++i)
    n += std::string(m.events[static_cast<size_t>(i)].name) == name;
  return n;
}

double EventTime(const FlightMetrics& m, const char* name) {
  for (int i = 0; i < m.event_count; ++i)
    if (std::string(m.events[static_cast<size_t>(i)].name) == name)
      return m.events[static_cast<size_t>(i)].t_s;
  return std::nan("");
}

TEST(Faults, AResetInFlightResetsOnceAndStillDeploysOnTime) {
  // fc_reset at probability 1: every flight resets once, at a tick drawn over the whole flight
  // (pad included), resumes from its saved flight and deploys both chutes on time; flown again
  // it gives the same flight, and the draw depends only on (seed, flight).
  const Airframe a = test::DefaultAirframe();
  const Scenario s = test::ClubFieldScenario();
  FaultScenario fs;
  fs.kinds[static_cast<size_t>(FaultKind::kFcReset)].probability = 1.0;
  SilOptions o;
  o.stop = StopAt::kLanding;
  double earliest = 1e9, latest = -1e9;
  for (uint64_t i = 0; i < 6; ++i) {
    SCOPED_TRACE("flight " + std::to_string(i));
    Disturbances d = SampleDisturbances(s, 17, i);
    d.faults = SampleFaults(fs, 17, i);
    ASSERT_EQ(d.faults.mask(), 1u << static_cast<int>(FaultKind::kFcReset));
    EXPECT_EQ(SampleFaults(fs, 17, i)[FaultKind::kFcReset].reset_fraction,
              d.faults[FaultKind::kFcReset].reset_fraction);
    const FlightMetrics m = FlySil(a, fw::DefaultConfig(), d, o).metrics;
    EXPECT_EQ(m.faults, 1u << static_cast<int>(FaultKind::kFcReset));
    EXPECT_EQ(CountEvents(m, "RESET"), 1);
    EXPECT_TRUE(m.landed);
    EXPECT_FALSE(m.pyro_on_pad);
    EXPECT_FALSE(m.loss_of_control);
    EXPECT_EQ(m.drogue, Deployment::kOnTime);
    EXPECT_EQ(m.main, Deployment::kOnTime);
    EXPECT_EQ(CountEvents(m, "PYRO_DROGUE"), 1);
    const double t = EventTime(m, "RESET");
    EXPECT_LE(t, m.flight_time_s);
    earliest = std::min(earliest, t);
    latest = std::max(latest, t);
    const FlightMetrics again = FlySil(a, fw::DefaultConfig(), d, o).metrics;
    ASSERT_EQ(again.event_count, m.event_count);
    for (int e = 0; e < m.event_count; ++e)
      EXPECT_EQ(again.events[static_cast<size_t>(e)].t_s, m.events[static_cast<size_t>(e)].t_s);
    EXPECT_EQ(again.landing_x_m, m.landing_x_m);
    EXPECT_EQ(again.apogee_m, m.apogee_m);
  }
  EXPECT_LT(earliest, latest);  // not one fixed time
  // The same flight with the tick given by hand (the --reset-trials hook) is left alone.
  Disturbances d = SampleDisturbances(s, 17, 0);
  d.faults = SampleFaults(fs, 17, 0);
  SilOptions given = o;
  given.test.reset_at_tick = 5;
  const FlightMetrics m = FlySil(a, fw::DefaultConfig(), d, given).metrics;
  EXPECT_EQ(CountEvents(m, "RESET"), 1);
  EXPECT_LT(EventTime(m, "RESET"), 0.0);  // on the pad
}

TEST(Faults, StackedFaultsThatFiredTheDrogueEarly) {
  // Flights of data/scenarios/faults.toml's kind of draw that fired the drogue early:
  // (1) a stuck barometer with spikes among its readings (seed 13, flight 195 of the mixed
  // campaign): the spikes broke every run of identical readings, so the stuck one was never
  // caught and its constant height stopped the filter 1.7 s before apogee; the median's runs
  // catch it, and it stays caught until readings move again. (2) A stuck barometer alone whose
  // gated readings before the detector caught it left a run of rejections behind (seed 12,
  // flight 1633 of `--faults all`): the restart when the readings moved again took its speed
  // over the stuck stretch, and the drogue fired under power at 71 m.
  const Airframe a = test::DefaultAirframe();
  SilOptions o;
  o.stop = StopAt::kLanding;
  {
    Scenario s = test::ClubFieldScenario();
    Disturbances d = SampleDisturbances(s, 13, 195);
    FaultScenario fs;
    fs.baro_spike_m = 100.0;
    fs.baro_spike_fraction = 0.3;
    ForceFault(fs, 13, 195, FaultKind::kBaroStuck, d.faults);
    ForceFault(fs, 13, 195, FaultKind::kBaroSpike, d.faults);
    // Stuck from 11.0 s for 3 s, spikes from 12.0 s for 2 s (apogee about 14-17 s).
    d.faults[FaultKind::kBaroStuck].onset_s = 11.0;
    d.faults[FaultKind::kBaroStuck].end_s = 14.0;
    d.faults[FaultKind::kBaroSpike].onset_s = 12.0;
    d.faults[FaultKind::kBaroSpike].end_s = 14.0;
    const FlightMetrics m = FlySil(a, fw::DefaultConfig(), d, o).metrics;
    SCOPED_TRACE("stuck with spikes");
    EXPECT_NE(m.drogue, Deployment::kEarly);
    EXPECT_NE(m.drogue, Deployment::kMissed);
    EXPECT_NE(m.main, Deployment::kMissed);
    EXPECT_NE(m.main, Deployment::kEarly);
  }
  {
    Scenario s = test::ClubFieldScenario();
    Disturbances d = SampleDisturbances(s, 12, 1633);
    ForceFault(FaultScenario{}, 12, 1633, FaultKind::kBaroStuck, d.faults);
    const FlightMetrics m = FlySil(a, fw::DefaultConfig(), d, o).metrics;
    SCOPED_TRACE("stuck in the boost");
    EXPECT_EQ(m.drogue, Deployment::kOnTime);
    EXPECT_NE(m.main, Deployment::kMissed);
    EXPECT_NE(m.main, Deployment::kEarly);
  }
}

TEST(Faults, AFailingLogSinkChangesNothingButTheLog) {
  const Airframe a = test::DefaultAirframe();
  const Scenario s = test::ClubFieldScenario();
  SilOptions o;
  o.stop = StopAt::kApogee;
  o.record_log = true;
  Disturbances d = SampleDisturbances(s, 8, 2);
  const FlightRecord clean = FlySil(a, fw::DefaultConfig(), d, o);
  ForceFault(FaultScenario{}, 8, 2, FaultKind::kSdFailure, d.faults);
  FaultWindow& w = d.faults[FaultKind::kSdFailure];
  w.onset_s = 5.0;
  w.end_s = 8.0;
  const FlightRecord failed = FlySil(a, fw::DefaultConfig(), d, o);
  ASSERT_EQ(clean.metrics.event_count, failed.metrics.event_count);
  for (int i = 0; i < clean.metrics.event_count; ++i) {
    EXPECT_STREQ(clean.metrics.events[static_cast<size_t>(i)].name,
                 failed.metrics.events[static_cast<size_t>(i)].name);
    EXPECT_EQ(clean.metrics.events[static_cast<size_t>(i)].t_s,
              failed.metrics.events[static_cast<size_t>(i)].t_s);
  }
  EXPECT_EQ(clean.metrics.tilt_rms_deg, failed.metrics.tilt_rms_deg);
  // The rows of the failure are lost, and up to a second after it (the retry interval): one
  // row per 10 ms tick.
  const auto rows = [](const std::string& log) {
    return static_cast<double>(std::count(log.begin(), log.end(), '\n'));
  };
  const double lost = rows(clean.log) - rows(failed.log);
  const double window = (w.end_s - w.onset_s) * 100.0;
  EXPECT_GE(lost, window - 1.0);
  EXPECT_LE(lost, window + 101.0);
}

}  // namespace
}  // namespace tvc
