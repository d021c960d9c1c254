// The gimbal sign convention (docs/DESIGN.md, "Frames"): the corrective command rights a tilted
// rocket.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core_test_util.hpp"
#include "tvc/core/rocket_sim.hpp"

namespace tvc {
namespace {

// Tilt after 0.3 s of burn with the command gimbal_i = -asin(I alpha_i / (T l)), where the desired
// angular acceleration is alpha_B = Kp * (e_z x up_B) - Kd * w_B: it turns body z toward the
// launch-frame vertical up_B = q_WB* (0, 0, 1) and holds no roll component.
double TiltAfterCorrection(double roll, bool correct) {
  Vehicle v = BuildVehicle(test::DefaultAirframe());
  v.cd = 0.0;  // isolate the thrust torque
  v.cn_alpha = 0.0;
  v.damping_s0 = v.damping_s1 = v.damping_s2 = 0.0;
  RocketSim sim(v, 0.01);
  RigidState s;
  s.p_W = {0, 0, 100};
  s.q_WB = TiltedAttitude(0.1, 0.7) *
           Eigen::Quaterniond(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()));
  sim.SetFreeFlightState(s);
  for (int i = 0; i < 30; ++i) {
    SimInputs in;
    const double thrust = sim.thrust();
    if (correct && thrust > 1.0) {
      const Eigen::Vector3d up_B = sim.q_WB().conjugate() * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d alpha = 20.0 * Eigen::Vector3d::UnitZ().cross(up_B) - 5.0 * sim.w_B();
      const MassProperties mp = sim.mass_properties();
      const double l = v.pivot_m - mp.cg_m;
      auto cmd = [&](double a) {
        return -std::asin(std::clamp(mp.inertia_transverse * a / (thrust * l), -1.0, 1.0));
      };
      in.gimbal_x_rad = std::clamp(cmd(alpha.x()), -0.087, 0.087);
      in.gimbal_y_rad = std::clamp(cmd(alpha.y()), -0.087, 0.087);
    }
    sim.Step(in);
  }
  return sim.tilt();
}

TEST(GimbalSign, CorrectiveCommandRightsTheRocketAtAnyRoll) {
  for (const double roll_deg : {0.0, 45.0, 90.0, 180.0}) {
    const double roll = roll_deg * kPi / 180.0;
    const double free_tilt = TiltAfterCorrection(roll, false);
    const double corrected = TiltAfterCorrection(roll, true);
    // Without torque the tilt stays at 0.1 rad; the correction must bring it well toward 0.
    EXPECT_NEAR(free_tilt, 0.1, 1e-9) << roll_deg;
    EXPECT_LT(corrected, 0.5 * free_tilt) << roll_deg;
  }
}

}  // namespace
}  // namespace tvc
