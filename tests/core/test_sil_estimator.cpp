// The flight software's ascent estimator in a nominal SIL flight (sensors with noise, bias,
// quantisation, latency and the BNO055's 4 g clipping), judged against the simulator's truth:
// thrust over the burn, mass at burnout, the burnout time and the vertical speed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core_test_util.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/config.hpp"

namespace tvc {
namespace {

struct LogRow {
  double t_s;  // from the igniter command (the log's clock less the pad time)
  std::string state;
  double thrust_n, mass_kg, vel_z_mps;
};

// record.log: "# tvc-flight-log 1", the column names, one row per tick.
std::vector<LogRow> ParseLog(const std::string& text, double pad_time_s) {
  std::istringstream in(text);
  std::string line;
  std::map<std::string, size_t> col;
  std::vector<LogRow> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (col.empty()) {
      for (size_t i = 0; i < cells.size(); ++i) col[cells[i]] = i;
      continue;
    }
    rows.push_back({std::stod(cells.at(col.at("time_s"))) - pad_time_s, cells.at(col.at("state")),
                    std::stod(cells.at(col.at("thrust_n"))), std::stod(cells.at(col.at("mass_kg"))),
                    std::stod(cells.at(col.at("vel_z_mps")))});
  }
  return rows;
}

TEST(SilEstimator, NominalFlightThrustMassBurnoutAndSpeedAgainstTheTruth) {
  const Airframe a = test::DefaultAirframe();
  Scenario s = test::ClubFieldScenario();
  s.nominal = true;  // no disturbances; the sensors as configured: noise, bias, clipping on
  SilOptions o;
  o.stop = StopAt::kApogee;
  o.record_truth = true;
  o.record_log = true;
  const Disturbances d = SampleDisturbances(s, 11, 0);
  const FlightRecord r = FlySil(a, fw::DefaultConfig(), d, o);
  ASSERT_TRUE(r.metrics.finite);
  const std::vector<LogRow> log = ParseLog(r.log, PadTime(fw::DefaultConfig(), d, o));
  ASSERT_FALSE(log.empty());
  std::map<long, const TruthRow*> truth;  // by 10 ms tick
  for (const TruthRow& row : r.truth) truth[std::lround(row.t_s * 100.0)] = &row;

  // The true burnout by the firmware's own definition: thrust under 5 lbf after the boost.
  const double burnout_thrust_n = fw::DefaultConfig().burnout_thrust_n;
  double true_burnout_s = -1.0;
  for (const TruthRow& row : r.truth) {
    if (row.t_s > 1.0 && row.thrust_n < burnout_thrust_n) {
      true_burnout_s = row.t_s;
      break;
    }
  }
  ASSERT_GT(true_burnout_s, 0.0);

  double sum2 = 0.0, max_speed_error = 0.0;
  int n = 0, clipped_ticks = 0;
  const LogRow* burnout = nullptr;
  const TruthRow* burnout_truth = nullptr;
  for (const LogRow& row : log) {
    const auto it = truth.find(std::lround(row.t_s * 100.0));
    if (it == truth.end()) continue;
    const TruthRow& x = *it->second;
    if (row.state == "ASCENT") {
      sum2 += (row.thrust_n - x.thrust_n) * (row.thrust_n - x.thrust_n);
      ++n;
      if (x.thrust_n / x.mass_kg > 4.0 * kG0) ++clipped_ticks;
      max_speed_error = std::fmax(max_speed_error, std::fabs(row.vel_z_mps - x.v_W[2]));
    } else if (row.state == "CRUISE" && burnout == nullptr) {
      burnout = &row;
      burnout_truth = &x;
    }
  }
  ASSERT_GT(n, 100);
  ASSERT_NE(burnout, nullptr);
  const double thrust_rms = std::sqrt(sum2 / n);
  const double mass_error = burnout->mass_kg - burnout_truth->mass_kg;
  const double burnout_error = burnout->t_s - true_burnout_s;
  std::printf(
      "SIL estimator: %d ASCENT ticks (%d with the accelerometer clipped); thrust RMS error "
      "%.2f N; mass at burnout %.4f kg vs %.4f kg (%+.4f kg); burnout %.2f s vs %.2f s "
      "(%+.2f s); max |vel_z error| %.2f m/s\n",
      n, clipped_ticks, thrust_rms, burnout->mass_kg, burnout_truth->mass_kg, mass_error,
      burnout->t_s, true_burnout_s, burnout_error, max_speed_error);

  // The boost clips the accelerometer for well over a second: the test sees the clipped path.
  EXPECT_GT(clipped_ticks, 100);
  // Thrust RMS over the burn, 2 N: while clipped, the nominal curve is timed from the detected
  // launch, uncertain by one tick and one IMU sample (20 ms); times the slope (over 100 N/s only
  // on the ignition ramp and the 1.2-1.8 s fall, 0.7 s of the 7.6 s burn) that is
  // sqrt(0.7 / 7.6) * 20 ms * 250 N/s = 1.5 N RMS; the curve's 32-point simplification moves it
  // by at most 0.6 N; accelerometer noise and bias (0.012 m/s^2 rms, 3 mg 1-sigma) times the
  // 2.4 kg mass add under 0.3 N.
  EXPECT_LT(thrust_rms, 2.0);
  // Mass at burnout: the thrust error integrated over the burn over v_e,
  // 2 N * 7.6 s / 1789 m/s = 0.0085 kg.
  EXPECT_LT(std::fabs(mass_error), 0.0085);
  // Burnout: the 0.05 s hold, a tick, the IMU sample, and the 2 N thrust error on the
  // 13 N/s tail-off slope (0.15 s): within 0.25 s after the true crossing, never before it by
  // more than the thrust error's 0.15 s.
  EXPECT_GT(burnout_error, -0.15);
  EXPECT_LT(burnout_error, 0.25);
  // Vertical speed over the burn: a 3-sigma accelerometer bias (0.09 m/s^2) over 7.6 s is
  // 0.7 m/s; the clipped phase's thrust error (2 N / 2.4 kg over 1.6 s) 1.3 m/s: 3 m/s.
  EXPECT_LT(max_speed_error, 3.0);
}

}  // namespace
}  // namespace tvc
