// Software in the loop: the flight software flown in the simulator, judged against the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core_test_util.hpp"
#include "tvc/core/atmosphere.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/config.hpp"

namespace tvc {
namespace {

Scenario Nominal() {
  Scenario s = test::ClubFieldScenario();
  s.nominal = true;
  return s;
}

const FlightEvent* Find(const FlightMetrics& m, const std::string& name) {
  for (int i = 0; i < m.event_count; ++i)
    if (name == m.events[static_cast<size_t>(i)].name) return &m.events[static_cast<size_t>(i)];
  return nullptr;
}

TEST(Sil, NominalFlightReachesEveryStateInOrderAndFiresThePyrosWhereItShould) {
  const Airframe a = test::DefaultAirframe();
  SilOptions o;
  o.record_truth = true;
  const FlightRecord r = FlySil(a, fw::DefaultConfig(), SampleDisturbances(Nominal(), 7, 0), o);
  const FlightMetrics& m = r.metrics;
  ASSERT_TRUE(m.finite);
  ASSERT_TRUE(m.landed);
  EXPECT_FALSE(m.failed());

  const char* order[] = {"ASCENT", "CRUISE", "DROGUE", "MAIN", "GROUND"};
  double last_t = -1e9;
  for (const char* name : order) {
    const FlightEvent* e = Find(m, name);
    ASSERT_NE(e, nullptr) << name;
    EXPECT_GT(e->t_s, last_t) << name;
    last_t = e->t_s;
  }
  const FlightEvent* drogue = Find(m, "PYRO_DROGUE");
  const FlightEvent* main = Find(m, "PYRO_MAIN");
  ASSERT_NE(drogue, nullptr);
  ASSERT_NE(main, nullptr);
  // The contract of the issue: drogue within 1.5 s of the true apogee, main within 5 m of 61 m.
  EXPECT_NEAR(drogue->t_s, m.t_apogee_s, 1.5);
  EXPECT_NEAR(main->altitude_m, a.recovery.main_altitude_m, 5.0);

  // Touchdown under the main: the landing speed is the terminal speed under drogue + main,
  // v = sqrt(2 m g / (rho C_dS)) with the burnt-out mass at sea level. 10 %: the rocket body's
  // own drag and the last metres of inflation are left out of the closed form.
  const double m_dry = r.truth.back().mass_kg;
  const double rho = Atmosphere(0.0).density;
  const double v_term =
      std::sqrt(2.0 * m_dry * kG0 / (rho * (a.recovery.main_cds_m2 + a.recovery.drogue_cds_m2)));
  EXPECT_NEAR(m.landing_speed_mps, v_term, 0.10 * v_term);
}

// From a 5 deg tilt in free flight under thrust, the controller brings the rocket back within
// 1 deg during the burn, whatever the roll.
TEST(Sil, ControllerRecoversFromFiveDegreesOfTiltAtAnyRoll) {
  const Airframe a = test::DefaultAirframe();
  for (double roll_deg : {0.0, 45.0, 90.0, 180.0, 270.0}) {
    SilOptions o;
    o.stop = StopAt::kApogee;
    o.record_truth = true;
    o.test.free_start =
        SilTestHooks::FreeStart{30.0, 5.0 * kDegToRad, 0.3, roll_deg * kDegToRad, 0.5};
    const FlightRecord r = FlySil(a, fw::DefaultConfig(), SampleDisturbances(Nominal(), 3, 1), o);
    ASSERT_TRUE(r.metrics.finite) << roll_deg;
    // Within 3 s (the closed loop's settling time at wn = 5 rad/s is about 1 s), and it stays
    // there until burnout.
    double worst_after = 0.0;
    for (const TruthRow& row : r.truth)
      if (row.t_s > 3.0 && row.t_s < 7.5) worst_after = std::max(worst_after, row.tilt_deg);
    EXPECT_LT(worst_after, 1.0) << "roll " << roll_deg;
  }
}

// A 3 deg thrust misalignment: without control the tilt grows; with control it stays small.
TEST(Sil, MisalignmentTiltsThePassiveRocketAndTheControllerHoldsIt) {
  const Airframe a = test::DefaultAirframe();
  Disturbances d = SampleDisturbances(Nominal(), 5, 0);
  d.vehicle.misalignment_rad = 3.0 * kDegToRad;
  d.vehicle.misalignment_azimuth_rad = 0.7;
  SilOptions o;
  o.stop = StopAt::kApogee;
  fw::Config off = fw::DefaultConfig();
  off.control_enabled = false;
  const FlightMetrics passive = FlySil(a, off, d, o).metrics;
  const FlightMetrics active = FlySil(a, fw::DefaultConfig(), d, o).metrics;
  ASSERT_TRUE(passive.finite);
  std::printf("3 deg misalignment: passive tilt RMS %.2f max %.2f deg; active RMS %.2f max %.2f\n",
              passive.tilt_rms_deg, passive.tilt_max_deg, active.tilt_rms_deg, active.tilt_max_deg);
  ASSERT_TRUE(active.finite);
  // Passive, the 3 deg thrust line turns the rocket until the fins balance it, several degrees at
  // rail-exit speeds; active, the gimbal cancels the offset once the integral has found it.
  EXPECT_GT(passive.tilt_max_deg, 5.0);
  EXPECT_LT(active.tilt_max_deg, 0.5 * passive.tilt_max_deg);
  EXPECT_LT(active.tilt_rms_deg, 0.3 * passive.tilt_rms_deg);
}

// The same flight twice gives the same numbers bit for bit.
TEST(Sil, FlightsAreReproducible) {
  const Airframe a = test::DefaultAirframe();
  Scenario s = test::ClubFieldScenario();  // the default disturbances
  SilOptions o;
  o.stop = StopAt::kApogee;
  const FlightMetrics m1 = FlySil(a, fw::DefaultConfig(), SampleDisturbances(s, 11, 4), o).metrics;
  const FlightMetrics m2 = FlySil(a, fw::DefaultConfig(), SampleDisturbances(s, 11, 4), o).metrics;
  EXPECT_EQ(m1.apogee_m, m2.apogee_m);
  EXPECT_EQ(m1.tilt_rms_deg, m2.tilt_rms_deg);
  EXPECT_EQ(m1.drift_at_apogee_m, m2.drift_at_apogee_m);
}

// Ending a flight to apogee once the drogue has fired after the true apogee changes none of the
// figures the Monte Carlo judges, only where the flight stops: every metric is bit for bit the
// same as flown through the whole grace period, for flights with the default disturbances.
TEST(Sil, EndingOnceJudgedKeepsEveryMetric) {
  const Airframe a = test::DefaultAirframe();
  Scenario s = test::ClubFieldScenario();
  SilOptions full;
  full.stop = StopAt::kApogee;
  SilOptions early = full;
  early.end_once_judged = true;
  for (uint64_t index = 0; index < 4; ++index) {
    SCOPED_TRACE(index);
    const Disturbances d = SampleDisturbances(s, 21, index);
    const FlightMetrics m1 = FlySil(a, fw::DefaultConfig(), d, full).metrics;
    const FlightMetrics m2 = FlySil(a, fw::DefaultConfig(), d, early).metrics;
    ASSERT_NE(Find(m1, "PYRO_DROGUE"), nullptr);
    EXPECT_LT(m2.flight_time_s, m1.flight_time_s);
    EXPECT_EQ(m1.apogee_m, m2.apogee_m);
    EXPECT_EQ(m1.t_apogee_s, m2.t_apogee_s);
    EXPECT_EQ(m1.tilt_rms_deg, m2.tilt_rms_deg);
    EXPECT_EQ(m1.tilt_max_deg, m2.tilt_max_deg);
    EXPECT_EQ(m1.gimbal_saturated_time_s, m2.gimbal_saturated_time_s);
    EXPECT_EQ(m1.gimbal_rate_rms_dps, m2.gimbal_rate_rms_dps);
    EXPECT_EQ(m1.drift_at_apogee_m, m2.drift_at_apogee_m);
    EXPECT_EQ(m1.max_speed_mps, m2.max_speed_mps);
    EXPECT_EQ(m1.finite, m2.finite);
    EXPECT_EQ(m1.loss_of_control, m2.loss_of_control);
    EXPECT_EQ(m1.pyro_fault, m2.pyro_fault);
    ASSERT_NE(Find(m2, "PYRO_DROGUE"), nullptr);
    EXPECT_EQ(Find(m1, "PYRO_DROGUE")->t_s, Find(m2, "PYRO_DROGUE")->t_s);
  }
}

// The firmware's log comes out as the flight log format: version line, columns, a row per tick.
TEST(Sil, FlightLogHasAVersionLineAndOneRowPerTick) {
  const Airframe a = test::DefaultAirframe();
  SilOptions o;
  o.stop = StopAt::kApogee;
  o.record_log = true;
  o.record_truth = true;
  const Disturbances d = SampleDisturbances(Nominal(), 1, 0);
  const FlightRecord r = FlySil(a, fw::DefaultConfig(), d, o);
  ASSERT_EQ(r.log.rfind("# tvc-flight-log 1\n", 0), 0u);
  size_t lines = 0;
  for (char c : r.log) lines += c == '\n';
  const size_t pad_ticks =
      static_cast<size_t>(std::lround(PadTime(fw::DefaultConfig(), d, o) * 100.0));
  // The version line, the column names, the gains' provenance ('#'), one row per tick.
  EXPECT_EQ(lines, 3 + pad_ticks + r.truth.size());
}

// Milliseconds of each log row's time past its tick's nominal time k * 10 ms.
std::vector<long> TickOffsetsMs(const std::string& log) {
  std::vector<long> out;
  size_t pos = 0;
  int line = 0;
  long k = 0;
  while (pos < log.size()) {
    const size_t end = log.find('\n', pos);
    const std::string row = log.substr(pos, end - pos);
    pos = end == std::string::npos ? log.size() : end + 1;
    if (++line <= 2 || row.empty() || row[0] == '#') continue;  // version, columns, comments
    const double t_s = std::stod(row.substr(0, row.find(',')));
    out.push_back(std::lround(t_s * 1000.0) - 10 * k++);
  }
  return out;
}

TEST(Sil, LoopJitterStartsEachTickWithinItsBound) {
  // The flight computer's clock (the log's time, rounded to 1 ms) runs late by the tick's delay,
  // uniform [0, 4 ms]: rounded, 0 and 4 with probability 1/8 each, 1 to 3 with 1/4, mean 2 ms and
  // standard deviation 1.22 ms; over the N ticks of a flight the mean is within 5 / sqrt(N) of it.
  const Airframe a = test::DefaultAirframe();
  SilOptions o;
  o.stop = StopAt::kApogee;
  o.record_log = true;
  Disturbances d = SampleDisturbances(Nominal(), 4, 0);
  const std::vector<long> none = TickOffsetsMs(FlySil(a, fw::DefaultConfig(), d, o).log);
  for (long off : none) ASSERT_EQ(off, 0);
  d.loop_jitter_s = 0.004;
  const FlightRecord r = FlySil(a, fw::DefaultConfig(), d, o);
  EXPECT_FALSE(r.metrics.failed());
  const std::vector<long> offsets = TickOffsetsMs(r.log);
  ASSERT_GT(offsets.size(), 1000u);
  double sum = 0.0;
  for (long off : offsets) {
    EXPECT_GE(off, 0);
    EXPECT_LE(off, 4);
    sum += static_cast<double>(off);
  }
  const double n = static_cast<double>(offsets.size());
  EXPECT_NEAR(sum / n, 2.0, 5.0 * 1.22 / std::sqrt(n));
}

}  // namespace
}  // namespace tvc
