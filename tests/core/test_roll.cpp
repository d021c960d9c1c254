// Roll about the rocket's axis (roll_aero.hpp): the fin forcing and damping against their closed
// forms for the default airframe's trapezoidal fins, the 6-DoF model settling where forcing equals
// damping and decaying as exp(-t / tau), exact zeros without a roll source, and the roll draws of
// a scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core_test_util.hpp"
#include "tvc/core/atmosphere.hpp"
#include "tvc/core/barrowman.hpp"
#include "tvc/core/disturbances.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/rocket_sim.hpp"
#include "tvc/core/roll_aero.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/core/vehicle.hpp"

namespace tvc {
namespace {

// The default fin set's closed forms, written out from its trapezoid (root a, tip b, span s,
// sweep x_t) on the body radius r, at beta.
struct Closed {
  double forcing_per_rad_m3;  // (r + y_mac) N1 (1 + tau), one fin
  double integral_m4;         // int c (r + y)^2 dy, one fin
};

Closed ClosedForms(const FinParams& f, double r, double beta) {
  const double a = f.root_chord_m, b = f.tip_chord_m, s = f.span_m;
  const double area = 0.5 * (a + b) * s;
  const double cos_mid = s / std::hypot(s, f.sweep_m + 0.5 * b - 0.5 * a);
  const double k = s * s / (area * cos_mid);
  const double n1 = 2.0 * kPi * s * s / (1.0 + std::sqrt(1.0 + beta * beta * k * k));
  const double y_mac = s * (a + 2.0 * b) / (3.0 * (a + b));
  // c(y) = a + (b - a) y / s times (r + y)^2, integrated over [0, s].
  const double integral =
      a * (r * r * s + r * s * s + s * s * s / 3.0) +
      (b - a) / s * (r * r * s * s / 2.0 + 2.0 * r * s * s * s / 3.0 + s * s * s * s / 4.0);
  return {(r + y_mac) * n1 * (1.0 + r / (r + s)), integral};
}

Airframe CantedAirframe(double cant_deg) {
  Airframe a = test::DefaultAirframe();
  a.fin_sets[0].cant_deg = cant_deg;
  return a;
}

// The vehicle coasting: the motor burnt long ago, no drag, so only gravity changes the speed.
Vehicle Coasting(const Airframe& a) {
  VehicleVariation var;
  Vehicle v = BuildVehicle(a, var);
  v.ignition_time_s = -100.0;
  v.cd = 0.0;
  return v;
}

TEST(Roll, ForcingAndDampingMatchTheirClosedForms) {
  const Airframe a = CantedAirframe(1.0);
  const Vehicle v = BuildVehicle(a);
  ASSERT_EQ(v.roll.sets.size(), 1u);
  const double r = 0.5 * a.body.diameter_m;
  const double rho = 1.225, speed = 150.0, mach = speed / SpeedOfSound(0.0);
  const double beta = std::sqrt(1.0 - mach * mach);
  const Closed c = ClosedForms(a.fin_sets[0], r, beta);
  const double delta = 4.0 * kDegToRad;  // four fins, one degree each
  const double qbar = 0.5 * rho * speed * speed;
  // Simpson's rule is exact on the cubic; what remains is rounding.
  EXPECT_NEAR(RollForcingMoment(v.roll, qbar, beta, 0.0), qbar * c.forcing_per_rad_m3 * delta,
              1e-12 * qbar * c.forcing_per_rad_m3 * delta);
  const double per_rate = kPi * rho * speed / beta * 4.0 * c.integral_m4;
  EXPECT_NEAR(RollDampingPerRate(v.roll, rho, speed, beta), per_rate, 1e-12 * per_rate);
  // Steady state: forcing equals damping at p_ss = V beta sum(delta (r + y_mac) N1 (1 + tau)) /
  // (2 pi sum int c (r + y)^2 dy).
  const double p_ss =
      speed * beta * c.forcing_per_rad_m3 * delta / (2.0 * kPi * 4.0 * c.integral_m4);
  const double forcing = RollForcingMoment(v.roll, qbar, beta, 0.0);
  EXPECT_NEAR(forcing + RollDampingMoment(v.roll, rho, speed, beta, p_ss), 0.0, 1e-12 * forcing);
  EXPECT_GT(p_ss, 0.0);  // positive cant rolls positively about body z
}

TEST(Roll, OneFinsSlopeIsBarrowmansFinTerm) {
  const Airframe a = test::DefaultAirframe();
  const Vehicle v = BuildVehicle(a);
  const BarrowmanResult b = Barrowman(a);
  const double d = a.body.diameter_m;
  const double a_ref = 0.25 * kPi * d * d;
  const RollFinSet& set = v.roll.sets[0];
  // Barrowman's set: (N / 2) N1 (1 + tau) / A_ref (four fins: no fin-fin interference).
  EXPECT_NEAR(0.5 * 4.0 * RollFinSlope(set, 1.0) * set.interference / a_ref, b.fins.cn_alpha,
              1e-12 * b.fins.cn_alpha);
}

TEST(Roll, NoRollSourceGivesExactZeros) {
  const Vehicle v = BuildVehicle(test::DefaultAirframe());
  EXPECT_FALSE(v.roll.forcing);
  EXPECT_FALSE(v.roll_active);
  EXPECT_EQ(RollForcingMoment(v.roll, 5000.0, 0.9, 0.1), 0.0);
  EXPECT_EQ(RollDampingMoment(v.roll, 1.2, 100.0, 0.9, 0.0), 0.0);
  VehicleVariation offset;
  offset.thrust_offset_m = 1e-3;  // the thrust line's own roll torque: now damped
  EXPECT_TRUE(BuildVehicle(test::DefaultAirframe(), offset).roll_active);
}

TEST(Roll, SixDofSettlesWhereForcingEqualsDamping) {
  const Airframe a = CantedAirframe(1.0);
  const Vehicle v = Coasting(a);
  RocketSim sim(v);
  RigidState s;
  s.v_W = {0.0, 0.0, 200.0};
  sim.SetFreeFlightState(s);
  while (sim.time() < 0.5 - 1e-9) sim.Step({});
  const double speed = sim.v_W().norm();
  const double alt = sim.p_W().z();
  const double beta = RollBeta(speed / SpeedOfSound(alt));
  const Closed c = ClosedForms(a.fin_sets[0], 0.5 * a.body.diameter_m, beta);
  const double p_ss =
      speed * beta * c.forcing_per_rad_m3 * 4.0 * kDegToRad / (2.0 * kPi * 4.0 * c.integral_m4);
  // The rate lags the falling p_ss (proportional to V) by the roll time constant tau: a relative
  // lag of tau g / V; allowed three times that.
  const double ia = sim.mass_properties().inertia_axial;
  const double tau = ia / (kPi * AirDensity(alt) * speed / beta * 4.0 * c.integral_m4);
  ASSERT_LT(tau, 0.05);  // 10 time constants flown
  EXPECT_NEAR(sim.w_B().z(), p_ss, 3.0 * tau * kG0 / speed * p_ss);
  EXPECT_LT(TiltAngle(sim.q_WB()), 1e-9);  // the roll turns nothing else
}

TEST(Roll, SixDofRollRateDecaysWithTheTimeConstant) {
  const Airframe a = test::DefaultAirframe();
  const Vehicle v = Coasting(a);
  RocketSim sim(v);
  RigidState s;
  s.v_W = {0.0, 0.0, 200.0};
  s.w_B = {0.0, 0.0, 5.0};
  sim.SetFreeFlightState(s);
  const double r = 0.5 * a.body.diameter_m;
  auto rate_of_decay = [&] {  // 1 / tau at the current state
    const double speed = sim.v_W().norm();
    const double beta = RollBeta(speed / SpeedOfSound(sim.p_W().z()));
    const Closed c = ClosedForms(a.fin_sets[0], r, beta);
    return kPi * AirDensity(sim.p_W().z()) * speed / beta * 4.0 * c.integral_m4 /
           sim.mass_properties().inertia_axial;
  };
  const double k0 = rate_of_decay();
  const int steps = static_cast<int>(std::lround(1.0 / k0 / sim.step()));
  for (int i = 0; i < steps; ++i) sim.Step({});
  // Over about one time constant the speed falls 0.3 %; the mean of the start's and the end's
  // decay rates is exact to second order in that.
  const double expected = 5.0 * std::exp(-0.5 * (k0 + rate_of_decay()) * sim.time());
  EXPECT_NEAR(sim.w_B().z(), expected, 1e-4 * 5.0);
  EXPECT_NEAR(sim.w_B().z() / 5.0, std::exp(-1.0), 0.05);  // it is one time constant
}

TEST(Roll, StalledTipsJoinTheLinearLawAtFifteenDegrees) {
  const Vehicle v = BuildVehicle(test::DefaultAirframe());
  const RollFinSet& set = v.roll.sets[0];
  const double speed = 10.0, rho = 1.2;
  const double p = kRollStallRad * speed / (set.body_radius_m + set.span_m);
  const double linear = -RollDampingPerRate(v.roll, rho, speed, 1.0) * p;
  // Just past the tips' stall the strips take over: the same moment to the strips' midpoint
  // rule (a relative 1 / (4 * 32^2) on the cubic), and below the linear law's beyond it.
  EXPECT_NEAR(RollDampingMoment(v.roll, rho, speed, 1.0, p * (1.0 + 1e-9)), linear,
              1e-3 * std::abs(linear));
  EXPECT_GT(RollDampingMoment(v.roll, rho, speed, 1.0, 3.0 * p), 3.0 * linear);
  EXPECT_EQ(RollDampingMoment(v.roll, rho, speed, 1.0, -p),
            -RollDampingMoment(v.roll, rho, speed, 1.0, p));
}

TEST(Roll, HeldRateStaysHeld) {
  VehicleVariation var;
  var.held_roll_rate_radps = 2.0 * kPi;
  Vehicle v = BuildVehicle(CantedAirframe(2.0), var);
  v.ignition_time_s = -100.0;
  RocketSim sim(v);
  RigidState s;
  s.v_W = {0.0, 0.0, 100.0};
  sim.SetFreeFlightState(s);
  for (int i = 0; i < 100; ++i) sim.Step({});
  EXPECT_EQ(sim.w_B().z(), 2.0 * kPi);
}

TEST(Roll, ScenarioRollDrawsAreNewStreamsOffByDefault) {
  const Scenario calm = test::ClubFieldScenario();
  const Disturbances d0 = SampleDisturbances(calm, 7, 3);
  EXPECT_TRUE(d0.vehicle.fin_misalignment_rad.empty());
  EXPECT_EQ(d0.vehicle.motor_roll_torque_nm, 0.0);
  EXPECT_EQ(d0.vehicle.gimbal_roll_rad, 0.0);
  EXPECT_FALSE(d0.vehicle.held_roll_rate_radps.has_value());
  Scenario rolled = calm;
  rolled.roll.fin_misalignment_deg = Spread::Normal(0.5);
  rolled.roll.motor_torque_nm = Spread::Uniform(-0.01, 0.01);
  rolled.roll.gimbal_deg = Spread::Normal(2.0);
  rolled.roll.imu_deg = Spread::Normal(2.0);
  const Disturbances d1 = SampleDisturbances(rolled, 7, 3);
  // Every other draw as before, bit for bit (the roll draws take streams of their own) ...
  EXPECT_EQ(d1.vehicle.thrust_scale, d0.vehicle.thrust_scale);
  EXPECT_EQ(d1.vehicle.misalignment_azimuth_rad, d0.vehicle.misalignment_azimuth_rad);
  EXPECT_EQ(d1.wind.speed_mps, d0.wind.speed_mps);
  EXPECT_EQ(d1.gimbal.linkage_gain, d0.gimbal.linkage_gain);
  EXPECT_EQ(d1.imu_mounting_rotvec_rad.x(), d0.imu_mounting_rotvec_rad.x());
  EXPECT_NE(d1.imu_mounting_rotvec_rad.z(), d0.imu_mounting_rotvec_rad.z());
  // ... each fin its own draw, the same for the same (seed, i), others for another flight.
  ASSERT_EQ(d1.vehicle.fin_misalignment_rad.size(), static_cast<std::size_t>(kMaxDrawnFins));
  EXPECT_NE(d1.vehicle.fin_misalignment_rad[0], d1.vehicle.fin_misalignment_rad[1]);
  EXPECT_EQ(SampleDisturbances(rolled, 7, 3).vehicle.fin_misalignment_rad,
            d1.vehicle.fin_misalignment_rad);
  EXPECT_NE(SampleDisturbances(rolled, 7, 4).vehicle.fin_misalignment_rad[0],
            d1.vehicle.fin_misalignment_rad[0]);
  EXPECT_NE(d1.vehicle.motor_roll_torque_nm, 0.0);
  EXPECT_NE(d1.vehicle.gimbal_roll_rad, 0.0);
  // Misaligned fins force the roll like a cant: the vehicle now rolls.
  EXPECT_TRUE(BuildVehicle(test::DefaultAirframe(), d1.vehicle).roll.forcing);
}

// The flight software on a rocket held at 2 rev/s (nominal otherwise, sensors as the default
// scenario's): without the roll lead its commands land turned by the roll over the loop's lag,
// some 70 deg at this rate, and the tilt grows; with the lead they land where they were meant.
TEST(Roll, TheRollLeadHoldsTheTiltOfASpinningRocket) {
  const Airframe a = test::DefaultAirframe();
  Scenario s;
  s.nominal = true;
  s.sensors = test::ClubFieldSensors();
  Disturbances d = SampleDisturbances(s, 1, 0);
  d.vehicle.held_roll_rate_radps = 2.0 * 2.0 * kPi;
  SilOptions o;
  o.stop = StopAt::kApogee;
  fw::Config without = fw::DefaultConfig();
  fw::Config with = without;
  with.roll_lead_s = 0.03f;  // the nominal IMU age (10 ms) and servo lag (25 ms), rounded down
  const FlightMetrics m0 = FlySil(a, without, d, o).metrics;
  const FlightMetrics m1 = FlySil(a, with, d, o).metrics;
  std::printf("  2 rev/s: tilt RMS %.3f deg without the roll lead, %.3f deg with it\n",
              m0.tilt_rms_deg, m1.tilt_rms_deg);
  EXPECT_LT(m1.tilt_rms_deg, 0.5 * m0.tilt_rms_deg);
  // Not spinning, the lead changes nothing at all.
  d.vehicle.held_roll_rate_radps.reset();
  EXPECT_EQ(FlySil(a, with, d, o).metrics.tilt_rms_deg,
            FlySil(a, without, d, o).metrics.tilt_rms_deg);
}

}  // namespace
}  // namespace tvc
