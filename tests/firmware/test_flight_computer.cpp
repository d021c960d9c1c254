// The state machine through the whole FlightComputer on a vertical flight with a known truth:
// every transition in order, the pyros at the right moments, and faulty inputs (altimeter spikes,
// IMU dropouts, NaN, a dead barometer) that must neither fire a pyro early nor crash.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware_test_util.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/state_machine.hpp"

namespace tvc::fw {
namespace {

using test::Faults;
using test::FlightResult;
using test::VerticalFlight;

// The order the states must come in, checked on the recorded events.
void ExpectAllStatesInOrder(const FlightResult& r) {
  const FlightState order[] = {FlightState::kAscent, FlightState::kCruise, FlightState::kDrogue,
                               FlightState::kMain, FlightState::kGround};
  ASSERT_EQ(r.events.size(), 5u);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(r.events[i].state, order[i]) << i;
}

// Timing budget of apogee detection: the altitude filter's group delay (0.11 s at 2 Hz), the
// median of five 50 Hz readings (0.04 s), nine decreasing readings at 20 Hz (0.45 s) or the
// 0.5 m drop (0.32 s after apogee). Under 1.0 s after the true apogee; never before it.
constexpr double kApogeeLateMax_s = 1.0;
// Main: descending on the drogue at about 11 m/s, the same delays put the deployment 2 m low;
// 5 m allows for the baro noise in the noisy cases.
constexpr double kMainAltitudeTolerance_m = 5.0;

TEST(FlightComputer, NominalFlightReachesEveryStateInOrder) {
  const Config c = DefaultConfig();
  FlightComputer fc(c);
  const FlightResult r = test::Fly(fc, VerticalFlight{}, Faults{});
  ExpectAllStatesInOrder(r);
  EXPECT_GT(r.apogee_m, 300.0);  // a real flight, not a hop
  // Launch: after the hold, within 0.2 s of ignition.
  EXPECT_GT(r.events[0].t_s, 2.0 + c.launch_hold_s);
  EXPECT_LT(r.events[0].t_s, 2.0 + c.launch_hold_s + 0.1);
  // Burnout when the thrust falls below 5 lbf in the tail-off (7.5 s .. 7.8 s after ignition).
  EXPECT_GT(r.events[1].t_s, 2.0 + 7.5);
  EXPECT_LT(r.events[1].t_s, 2.0 + 7.8 + c.burnout_hold_s + 0.02);
  // Drogue after apogee, not long after.
  ASSERT_TRUE(r.drogue_fired);
  EXPECT_GE(r.drogue_first_s, r.apogee_s);
  EXPECT_LT(r.drogue_first_s - r.apogee_s, kApogeeLateMax_s);
  ASSERT_TRUE(r.main_fired);
  EXPECT_NEAR(r.main_altitude_m, c.main_altitude_m, kMainAltitudeTolerance_m);
  EXPECT_LT(r.main_altitude_m, c.main_altitude_m);
  EXPECT_LT(r.events[4].altitude_m, 1.0);  // ground on the ground
  EXPECT_EQ(fc.state(), FlightState::kGround);
  EXPECT_TRUE(r.finite_outputs);
  // Vertical flight: the controller has nothing to correct.
  EXPECT_LT(r.max_gimbal_rad, 1e-4);
}

TEST(FlightComputer, EstimatorTracksThrustAndMassOnTheVerticalFlight) {
  const Config c = DefaultConfig();
  FlightComputer fc(c);
  const FlightResult r = test::Fly(fc, VerticalFlight{}, Faults{});
  // The estimator's drag uses ISA density at the baro altitude and the integrated speed, the
  // truth uses 1.225 kg/m^3: at the top speed (about 130 m/s, 800 m) the density differs by 8 %,
  // on a drag of about 20 N: 2 N. Thrust steps are excluded (one tick of lag on a 150 N step).
  EXPECT_LT(r.max_thrust_error_n, 2.5);
  // Mass: integral of that thrust error over the burn / v_e: under 20 N s / 1790 m/s = 0.011 kg.
  EXPECT_LT(std::fabs(r.final_mass_error_kg), 0.011);
}

TEST(FlightComputer, NoisyAltimeterWithSpikesNeverFiresEarly) {
  const Config c = DefaultConfig();
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    FlightComputer fc(c);
    Faults f;
    f.baro_noise_m = 0.5;  // MS5611 at its lowest oversampling (DESIGN.md section 6)
    f.baro_spike_probability = 0.01;
    f.baro_spike_m = 80.0;
    f.accel_noise_mps2 = 0.05;
    f.seed = seed;
    const FlightResult r = test::Fly(fc, VerticalFlight{}, f);
    ExpectAllStatesInOrder(r);
    ASSERT_TRUE(r.drogue_fired);
    EXPECT_GE(r.drogue_first_s, r.apogee_s) << seed;
    EXPECT_LT(r.drogue_first_s - r.apogee_s, kApogeeLateMax_s + 0.3) << seed;
    EXPECT_NEAR(r.main_altitude_m, c.main_altitude_m, kMainAltitudeTolerance_m) << seed;
  }
}

TEST(FlightComputer, ImuDropoutsAndNanNeverFireEarlyNorCrash) {
  const Config c = DefaultConfig();
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    FlightComputer fc(c);
    Faults f;
    f.imu_dropout_probability = 0.05;
    f.nan_probability = 0.03;
    f.baro_noise_m = 0.25;
    f.seed = seed;
    const FlightResult r = test::Fly(fc, VerticalFlight{}, f);
    ExpectAllStatesInOrder(r);
    EXPECT_TRUE(r.finite_outputs);
    ASSERT_TRUE(r.drogue_fired);
    EXPECT_GE(r.drogue_first_s, r.apogee_s) << seed;
    EXPECT_GT(fc.estimator().mass_kg(), 0.0f);
  }
}

TEST(FlightComputer, GarbageOnThePadNeverLaunches) {
  // An hour on the pad with NaN, invalid samples full of huge values, single handling bumps
  // shorter than the hold, and altimeter spikes: it stays in INITIAL, pyros off.
  const Config c = DefaultConfig();
  FlightComputer fc(c);
  test::TestRng rng(7);
  uint32_t t = 0;
  for (int k = 0; k < 360000; ++k, t += 10000) {
    Inputs in{};
    in.time_us = t;
    in.imu = test::StillImu();
    in.baro = {static_cast<float>(100.0 + 0.3 * rng.Normal()), k % 2 == 0, true};
    const double u = rng.Uniform();
    if (u < 0.01) {
      in.imu.valid = false;
      in.imu.lin_accel_mps2[2] = 1e9f;
    } else if (u < 0.02) {
      in.imu.lin_accel_mps2[0] = NAN;
      in.baro.altitude_m = NAN;
    } else if (u < 0.03) {
      in.baro.altitude_m = -5000.0f;
    } else if (k % 1000 < 5) {  // a 50 ms bump, half the launch hold
      in.imu.lin_accel_mps2[2] = 8.0f;
    }
    const Outputs out = fc.Update(in, nullptr);
    ASSERT_EQ(out.state, FlightState::kInitial) << k;
    ASSERT_FALSE(out.pyro_drogue || out.pyro_main);
    ASSERT_EQ(out.gimbal_x_rad, 0.0f);
  }
  // The pad altitude is the average of the readings, spikes rejected by the median.
  EXPECT_NEAR(fc.pad_altitude_m(), 100.0f, 0.2f);
  EXPECT_NEAR(fc.altitude_agl_m(), 0.0f, 0.3f);
}

TEST(FlightComputer, DeadBarometerFallsBackToTheTimers) {
  // No barometer at all: burnout from the thrust estimate, apogee from the backup timer, main
  // main_delay_s after the drogue (the highest altitude is unknown, so below main_altitude).
  const Config c = DefaultConfig();
  FlightComputer fc(c);
  Faults f;
  f.baro_dead = true;
  const FlightResult r = test::Fly(fc, VerticalFlight{}, f, nullptr, 60.0);
  ASSERT_GE(r.events.size(), 4u);
  EXPECT_EQ(r.events[2].state, FlightState::kDrogue);
  EXPECT_NEAR(r.events[2].t_s - r.events[0].t_s, c.apogee_backup_s, 0.1);
  EXPECT_NEAR(r.events[3].t_s - r.events[2].t_s, c.main_delay_s, 0.02);
}

TEST(FlightComputer, LowApogeeFiresTheMainShortlyAfterTheDrogue) {
  Config c = DefaultConfig();
  FlightComputer fc(c);
  VerticalFlight v;  // 60 N for 1.2 s: about 30 m, above the launch confirmation's 5 m
  v.boost_n = 60.0;
  v.boost_end_s = 1.2;
  v.sustain_n = 0.0;
  v.burn_end_s = 1.4;
  const FlightResult r = test::Fly(fc, v, Faults{});
  ExpectAllStatesInOrder(r);
  EXPECT_GT(r.apogee_m, 2.0 * c.launch_confirm_agl_m);
  EXPECT_LT(r.apogee_m, c.main_altitude_m);
  ASSERT_TRUE(r.drogue_fired && r.main_fired);
  EXPECT_GE(r.drogue_first_s, r.apogee_s);
  EXPECT_NEAR(r.main_first_s - r.drogue_first_s, c.main_delay_s, 0.02);
}

TEST(FlightComputer, PyrosFireOnceForTheirTimeAndGroundIsSafe) {
  const Config c = DefaultConfig();
  FlightComputer fc(c);
  test::StringSink sink;
  test::Fly(fc, VerticalFlight{}, Faults{}, &sink);
  // Count the ticks each pyro column was 1 in the log, and that each is one contiguous run.
  int runs[2] = {0, 0}, ticks[2] = {0, 0};
  bool prev[2] = {false, false};
  size_t pos = sink.text.find('\n', sink.text.find('\n') + 1) + 1;
  std::string last_state;
  while (pos < sink.text.size()) {
    const size_t end = sink.text.find('\n', pos);
    const std::string line = sink.text.substr(pos, end - pos);
    if (line[0] == '#') {  // the provenance comment
      pos = end + 1;
      continue;
    }
    const bool on[2] = {line[line.size() - 3] == '1', line[line.size() - 1] == '1'};
    for (int i = 0; i < 2; ++i) {
      if (on[i]) ++ticks[i];
      if (on[i] && !prev[i]) ++runs[i];
      prev[i] = on[i];
    }
    last_state = line.substr(line.find(',') + 1, 6);
    pos = end + 1;
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(runs[i], 1) << i;
    EXPECT_NEAR(ticks[i], c.pyro_on_s * c.control_rate_hz, 1) << i;
  }
  EXPECT_EQ(last_state, "GROUND");
  EXPECT_FALSE(prev[0] || prev[1]);
  EXPECT_GE(sink.flushes, 5);  // one per state change at least
}

TEST(StateMachine, StillnessLandsEvenWhenTheBarometerDrifted) {
  // Reach MAIN, then sit still with the barometer reading 30 m above the pad (drift): stillness
  // (specific force g, no rotation, steady altitude) for still_hold_s gives GROUND.
  Config c = DefaultConfig();
  c.burnout_min_fraction = 0.0f;  // a 0.2 s burn: burnout on the first low thrust
  StateMachine sm(c);
  StateMachineInputs in;
  in.imu_valid = true;
  in.altitude_valid = true;
  in.accel_mps2 = 9.80665f;
  uint32_t t = 0;
  auto tick = [&](int n) {
    for (int i = 0; i < n; ++i, t += 10000) {
      in.time_us = t;
      sm.Update(in);
    }
  };
  in.lin_accel_mps2 = 30.0f;
  in.thrust_n = 100.0f;
  tick(20);
  EXPECT_EQ(sm.state(), FlightState::kAscent);
  in.lin_accel_mps2 = 9.8f;
  in.thrust_n = 0.0f;
  tick(10);
  EXPECT_EQ(sm.state(), FlightState::kCruise);
  for (int i = 0; i < 600 && sm.state() == FlightState::kCruise; ++i) {
    in.altitude_agl_m = 300.0f - 0.002f * static_cast<float>(i * i);  // past the top
    tick(1);
  }
  EXPECT_EQ(sm.state(), FlightState::kDrogue);
  EXPECT_TRUE(sm.pyro_drogue());
  in.altitude_agl_m = 50.0f;
  tick(1);
  EXPECT_EQ(sm.state(), FlightState::kMain);
  EXPECT_TRUE(sm.pyro_main());
  in.altitude_agl_m = 30.0f;
  in.rate_radps = 0.01f;
  tick(static_cast<int>(c.still_hold_s * 100.0f) - 2);
  EXPECT_EQ(sm.state(), FlightState::kMain);
  tick(3);
  EXPECT_EQ(sm.state(), FlightState::kGround);
  EXPECT_FALSE(sm.pyro_main());  // safe on the ground
  // Forward only: nothing brings it back.
  in.lin_accel_mps2 = 50.0f;
  in.altitude_agl_m = 500.0f;
  tick(500);
  EXPECT_EQ(sm.state(), FlightState::kGround);
}

TEST(StateMachine, ApogeeIsLockedOutRightAfterBurnout) {
  Config c = DefaultConfig();
  c.burnout_min_fraction = 0.0f;  // a 0.2 s burn: burnout on the first low thrust
  StateMachine sm(c);
  StateMachineInputs in;
  in.imu_valid = true;
  in.altitude_valid = true;
  uint32_t t = 0;
  in.lin_accel_mps2 = 30.0f;
  in.thrust_n = 100.0f;
  for (int i = 0; i < 20; ++i, t += 10000) {
    in.time_us = t;
    sm.Update(in);
  }
  in.thrust_n = 0.0f;
  for (int i = 0; i < 10; ++i, t += 10000) {
    in.time_us = t;
    sm.Update(in);
  }
  ASSERT_EQ(sm.state(), FlightState::kCruise);
  // Falling altitude readings (a transonic or ejection-gas baro dip) right after burnout.
  const int lockout_ticks = static_cast<int>(c.apogee_lockout_s * 100.0f) - 10;
  for (int i = 0; i < lockout_ticks; ++i, t += 10000) {
    in.time_us = t;
    in.altitude_agl_m = 200.0f - static_cast<float>(i);
    sm.Update(in);
    ASSERT_EQ(sm.state(), FlightState::kCruise) << i;
    ASSERT_FALSE(sm.pyro_drogue());
  }
}

TEST(StateMachine, AKnockOnThePadIsNotALaunch) {
  // A 0.2 s jolt on the pad passes the launch test; the barometer (working) sees no climb, so
  // launch_confirm_s after the launch the state machine is back in INITIAL, and no pyro fires in
  // the minute after (before this rule the apogee backup timer fired the drogue at 25 s).
  const Config c = DefaultConfig();
  StateMachine sm(c);
  StateMachineInputs in;
  in.imu_valid = true;
  in.altitude_valid = true;
  in.altitude_agl_m = 0.3f;
  in.accel_mps2 = 9.80665f;
  in.thrust_n = 2.4f * 9.80665f;  // what the estimator makes of the rocket's weight on the pad
  uint32_t t = 0;
  float back_at = -1.0f;
  bool launched = false, pyro = false;
  for (int i = 0; i < 6000; ++i, t += 10000) {
    in.time_us = t;
    in.lin_accel_mps2 = i >= 100 && i < 120 ? 5.0f : 0.1f;
    const FlightState s = sm.Update(in);
    if (s == FlightState::kAscent) launched = true;
    if (launched && back_at < 0.0f && s == FlightState::kInitial)
      back_at = 0.01f * static_cast<float>(i);
    pyro = pyro || sm.pyro_drogue() || sm.pyro_main();
    ASSERT_NE(s, FlightState::kDrogue) << i;
  }
  EXPECT_TRUE(launched);
  EXPECT_NEAR(back_at, 1.0f + c.launch_confirm_s, 0.011f);  // the run-up began at 1.0 s
  EXPECT_FALSE(pyro);
  EXPECT_EQ(sm.state(), FlightState::kInitial);
  // A real launch afterwards: the altitude climbs past 5 m, and the flight goes on.
  in.lin_accel_mps2 = 30.0f;
  in.thrust_n = 100.0f;
  for (int i = 0; i < 500; ++i, t += 10000) {
    in.time_us = t;
    const float ts = 0.01f * static_cast<float>(i);
    in.altitude_agl_m = 0.3f + 0.5f * 20.0f * ts * ts;
    sm.Update(in);
  }
  EXPECT_EQ(sm.state(), FlightState::kAscent);
}

TEST(StateMachine, WithoutABarometerALaunchStandsAndTheBackupFires) {
  // No working barometer: nothing can confirm or refute the launch, so the flight goes on and
  // the backup timer fires the drogue apogee_backup_s after launch.
  Config c = DefaultConfig();
  StateMachine sm(c);
  StateMachineInputs in;
  in.imu_valid = true;
  in.altitude_valid = false;
  in.lin_accel_mps2 = 30.0f;
  in.thrust_n = 100.0f;
  uint32_t t = 0;
  float drogue_at = -1.0f;
  for (int i = 0; i < 4000 && drogue_at < 0.0f; ++i, t += 10000) {
    in.time_us = t;
    if (i == 100) in.thrust_n = 0.0f;
    if (sm.Update(in) == FlightState::kDrogue) drogue_at = sm.TimeSinceLaunch(t);
  }
  EXPECT_NEAR(drogue_at, c.apogee_backup_s, 0.011f);
  EXPECT_TRUE(sm.pyro_drogue());
}

TEST(StateMachine, NanInputsNeverTrigger) {
  Config c = DefaultConfig();
  StateMachine sm(c);
  StateMachineInputs in;
  in.imu_valid = true;
  in.lin_accel_mps2 = NAN;
  in.thrust_n = NAN;
  in.altitude_valid = true;
  in.altitude_agl_m = NAN;
  for (uint32_t t = 0; t < 5000000u; t += 10000) {
    in.time_us = t;
    EXPECT_EQ(sm.Update(in), FlightState::kInitial);
  }
}

TEST(StateMachine, StateNames) {
  EXPECT_STREQ(StateName(FlightState::kInitial), "INITIAL");
  EXPECT_STREQ(StateName(FlightState::kAscent), "ASCENT");
  EXPECT_STREQ(StateName(FlightState::kCruise), "CRUISE");
  EXPECT_STREQ(StateName(FlightState::kDrogue), "DROGUE");
  EXPECT_STREQ(StateName(FlightState::kMain), "MAIN");
  EXPECT_STREQ(StateName(FlightState::kGround), "GROUND");
}

}  // namespace
}  // namespace tvc::fw
