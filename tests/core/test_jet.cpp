// The templated translational model differentiates correctly with ceres::Jet.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core_test_util.hpp"
#include "tvc/core/translational.hpp"
#include "tvc/core/vehicle.hpp"

namespace tvc {
namespace {

using J = ceres::Jet<double, 2>;  // d/d(cd), d/d(v_e)

TEST(Jet, AccelerationDerivativesMatchFiniteDifference) {
  const Vehicle v = BuildVehicle(test::DefaultAirframe());
  const TranslationalModel model = v.Translational();
  const double t = 2.0, cd = 0.45, ve = v.exhaust_velocity;
  const Eigen::Vector3d p(5, 3, 150), vel(2, 1, 60),
      axis = Eigen::Vector3d(0.05, 0.02, 1).normalized();
  const Eigen::Vector3d wind(3, -1, 0);
  TranslationalParams<J> pj{J(cd, 0), J(ve, 1), J(1.0), J(0.0)};
  const Vec3<J> a = TranslationalAccel<J>(model, pj, J(t), p.cast<J>(), vel.cast<J>(),
                                          axis.cast<J>(), wind.cast<J>());
  auto eval = [&](double c, double e) {
    TranslationalParams<double> pd{c, e, 1.0, 0.0};
    return TranslationalAccel<double>(model, pd, t, p, vel, axis, wind);
  };
  // Central differences: truncation ~ f''' h^2 / 6, relative ~1e-8 for these steps.
  const double hc = 1e-4 * cd, he = 1e-4 * ve;
  const Eigen::Vector3d dcd = (eval(cd + hc, ve) - eval(cd - hc, ve)) / (2 * hc);
  const Eigen::Vector3d dve = (eval(cd, ve + he) - eval(cd, ve - he)) / (2 * he);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a[i].v[0], dcd[i], 1e-6 * dcd.norm() + 1e-12);
    EXPECT_NEAR(a[i].v[1], dve[i], 1e-6 * dve.norm() + 1e-12);
  }
  EXPECT_LT(dcd.z(), 0.0);  // more drag, less upward acceleration
  EXPECT_LT(dve.z(), 0.0);  // higher v_e: less propellant burnt by t, a heavier rocket
}

// Through a C_d(Mach) curve the derivatives carry the curve's slope (and the speed of sound's
// change with height): the same finite-difference check at a point on a steep segment, with the
// derivative with respect to the height as well.
TEST(Jet, DragCurveDerivativesMatchFiniteDifference) {
  Airframe af = test::DefaultAirframe();
  af.aero.cd_mach = {{0.0, 0.45}, {0.1, 0.45}, {0.3, 0.9}, {0.5, 0.6}};
  const Vehicle v = BuildVehicle(af);
  const TranslationalModel model = v.Translational();
  using J3 = ceres::Jet<double, 3>;                           // d/d(cd), d/d(speed), d/d(z)
  const double t = 2.0, cd = 0.45, z0 = 300.0, speed = 70.0;  // Mach 0.21
  const Eigen::Vector3d axis = Eigen::Vector3d(0.05, 0.02, 1).normalized();
  const Vec3<J3> wind = Vec3<J3>::Zero();
  TranslationalParams<J3> pj{J3(cd, 0), J3(v.exhaust_velocity), J3(1.0), J3(0.0)};
  const Vec3<J3> pos(J3(0.0), J3(0.0), J3(z0, 2));
  const Vec3<J3> vel = (J3(speed, 1) * axis.cast<J3>()).eval();
  const Vec3<J3> a = TranslationalAccel<J3>(model, pj, J3(t), pos, vel, axis.cast<J3>(), wind);
  auto eval = [&](double c, double s, double z) {
    TranslationalParams<double> pd{c, v.exhaust_velocity, 1.0, 0.0};
    return TranslationalAccel<double>(model, pd, t, Eigen::Vector3d(0, 0, z), s * axis, axis,
                                      Eigen::Vector3d::Zero());
  };
  const Eigen::Vector3d dcd =
      (eval(1.0001 * cd, speed, z0) - eval(0.9999 * cd, speed, z0)) / (0.0002 * cd);
  const Eigen::Vector3d dv = (eval(cd, speed + 0.01, z0) - eval(cd, speed - 0.01, z0)) / 0.02;
  const Eigen::Vector3d dz = (eval(cd, speed, z0 + 0.5) - eval(cd, speed, z0 - 0.5)) / 1.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a[i].v[0], dcd[i], 1e-6 * dcd.norm() + 1e-12);
    EXPECT_NEAR(a[i].v[1], dv[i], 1e-6 * dv.norm() + 1e-12);
    EXPECT_NEAR(a[i].v[2], dz[i], 1e-5 * dz.norm() + 1e-12);
  }
  // On the rising segment drag grows faster than V^2: d|D|/dV = (2 + M r'/r) |D| / V, with
  // r' = (0.9 / 0.45 - 1) / 0.2 = 5 per Mach and M r'/r = 0.21 * 5 / 1.55 = 0.68 here; a
  // constant C_d gives exactly 2.
  const Eigen::Vector3d a_none = eval(cd, 0.0, z0);  // thrust and gravity only
  const double drag = (a_none - eval(cd, speed, z0)).dot(axis);
  EXPECT_GT(-dv.dot(axis) * speed / drag, 2.3);
}

}  // namespace
}  // namespace tvc
