// Translational dynamics against closed forms: vacuum arc, rocket equation, terminal velocity.
#include <gtest/gtest.h>

#include <cmath>

#include "core_test_util.hpp"
#include "tvc/core/rk4.hpp"
#include "tvc/core/rocket_sim.hpp"
#include "tvc/core/translational.hpp"

namespace tvc {
namespace {

// A vehicle with no aerodynamics (vacuum) and no thrust until `ignition`.
Vehicle VacuumVehicle(double ignition) {
  Vehicle v = BuildVehicle(test::DefaultAirframe());
  v.cd = 0.0;
  v.cn_alpha = 0.0;
  v.damping_s0 = v.damping_s1 = v.damping_s2 = 0.0;
  v.ignition_time_s = ignition;
  return v;
}

TEST(Dynamics, VacuumArcMatchesClosedForm) {
  const Vehicle v = VacuumVehicle(1e6);
  RocketSim sim(v, 0.01);
  RigidState s;
  s.p_W = {0.0, 0.0, 100.0};
  s.v_W = {30.0, -10.0, 80.0};
  s.q_WB = TiltedAttitude(0.4, 1.0);
  s.w_B = {0.0, 0.0, 0.0};
  sim.SetFreeFlightState(s);
  const int n = 1000;
  for (int i = 0; i < n; ++i) sim.Step({});
  const double t = sim.time();
  const Eigen::Vector3d p = s.p_W + s.v_W * t + Eigen::Vector3d(0, 0, -0.5 * kG0 * t * t);
  // RK4 integrates a quadratic exactly; what remains is rounding over 1000 steps.
  EXPECT_LT((sim.p_W() - p).norm(), 1e-9 * p.norm());
  EXPECT_LT((sim.v_W() - (s.v_W + Eigen::Vector3d(0, 0, -kG0 * t))).norm(), 1e-9 * s.v_W.norm());
}

TEST(Dynamics, ConstantThrustBurnFollowsRocketEquation) {
  Vehicle v = VacuumVehicle(0.0);
  const double thrust = 100.0, burn = 3.0;
  v.curve = ThrustCurve({0.0, burn}, {thrust, thrust});
  v.exhaust_velocity = 2000.0;
  v.mass.propellant_mass = 0.2;  // more than burnt (0.15 kg): the clamp stays off
  v.burn_time = burn;
  RocketSim sim(v, 0.01);
  sim.SetFreeFlightState(RigidState{});
  while (sim.time() < 2.0 - 1e-12) sim.Step({});
  const double t = sim.time();
  const double m0 = v.mass.Properties(0.0, v.exhaust_velocity).mass;
  const double m1 = m0 - thrust * t / v.exhaust_velocity;
  const double v_expected = v.exhaust_velocity * std::log(m0 / m1) - kG0 * t;
  EXPECT_NEAR(sim.mass(), m1, 1e-12);
  // Smooth right-hand side: RK4's global error at h = 0.01 s is ~ (h/t_scale)^4 v ~ 1e-10 m/s.
  EXPECT_NEAR(sim.v_W().z(), v_expected, 1e-8 * v_expected);
  EXPECT_LT(sim.v_W().head<2>().norm(), 1e-12);
}

TEST(Dynamics, DraggedBodyReachesTerminalVelocity) {
  const Vehicle v = BuildVehicle(test::DefaultAirframe());
  // A draggy body (terminal speed ~20 m/s) so that it settles within a few seconds.
  constexpr double kCd = 20.0;
  TranslationalModel model = v.Translational();
  TranslationalParams<double> prm{kCd, v.exhaust_velocity, 1.0, 1e6};  // motor never lights
  using S = Eigen::Matrix<double, 6, 1>;
  auto f = [&](double t, const S& x) {
    const Eigen::Vector3d vel = x.tail<3>();
    const Eigen::Vector3d axis =
        vel.norm() > 0 ? Eigen::Vector3d(vel.normalized()) : Eigen::Vector3d(0, 0, -1);
    S d;
    d << vel,
        TranslationalAccel<double>(model, prm, t, x.head<3>(), vel, axis, Eigen::Vector3d::Zero());
    return d;
  };
  S x;
  x << 0, 0, 3000, 0, 0, 0;
  double t = 0.0;
  for (int i = 0; i < 3000; ++i, t += 0.01) x = Rk4Step(f, t, x, 0.01);
  const double m = v.liftoff.mass;
  const double rho = AirDensity(x[2]);
  const double vt = std::sqrt(2.0 * m * kG0 / (rho * kCd * v.reference_area));
  // Quasi-steady: the speed lags the local terminal speed by (dv_t/dt) v_t / (2 g), relative
  // v_t^2 / (4 g H_rho) ~ 1e-3 with the density scale height H_rho ~ 9 km.
  EXPECT_NEAR(-x[5], vt, 3e-3 * vt);
  EXPECT_GT(x[2], 0.0);
}

}  // namespace
}  // namespace tvc

namespace tvc {
namespace {

// The design document's eq. 5.8 (docs/DESIGN.md): with the inverse-square model a vertical shot in
// vacuum climbs to the height the energy balance v0^2 / 2 = mu / r1 - mu / r2 gives (mu = g0 r0^2,
// r measured from the Earth's centre), about h^2 / r0 = 3.3 m above the constant-g height v0^2 / (2
// g0) for v0 = 300 m/s. RK4 at 10 ms integrates this smooth problem to far below a millimetre; the
// apogee is located between steps by a cubic Hermite, good to 1 mm here.
TEST(Dynamics, InverseSquareGravityMatchesTheEnergyBalance) {
  Airframe a = test::DefaultAirframe();
  a.aero.cd = 0.0;
  a.aero.cn_alpha_per_rad = 0.0;
  a.site.elevation_m = 1000.0;
  const double v0 = 300.0;
  auto apogee = [&](bool inverse_square) {
    a.site.gravity_inverse_square = inverse_square;
    Vehicle v = BuildVehicle(a);
    v.ignition_time_s = 1e9;  // the motor never fires
    RocketSim sim(v);
    RigidState s;
    s.v_W = Eigen::Vector3d(0.0, 0.0, v0);
    sim.SetFreeFlightState(s);
    while (sim.events().apogee_time < 0.0) sim.Step(SimInputs{});
    return sim.events().apogee_m;
  };
  const double r0 = isa::kEarthRadius;
  const double mu = kG0 * r0 * r0;
  const double r1 = r0 + a.site.elevation_m;
  const double r2 = 1.0 / (1.0 / r1 - v0 * v0 / (2.0 * mu));
  EXPECT_NEAR(apogee(true), r2 - r1, 1e-3);
  EXPECT_NEAR(apogee(false), v0 * v0 / (2.0 * kG0), 1e-3);
  EXPECT_GT(apogee(true) - apogee(false), 3.0);
}

}  // namespace
}  // namespace tvc
