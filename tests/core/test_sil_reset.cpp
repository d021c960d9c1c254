// A reset of the flight computer in flight (SilOptions::test.reset_at_tick): it resumes from the
// flight it saved, fires no pyro early and still deploys; a reset on the pad stays safe.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core_test_util.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/config.hpp"

namespace tvc {
namespace {

const FlightEvent* Find(const FlightMetrics& m, const std::string& name) {
  for (int i = 0; i < m.event_count; ++i)
    if (name == m.events[static_cast<size_t>(i)].name) return &m.events[static_cast<size_t>(i)];
  return nullptr;
}

TEST(SilReset, AResetAnywhereResumesWithoutAnEarlyPyroAndStillDeploys) {
  const Airframe a = test::DefaultAirframe();
  const fw::Config c = fw::DefaultConfig();
  Scenario s = test::ClubFieldScenario();
  s.nominal = true;
  const Disturbances d = SampleDisturbances(s, 7, 0);
  SilOptions o;
  const long pad = std::lround(PadTime(c, d, o) * 100.0);
  const FlightRecord ref = FlySil(a, c, d, o);
  ASSERT_FALSE(ref.metrics.failed());
  const FlightEvent* ref_drogue = Find(ref.metrics, "PYRO_DROGUE");
  ASSERT_NE(ref_drogue, nullptr);
  // Pad, early boost, sustain, coast, just before apogee, under the drogue, under the main.
  const double at_s[] = {-1.0,
                         0.5,
                         3.0,
                         10.0,
                         ref_drogue->t_s - 0.5,
                         ref_drogue->t_s + 3.0,
                         Find(ref.metrics, "PYRO_MAIN")->t_s + 2.0};
  for (double t : at_s) {
    o.test.reset_at_tick = pad + std::lround(t * 100.0);
    o.record_log = true;
    const FlightRecord r = FlySil(a, c, d, o);
    const FlightMetrics& m = r.metrics;
    ASSERT_NE(Find(m, "RESET"), nullptr) << t;
    // pyro_fault: the drogue before apogee - 1.5 s or missed, the main before the drogue or
    // missed, a pyro on the pad.
    EXPECT_FALSE(m.pyro_fault) << "reset at " << t << " s";
    EXPECT_TRUE(m.landed) << t;
    const FlightEvent* drogue = Find(m, "PYRO_DROGUE");
    ASSERT_NE(drogue, nullptr) << t;
    EXPECT_GE(drogue->t_s, m.t_apogee_s - 1.5) << t;
    EXPECT_NE(Find(m, "PYRO_MAIN"), nullptr) << t;
    // One log: one header, and after an in-flight reset the '#' line saying what was resumed.
    EXPECT_EQ(r.log.find("# tvc-flight-log 1"), 0u);
    EXPECT_EQ(r.log.find("# tvc-flight-log 1", 1), std::string::npos) << t;
    const bool resumed = r.log.find("# resumed after a reset: ") != std::string::npos;
    EXPECT_EQ(resumed, t > 0.0) << t;
  }
}

// The vertical filter after a resume in the coast: restarted on a noisy barometer (5 m RMS, the
// noise measured on the pad carried in the saved record), it decides apogee only once its speed
// has settled, inside the drogue window.
TEST(SilReset, TheVerticalFilterRestartsOnANoisyBarometer) {
  const Airframe a = test::DefaultAirframe();
  const fw::Config c = fw::DefaultConfig();
  Scenario s = test::ClubFieldScenario();
  s.nominal = true;
  s.sensors.baro_noise = true;
  s.sensors.baro_noise_m = 5.0;
  const Disturbances d = SampleDisturbances(s, 3, 0);
  SilOptions o;
  const long pad = std::lround(PadTime(c, d, o) * 100.0);
  for (double t : {8.0, 11.0, 14.0, 16.0}) {
    o.test.reset_at_tick = pad + std::lround(t * 100.0);
    const FlightMetrics m = FlySil(a, c, d, o).metrics;
    ASSERT_NE(Find(m, "RESET"), nullptr) << t;
    EXPECT_FALSE(m.pyro_fault) << "reset at " << t << " s";
    EXPECT_EQ(m.drogue, Deployment::kOnTime) << t;
    EXPECT_EQ(m.main, Deployment::kOnTime) << t;
  }
}

}  // namespace
}  // namespace tvc
