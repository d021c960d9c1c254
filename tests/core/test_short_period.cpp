// The passive rocket's short-period (weathercock) motion against its derivation.
//
// Pitch plane, body axis at theta from vertical, velocity at gamma, alpha = theta - gamma, no
// thrust, no axial drag (C_d = 0, so the speed changes by gravity and the normal force alone):
//   normal force  N = qbar A C_N_alpha sin(alpha),  qbar = rho V^2 / 2, at the CP;
//   stiffness     k = qbar A C_N_alpha (x_cp - x_cg)                      [N m / rad]
//   damping       c = (rho V A / 2) sum_i C_N_alpha_i (x_i - x_cg)^2     [N m s / rad]
//                 (each lifting component i sees the local angle q (x_i - x_cg) / V);
//   I q' = -N (x_cp - x_cg) - c q,   theta' = q,
//   m V gamma' = N cos(alpha) + m g sin(gamma),   V' = -g cos(gamma) - (N / m) sin(alpha),
//   z' = V cos(gamma).
// Linearised at fixed speed it is the classical short period,
//   s^2 + (c / I + Z_a) s + (k + c Z_a) / I = 0,  Z_a = qbar A C_N_alpha / (m V),
// so omega_n grows with V and zeta (about 0.12 for the default airframe) hardly depends on it.
// The 6-DoF model (vectors, quaternions, body-frame damping) must follow these five equations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core_test_util.hpp"
#include "tvc/core/atmosphere.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/rk4.hpp"
#include "tvc/core/rocket_sim.hpp"

namespace tvc {
namespace {

struct PitchPlane {
  double m, inertia, area, cna, arm, damping_sum, z0;
  // State (theta, q, gamma, V, z).
  using S = Eigen::Matrix<double, 5, 1>;
  S Rate(const S& x) const {
    const double alpha = x[0] - x[2];
    const double v = x[3];
    const double rho = AirDensity(x[4]);
    const double n = 0.5 * rho * v * v * area * cna * std::sin(alpha);
    const double c = 0.5 * rho * v * area * damping_sum;
    S d;
    d << x[1], (-n * arm - c * x[1]) / inertia,
        (n * std::cos(alpha) / m + kG0 * std::sin(x[2])) / v,
        -kG0 * std::cos(x[2]) - n / m * std::sin(alpha), v * std::cos(x[2]);
    return d;
  }
};

TEST(ShortPeriod, SimulatedWeathercockingFollowsTheDerivation) {
  Airframe a = test::DefaultAirframe();
  a.aero.cd = 0.0;
  Vehicle v = BuildVehicle(a);
  v.ignition_time_s = 1e9;  // no thrust: constant mass, CG and inertia
  const MassProperties mp = v.liftoff;
  const double sum_x2 =
      v.damping_s2 - 2.0 * mp.cg_m * v.damping_s1 + mp.cg_m * mp.cg_m * v.damping_s0;
  const PitchPlane model{mp.mass,    mp.inertia_transverse, v.reference_area,
                         v.cn_alpha, v.cp_m - mp.cg_m,      sum_x2,
                         300.0};
  ASSERT_GT(model.arm, 0.0);  // statically stable
  const double theta0 = 2.0 * kPi / 180.0;
  for (const double v0 : {30.0, 60.0, 100.0, 200.0}) {
    SCOPED_TRACE(v0);
    // Closed-form short period at the start.
    const double rho = AirDensity(model.z0);
    const double qbar = 0.5 * rho * v0 * v0;
    const double k = qbar * model.area * model.cna * model.arm;
    const double c = 0.5 * rho * v0 * model.area * model.damping_sum;
    const double za = qbar * model.area * model.cna / (model.m * v0);
    const double wn = std::sqrt((k + c * za) / model.inertia);
    const double zeta = (c / model.inertia + za) / (2.0 * wn);
    std::printf("V %5.0f m/s: k %.4f N m/rad, c %.5f N m s/rad, omega_n %.2f rad/s, zeta %.3f\n",
                v0, k, c, wn, zeta);

    // The 6-DoF model: flying up at v0, the axis tilted theta0 toward East, no rotation.
    RocketSim sim(v, 0.001);
    RigidState s;
    s.p_W = {0.0, 0.0, model.z0};
    s.v_W = {0.0, 0.0, v0};
    s.q_WB = TiltedAttitude(theta0, 0.5 * kPi);
    sim.SetFreeFlightState(s);
    PitchPlane::S x;
    x << theta0, 0.0, 0.0, v0, model.z0;
    const double t_end = std::min(3.0, 4.0 * 2.0 * kPi / wn);  // four periods, or 3 s
    double max_err = 0.0, max_alpha = 0.0;
    constexpr int kSub = 10;
    while (sim.time() < t_end) {
      sim.Step({});
      for (int i = 0; i < kSub; ++i)
        x = Rk4Step([&](double, const PitchPlane::S& y) { return model.Rate(y); }, 0.0, x,
                    1e-3 / kSub);
      const Eigen::Vector3d axis = sim.q_WB() * Eigen::Vector3d::UnitZ();
      const double theta = std::atan2(axis.x(), axis.z());
      const double gamma = std::atan2(sim.v_W().x(), sim.v_W().z());
      max_err = std::max({max_err, std::abs(theta - x[0]), std::abs(gamma - x[2])});
      max_alpha = std::max(max_alpha, std::abs(theta - gamma));
      // Pitch plane only: nothing leaks into y.
      ASSERT_LT(std::abs(axis.y()), 1e-12);
    }
    EXPECT_GT(max_alpha, 0.9 * theta0);
    // The two integrations differ by the RK4 error at 1 ms, far below 0.1 % of theta0.
    EXPECT_LT(max_err, 1e-3 * theta0);
  }
}

}  // namespace
}  // namespace tvc
