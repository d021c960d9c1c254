// The fit on noise-free SIL logs (the default airframe flown with C_d 20 % above and v_e 8 %
// below the file's values, every sensor error off but the IMU's latency, the barometer sampled
// with every row) resampled to coarser rows, and cut to start in flight: with the integration
// split at the thrust curve's kinks and the accelerometer's latency taken between rows, the fit's
// point mass follows the 6-DoF truth at any row spacing.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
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
constexpr double kTrueCd = 1.2 * 0.45;
constexpr double kTrueVe = 0.92 * 1789.36;

const LoggedFlight& NoiseFreeLog() {
  static const LoggedFlight log = [] {
    const Airframe truth =
        LoadAirframe(kAirframe, {"aero.cd=" + std::to_string(kTrueCd),
                                 "motor.exhaust_velocity_mps=" + std::to_string(kTrueVe)});
    Scenario scenario = LoadScenario(kScenario);
    scenario.nominal = true;
    scenario.sensors.imu_noise = false;
    scenario.sensors.imu_bias = false;
    scenario.sensors.imu_quantisation = false;
    scenario.sensors.baro_noise = false;
    scenario.sensors.baro_rate_hz = 100.0;  // a fresh sample in every 10 ms row
    fw::Config config = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
    // A noise-free IMU repeats itself exactly (the clipped boost: 4 g axial, zeros elsewhere),
    // which the flight computer rightly takes for a frozen chip; this log is for the fit.
    config.imu_freeze_count = 0;
    SilOptions options;
    options.stop = StopAt::kApogee;
    options.record_log = true;
    const FlightRecord record = FlySil(truth, config, SampleDisturbances(scenario, 1, 0), options);
    return ParseFlightLog(record.log, "sil");
  }();
  return log;
}

// Rows first, first + every, first + 2 every, ... of the log.
LoggedFlight Resampled(const LoggedFlight& in, std::size_t every, std::size_t first = 0) {
  LoggedFlight out = in;
  auto pick = [&](auto& v) {
    std::decay_t<decltype(v)> w;
    for (std::size_t i = first; i < v.size(); i += every) w.push_back(v[i]);
    v = std::move(w);
  };
  pick(out.time_s);
  pick(out.altitude_agl_m);
  if (out.axial_accel_mps2) pick(*out.axial_accel_mps2);
  if (out.vertical_speed_mps) pick(*out.vertical_speed_mps);
  if (out.q_WB) pick(*out.q_WB);
  if (!out.state.empty()) pick(out.state);
  return out;
}

TEST(FitResampled, CoarseRowsRecoverTheTruth) {
  const LoggedFlight& log = NoiseFreeLog();
  const Airframe file = LoadAirframe(kAirframe);
  for (const std::size_t every : {1u, 3u, 6u, 10u}) {
    SCOPED_TRACE(every);
    const FitResult r = FitFlight(file, Resampled(log, every));
    const double cd = r.Get("cd").value, ve = r.Get("exhaust_velocity_mps").value;
    std::printf("rows every %3zu ms: C_d %+.3f %%, v_e %+.3f %% of the truth\n", every * 10,
                100.0 * (cd / kTrueCd - 1.0), 100.0 * (ve / kTrueVe - 1.0));
    EXPECT_NEAR(cd, kTrueCd, 5e-3 * kTrueCd);
    EXPECT_NEAR(ve, kTrueVe, 5e-3 * kTrueVe);
  }
}

// The log cut to start 0.3 s after liftoff (on the rail, already moving): the fit starts the
// point mass in flight there, its speed a fitted parameter, and C_d comes out as from the whole
// log.
TEST(FitResampled, LogStartingInFlight) {
  const LoggedFlight& log = NoiseFreeLog();
  ASSERT_TRUE(log.launch_time_s.has_value());
  std::size_t first = 0;
  const double liftoff = *log.launch_time_s;  // the flight computer's launch detection
  while (log.time_s[first] < liftoff + 0.3) ++first;
  LoggedFlight cut = Resampled(log, 1, first);
  cut.launch_time_s.reset();
  cut.burnout_time_s = log.burnout_time_s;
  const Airframe file = LoadAirframe(kAirframe);
  const FitResult full = FitFlight(file, log);
  const FitResult r = FitFlight(file, cut);
  const double cd = r.Get("cd").value;
  std::printf(
      "log from %.2f s (%.2f m): C_d %+.3f %% of the whole log's, v_e %+.3f %%\n",
      cut.time_s.front(), cut.altitude_agl_m.front(), 100.0 * (cd / full.Get("cd").value - 1.0),
      100.0 * (r.Get("exhaust_velocity_mps").value / full.Get("exhaust_velocity_mps").value - 1.0));
  EXPECT_GT(cut.altitude_agl_m.front(), 0.1);
  EXPECT_NEAR(cd, full.Get("cd").value, 0.01 * full.Get("cd").value);
  EXPECT_TRUE(r.Get("start_speed_mps").fitted);
}

}  // namespace
}  // namespace tvc::tuner

namespace tvc::tuner {
namespace {

// The same flight as a generic CSV with its channels at different rates in one file: the
// accelerometer every 10 ms on a millisecond clock, the barometer every 50 ms on its own clock
// in seconds (blank between), in feet and g, blank where the accelerometer clipped; its 10 ms
// latency given.
TEST(FitResampled, ChannelsWithTheirOwnTimeColumns) {
  const LoggedFlight& log = NoiseFreeLog();
  std::string text = "t_acc_ms,ax_g,t_baro_s,alt_ft\n";
  for (std::size_t i = 0; i < log.time_s.size(); ++i) {
    // Rows where the accelerometer sits at its clip limit (4 g: the boost) are left blank.
    const double a = (*log.axial_accel_mps2)[i];
    text += fmt::format("{:.3f},", 1000.0 * log.time_s[i]);
    text += std::abs(a) < 0.98 * *log.axial_accel_facts.clip_limit ? fmt::format("{:.9g},", a / kG0)
                                                                   : std::string(",");
    text += i % 5 == 0 ? fmt::format("{:.4f},{:.9g}", log.time_s[i], log.altitude_agl_m[i] / kFoot)
                       : std::string(",");
    text += "\n";
  }
  const LoggedFlight csv =
      ParseFlightLog(text, "two_rates.csv",
                     std::string("time=t_acc_ms:ms,axial_accel=ax_g:g,altitude=alt_ft:feet,"
                                 "altitude_time=t_baro_s:s"));
  FitOptions options;
  options.accel_latency_s = 0.01;
  const FitResult r = FitFlight(LoadAirframe(kAirframe), csv, options);
  const double cd = r.Get("cd").value, ve = r.Get("exhaust_velocity_mps").value;
  std::printf("two rates: C_d %+.3f %%, v_e %+.3f %% of the truth\n", 100.0 * (cd / kTrueCd - 1.0),
              100.0 * (ve / kTrueVe - 1.0));
  EXPECT_NEAR(cd, kTrueCd, 5e-3 * kTrueCd);
  EXPECT_NEAR(ve, kTrueVe, 5e-3 * kTrueVe);
  // The barometer's samples in the window are used, at their own times
  int baro_rows = 0;
  for (std::size_t i = 0; i < log.time_s.size(); i += 5)
    if (log.time_s[i] >= r.t_start_s - 1e-9 && log.time_s[i] <= r.t_end_s + 1e-9) ++baro_rows;
  ASSERT_FALSE(r.channels.empty());
  EXPECT_EQ(r.channels[0].name, "altitude");
  // (less the repeats near apogee, which the fit takes as a held reading)
  EXPECT_LE(r.channels[0].samples, baro_rows);
  EXPECT_GT(r.channels[0].samples, 0.9 * baro_rows);
}

}  // namespace
}  // namespace tvc::tuner
