// Tests of the steady wind profile, its direction convention and the turbulence rotation into W.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "tvc/core/math.hpp"
#include "tvc/core/wind.hpp"

namespace tvc {
namespace {

constexpr double kExact = 1e-12;  // closed forms evaluated in double precision

WindDraw Steady(double speed, double from_deg) {
  WindDraw d;
  d.speed_mps = speed;
  d.from_direction_rad = from_deg * kDegToRad;
  return d;
}

TEST(WindField, DirectionIsWhereTheWindBlowsFrom) {
  // A north wind (from 0 deg) moves the air south (-y); an east wind (from 90 deg) west (-x).
  WindField north(Steady(4.0, 0.0), Rng(1, 0));
  north.Step(0.01, 10.0, 20.0);
  EXPECT_NEAR(north.wind_W().x(), 0.0, kExact);
  EXPECT_NEAR(north.wind_W().y(), -4.0, kExact);
  EXPECT_NEAR(north.wind_W().z(), 0.0, kExact);
  WindField east(Steady(4.0, 90.0), Rng(1, 0));
  east.Step(0.01, 10.0, 20.0);
  EXPECT_NEAR(east.wind_W().x(), -4.0, kExact);
  EXPECT_NEAR(east.wind_W().y(), 0.0, kExact);
  WindField sw(Steady(2.0, 225.0), Rng(1, 0));
  sw.Step(0.01, 10.0, 20.0);
  EXPECT_NEAR(sw.wind_W().x(), std::sqrt(2.0), kExact);
  EXPECT_NEAR(sw.wind_W().y(), std::sqrt(2.0), kExact);
}

TEST(WindField, PowerLawProfileHeldBelowTheFloor) {
  WindDraw d = Steady(5.0, 0.0);
  d.reference_height_m = 10.0;
  d.shear_exponent = 0.14;
  const WindField w(d, Rng(1, 0));
  EXPECT_NEAR(w.SteadySpeed(10.0), 5.0, kExact);
  EXPECT_NEAR(w.SteadySpeed(40.0), 5.0 * std::pow(4.0, 0.14), kExact);
  EXPECT_NEAR(w.SteadySpeed(2.5), 5.0 * std::pow(0.25, 0.14), kExact);
  EXPECT_DOUBLE_EQ(w.SteadySpeed(0.5), w.SteadySpeed(WindField::kProfileFloor));
  EXPECT_DOUBLE_EQ(w.SteadySpeed(-3.0), w.SteadySpeed(WindField::kProfileFloor));
  EXPECT_DOUBLE_EQ(w.SteadySpeed(std::nan("")), w.SteadySpeed(WindField::kProfileFloor));
}

TEST(WindField, ClimbingFollowsTheProfileBetweenRefreshes) {
  // Between re-evaluations the speed continues by its first-order Taylor term; the second-order
  // remainder a (1 - a) / 2 (dh / h)^2 with dh / h <= 1 % bounds the relative error by 1e-5.
  WindDraw d = Steady(5.0, 0.0);
  WindField w(d, Rng(1, 0));
  for (int i = 0; i < 20000; ++i) {
    const double h = 0.05 * i;
    w.Step(0.001, h, 50.0);
    const double exact = w.SteadySpeed(h);
    ASSERT_NEAR(-w.wind_W().y(), exact, 1e-5 * exact) << "h = " << h;
  }
}

TEST(WindField, TurbulenceRotatedAlongCrossAndUp) {
  WindDraw d = Steady(6.0, 30.0);
  d.turbulence = true;
  d.turbulence_scale = 1.3;
  WindField w(d, Rng(3, 0));
  const Eigen::Vector3d along(-std::sin(30.0 * kDegToRad), -std::cos(30.0 * kDegToRad), 0.0);
  const Eigen::Vector3d cross = Eigen::Vector3d::UnitZ().cross(along);
  double sum_sq = 0.0;
  for (int i = 0; i < 500; ++i) {
    w.Step(0.01, 50.0, 40.0);
    const Eigen::Vector3d uvw = w.turbulence_uvw();
    const Eigen::Vector3d gust = w.wind_W() - w.SteadySpeed(50.0) * along;
    EXPECT_NEAR(gust.dot(along), uvw.x(), 1e-12);
    EXPECT_NEAR(gust.dot(cross), uvw.y(), 1e-12);
    EXPECT_NEAR(gust.z(), uvw.z(), 1e-12);
    sum_sq += uvw.squaredNorm();
  }
  EXPECT_GT(sum_sq, 0.0);
}

TEST(WindField, TurbulenceScalesWithTheDrawnIntensity) {
  // Same stream, scale 2 against scale 1: the filter states are identical, the output doubles.
  WindDraw d1 = Steady(6.0, 0.0);
  d1.turbulence = true;
  WindDraw d2 = d1;
  d2.turbulence_scale = 2.0;
  WindField a(d1, Rng(4, 0));
  WindField b(d2, Rng(4, 0));
  for (int i = 0; i < 100; ++i) {
    a.Step(0.01, 30.0, 50.0);
    b.Step(0.01, 30.0, 50.0);
    EXPECT_NEAR((b.turbulence_uvw() - 2.0 * a.turbulence_uvw()).norm(), 0.0, 1e-12);
  }
}

TEST(WindField, NoTurbulenceWithoutWindOrWhenOff) {
  WindDraw calm;
  calm.turbulence = true;  // W20 = 0: the MIL-HDBK-1797 intensity is zero
  WindField c(calm, Rng(5, 0));
  WindDraw off = Steady(5.0, 0.0);
  off.turbulence = false;
  WindField o(off, Rng(5, 0));
  for (int i = 0; i < 50; ++i) {
    c.Step(0.01, 20.0, 30.0);
    o.Step(0.01, 20.0, 30.0);
    EXPECT_EQ(c.wind_W(), Eigen::Vector3d::Zero());
    EXPECT_NEAR((o.wind_W() - Eigen::Vector3d(0.0, -o.SteadySpeed(20.0), 0.0)).norm(), 0.0, kExact);
  }
}

TEST(WindField, RejectsUnphysicalDraws) {
  WindDraw d = Steady(-1.0, 0.0);
  EXPECT_THROW(WindField(d, Rng(1, 0)), std::runtime_error);
  d = Steady(1.0, 0.0);
  d.reference_height_m = 0.0;
  EXPECT_THROW(WindField(d, Rng(1, 0)), std::runtime_error);
  d = Steady(1.0, std::nan(""));
  EXPECT_THROW(WindField(d, Rng(1, 0)), std::runtime_error);
}

}  // namespace
}  // namespace tvc
