// Integrator and rigid-body kinematics: conservation, the intermediate-axis flip, fourth order,
// quaternion kinematics, the step split at the forcing's kinks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "tvc/core/math.hpp"
#include "tvc/core/rigid_body.hpp"
#include "tvc/core/rk4.hpp"

namespace tvc {
namespace {

using Rot = Eigen::Matrix<double, 7, 1>;  // q (w, x, y, z), w_B

struct TorqueFree {
  Eigen::Matrix3d inertia, inertia_inv;
  Rot operator()(double, const Rot& x) const {
    Rot d;
    const Eigen::Vector4d q = x.head<4>();
    const Eigen::Vector3d w = x.tail<3>();
    d << QuaternionRate<double>(q, w),
        EulerAngularAccel<double>(inertia, inertia_inv, w, Eigen::Vector3d::Zero());
    return d;
  }
};

Rot Integrate(const TorqueFree& f, Rot x, double h, int n) {
  for (int i = 0; i < n; ++i) {
    x = Rk4Step(f, i * h, x, h);
    x.head<4>().normalize();
  }
  return x;
}

TorqueFree MakeBody() {
  TorqueFree f;
  // Three distinct moments, not principal in body axes (a rotated diagonal tensor).
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  f.inertia = r * Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal() * r.transpose();
  f.inertia_inv = f.inertia.inverse();
  return f;
}

TEST(RigidBody, TorqueFreeConservesEnergyAndMomentum) {
  const TorqueFree f = MakeBody();
  Rot x;
  x << 1, 0, 0, 0, 0.5, -0.3, 0.8;
  auto energy = [&](const Rot& s) { return 0.5 * s.tail<3>().dot(f.inertia * s.tail<3>()); };
  auto momentum_W = [&](const Rot& s) {
    const Eigen::Quaterniond q(s[0], s[1], s[2], s[3]);
    return Eigen::Vector3d(q * (f.inertia * s.tail<3>()));
  };
  const double e0 = energy(x);
  const Eigen::Vector3d l0 = momentum_W(x);
  const Rot x1 = Integrate(f, x, 1e-3, 100000);  // 100 s
  // RK4 at h |w| ~ 1e-3: local error ~ (h w)^5 ~ 1e-15, 1e5 steps -> ~1e-10: under the 1e-9 bar.
  EXPECT_LT(std::abs(energy(x1) - e0), 1e-9 * e0);
  EXPECT_LT((momentum_W(x1) - l0).norm(), 1e-9 * l0.norm());
}

TEST(RigidBody, IntermediateAxisFlips) {
  TorqueFree f;
  f.inertia = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  f.inertia_inv = f.inertia.inverse();
  Rot x;
  x << 1, 0, 0, 0, 1e-4, 1.0, 1e-4;  // spin about the intermediate axis, slightly perturbed
  double min_wy = 1.0;
  for (int i = 0; i < 100000; ++i) {
    x = Rk4Step(f, i * 1e-3, x, 1e-3);
    x.head<4>().normalize();
    min_wy = std::min(min_wy, x[5]);
  }
  EXPECT_LT(min_wy, -0.9);  // the spin reversed (Dzhanibekov effect)
}

TEST(Rk4, IsFourthOrder) {
  const TorqueFree f = MakeBody();
  Rot x0;
  x0 << 1, 0, 0, 0, 1.0, -2.0, 1.5;
  const Rot ref = Integrate(f, x0, 1e-4, 20000);
  const double e1 = (Integrate(f, x0, 0.02, 100) - ref).norm();
  const double e2 = (Integrate(f, x0, 0.01, 200) - ref).norm();
  // Error ~ C h^4: halving h divides it by 16 (12..20 allowing for higher-order terms).
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(Quaternion, ConstantRateRotatesByClosedFormAngle) {
  TorqueFree f;
  f.inertia = Eigen::Matrix3d::Identity();  // spherical: the rate stays constant
  f.inertia_inv = f.inertia;
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  Rot x;
  x << 1, 0, 0, 0, w;
  const Rot x1 = Integrate(f, x, 0.01, 1000);
  const Eigen::Quaterniond q(x1[0], x1[1], x1[2], x1[3]);
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(w.norm() * 10.0, w.normalized()));
  EXPECT_LT(q.angularDistance(expected), 1e-9);
}

// dx/dt = |t - 0.3| + |t - 1.6|: a forcing of t alone with kinks at 0.3 and 1.6, which RK4
// integrates exactly (Simpson's rule) on each piece between them.
using Scalar = Eigen::Matrix<double, 1, 1>;
Scalar KinkedRate(double t, const Scalar&) { return Scalar(std::abs(t - 0.3) + std::abs(t - 1.6)); }
double KinkedExact(double t) {  // the integral of KinkedRate from 0 to t
  auto ramp = [](double u, double k) {
    return u < k ? k * u - 0.5 * u * u : 0.5 * k * k + 0.5 * (u - k) * (u - k);
  };
  return ramp(t, 0.3) + ramp(t, 1.6);
}

TEST(Rk4AcrossKinks, SplitsTheStepAtTheKinksInsideIt) {
  const std::vector<double> kinks = {0.3, 1.6};
  std::size_t cursor = 0;
  int pieces = 0;
  auto count = [&](Scalar&) { ++pieces; };
  Scalar x = Scalar::Zero();
  // One step over both kinks: three pieces, each exact.
  x = Rk4AcrossKinks(KinkedRate, 0.0, 2.0, x, kinks, cursor, 1e-9, Rk4LastStage::kAtPieceEnd,
                     count);
  EXPECT_EQ(pieces, 3);
  EXPECT_NEAR(x[0], KinkedExact(2.0), 1e-14);
  // Unsplit, the same step is Simpson's rule across the kinks: off by about 0.2.
  const Scalar whole = Rk4Step(KinkedRate, 0.0, Scalar(Scalar::Zero()), 2.0);
  EXPECT_GT(std::abs(whole[0] - KinkedExact(2.0)), 0.1);
}

TEST(Rk4AcrossKinks, KinksOnTheStepsEndsAreNotSplitAndTheCursorFollowsTime) {
  const std::vector<double> kinks = {0.3, 1.6};
  std::size_t cursor = 0;
  int pieces = 0;
  auto count = [&](Scalar&) { ++pieces; };
  // Steps of 0.1 s from 0 to 2 s: the kinks fall on step ends (within the tolerance), so no step
  // is split, and every step is exact.
  Scalar x = Scalar::Zero();
  for (int i = 0; i < 20; ++i)
    x = Rk4AcrossKinks(KinkedRate, i * 0.1, (i + 1) * 0.1, x, kinks, cursor, 1e-9,
                       Rk4LastStage::kAtStartPlusLength, count);
  EXPECT_EQ(pieces, 20);
  EXPECT_EQ(cursor, kinks.size());
  EXPECT_NEAR(x[0], KinkedExact(2.0), 1e-13);
  // A cursor past the step (time went back) is corrected: the step over 0.3 is split there.
  pieces = 0;
  const Scalar y = Rk4AcrossKinks(KinkedRate, 0.2, 0.5, Scalar(Scalar::Zero()), kinks, cursor, 1e-9,
                                  Rk4LastStage::kAtPieceEnd, count);
  EXPECT_EQ(pieces, 2);
  EXPECT_EQ(cursor, 1u);
  EXPECT_NEAR(y[0], KinkedExact(0.5) - KinkedExact(0.2), 1e-14);
}

TEST(Rk4AcrossKinks, TheLastStageIsAtThePiecesEndAsAsked) {
  const std::vector<double> kinks = {0.3};
  std::vector<double> times;
  auto rate = [&](double t, const Scalar& x) {
    times.push_back(t);
    return KinkedRate(t, x);
  };
  std::size_t cursor = 0;
  const double t0 = 0.1;
  Rk4AcrossKinks(rate, t0, 0.7, Scalar(Scalar::Zero()), kinks, cursor, 1e-9,
                 Rk4LastStage::kAtPieceEnd, [](Scalar&) {});
  ASSERT_EQ(times.size(), 8u);
  EXPECT_EQ(times[3], 0.3);  // the kink itself
  EXPECT_EQ(times[7], 0.7);
  times.clear();
  cursor = 0;
  Rk4AcrossKinks(rate, t0, 0.7, Scalar(Scalar::Zero()), kinks, cursor, 1e-9,
                 Rk4LastStage::kAtStartPlusLength, [](Scalar&) {});
  ASSERT_EQ(times.size(), 8u);
  EXPECT_EQ(times[3], t0 + (0.3 - t0));
  EXPECT_EQ(times[7], 0.3 + (0.7 - 0.3));
}

}  // namespace
}  // namespace tvc
