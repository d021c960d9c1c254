// RASP parser and thrust-curve tests.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "core_test_util.hpp"
#include "tvc/core/rasp.hpp"
#include "tvc/core/thrust_curve.hpp"
#include "tvc/core/vehicle.hpp"

namespace tvc {
namespace {

// Expects ParseRasp to throw and the message to start with "<source>:<line>:".
void ExpectRaspError(const std::string& text, int line, const std::string& fragment) {
  try {
    ParseRasp(text, "bad.eng");
    FAIL() << "no error for:\n" << text;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.eng:" + std::to_string(line) + ":", 0), 0u) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

TEST(Rasp, ParsesDefaultMotor) {
  const MotorData m = test::LoadDefaultMotor();
  EXPECT_EQ(m.designation, "I59WN-P");
  EXPECT_EQ(m.maker, "AT");
  EXPECT_EQ(m.delays, "P");
  EXPECT_DOUBLE_EQ(m.diameter_m, 0.038);
  EXPECT_DOUBLE_EQ(m.length_m, 0.232);
  EXPECT_DOUBLE_EQ(m.propellant_kg, 0.272);
  EXPECT_DOUBLE_EQ(m.loaded_kg, 0.487);
  // 35 points in the file plus the prepended (0, 0).
  ASSERT_EQ(m.time_s.size(), 36u);
  EXPECT_EQ(m.time_s.front(), 0.0);
  EXPECT_EQ(m.thrust_n.front(), 0.0);
  EXPECT_DOUBLE_EQ(m.time_s.back(), 8.604);
  EXPECT_DOUBLE_EQ(m.thrust_n[8], 171.786);
}

TEST(Rasp, KeepsCurveStartingAtZero) {
  const MotorData m = ParseRasp("X 10 20 0 0.01 0.02 M\n0 0\n1 5\n2 0\n", "x.eng");
  ASSERT_EQ(m.time_s.size(), 3u);
  EXPECT_EQ(m.source, "x.eng");
}

TEST(Rasp, AcceptsCrLfAndTrailingSemicolon) {
  const MotorData m = ParseRasp("; c\r\nX 10 20 0 0.01 0.02 M\r\n0.5 5\r\n1 0\r\n;\r\n", "x.eng");
  ASSERT_EQ(m.time_s.size(), 3u);
  EXPECT_DOUBLE_EQ(m.thrust_n[1], 5.0);
}

TEST(Rasp, RejectsBadInput) {
  ExpectRaspError("", 1, "no header");
  ExpectRaspError("; only\n", 2, "no header");
  ExpectRaspError("X 10 20 0 0.01 0.02\n", 1, "7 fields");
  ExpectRaspError("X 10 20 0 0.01 abc M\n", 1, "loaded mass");
  ExpectRaspError("X 10 20 0 0.02 0.01 M\n0.1 1\n0.2 0\n", 1, "exceed");
  ExpectRaspError("X 10 20 0 -1 0.01 M\n", 1, "propellant");
  ExpectRaspError("X 10 20 0 0.01 0.02 M\n0.1 1\n0.1 2\n", 3, "strictly increasing");
  ExpectRaspError("X 10 20 0 0.01 0.02 M\n0.1 1\n0.2 -2\n", 3, "negative");
  ExpectRaspError("X 10 20 0 0.01 0.02 M\n0.1 nan\n", 2, "finite");
  ExpectRaspError("X 10 20 0 0.01 0.02 M\n0.1 inf\n", 2, "finite");
  ExpectRaspError("X 10 20 0 0.01 0.02 M\n0.1 1 3\n", 2, "fields");
  ExpectRaspError("X 10 20 0 0.01 0.02 M\n0.1 1\n", 2, "at least 2");
  ExpectRaspError("X 10 20 0 0.01 0.02 M\n0.1 0\n0.2 0\n", 3, "never rises");
}

}  // namespace
}  // namespace tvc

namespace tvc {
namespace {

// The one trapezoid impulse: the running impulse of ThrustCurve, bit for bit; a vector longer
// than the other contributes only its common points.
TEST(ThrustCurve, TrapezoidImpulseIsTheTotalImpulse) {
  const MotorData m = test::LoadDefaultMotor();
  const ThrustCurve curve(m.time_s, m.thrust_n);
  EXPECT_EQ(TrapezoidImpulse(m.time_s, m.thrust_n), curve.total_impulse());
  EXPECT_EQ(TrapezoidImpulse({0.0, 1.0, 2.0}, {0.0, 4.0}), 2.0);
  EXPECT_EQ(TrapezoidImpulse({0.0}, {1.0}), 0.0);
}

TEST(ThrustShape, WarpKeepsTheImpulseAndStretchesTheBurn) {
  const MotorData m = test::LoadDefaultMotor();
  const ThrustCurve nominal(m.time_s, m.thrust_n);
  for (double s : {0.95, 1.0, 1.07}) {
    for (double a : {-0.3, 0.0, 0.1, 0.5}) {
      std::vector<double> t;
      std::vector<double> f;
      WarpThrustCurve(m.time_s, m.thrust_n, s, a, t, f);
      const ThrustCurve warped(t, f);
      // Exact by construction (one renormalising factor): to rounding of the sums.
      EXPECT_NEAR(warped.total_impulse(), nominal.total_impulse(), 1e-9 * nominal.total_impulse());
      // w(T) = s (T + a T / pi sin(pi)) = s T.
      EXPECT_NEAR(warped.burn_time(), s * nominal.burn_time(), 1e-12);
      // The mapped points: the early thrust divided by w'(0) = s (1 + a) (up to the factor, which
      // the point spacing keeps within a few per cent of 1).
      const double early = f[2] / (m.thrust_n[2] / (s * (1.0 + a)));
      EXPECT_NEAR(early, 1.0, 0.03) << "s " << s << " a " << a;
    }
  }
  // A vehicle built with the variation carries the warped curve; the impulse is the thrust
  // scale's alone.
  Airframe af = test::DefaultAirframe();
  VehicleVariation v;
  v.thrust_scale = 1.02;
  v.burn_time_scale = 1.05;
  v.shape_warp = 0.2;
  const Vehicle veh = BuildVehicle(af, v);
  EXPECT_NEAR(veh.total_impulse, 1.02 * nominal.total_impulse(), 1e-9 * nominal.total_impulse());
  EXPECT_NEAR(veh.burn_time, 1.05 * nominal.burn_time(), 1e-12);
  v.shape_warp = 0.6;
  EXPECT_THROW(BuildVehicle(af, v), std::runtime_error);
}

TEST(ThrustShape, PivotShiftMovesTheVehiclesPivot) {
  Airframe af = test::DefaultAirframe();
  VehicleVariation v;
  v.pivot_shift_m = 0.004;
  EXPECT_NEAR(BuildVehicle(af, v).pivot_m, af.gimbal.pivot_m + 0.004, 1e-15);
}

}  // namespace
}  // namespace tvc
