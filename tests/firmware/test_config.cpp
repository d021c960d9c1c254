// DefaultConfig() against the header the host build compiles (the reference header,
// firmware/reference/tvc_gains.h: the hand-chosen default gains), and the run-time biquad design
// against the header's coefficients.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tvc/fw/config.hpp"
#include "tvc/fw/filter.hpp"
#include "tvc_gains.h"

namespace tvc::fw {
namespace {

namespace g = tvc::gains;

TEST(DefaultConfig, MatchesTheGeneratedHeader) {
  const Config c = DefaultConfig();
  EXPECT_EQ(c.kp_per_s2, static_cast<float>(g::kKp_per_s2));
  EXPECT_EQ(c.ki_per_s3, static_cast<float>(g::kKi_per_s3));
  EXPECT_EQ(c.kd_per_s, static_cast<float>(g::kKd_per_s));
  EXPECT_EQ(c.cutoff_hz, static_cast<float>(g::kCutoff_hz));
  EXPECT_EQ(c.control_rate_hz, static_cast<float>(g::kControlRate_hz));
  EXPECT_EQ(c.rocket_mass_kg, static_cast<float>(g::kRocketMass_kg));
  EXPECT_EQ(c.rocket_cg_m, static_cast<float>(g::kRocketCg_m));
  EXPECT_EQ(c.rocket_inertia_transverse_kgm2, static_cast<float>(g::kRocketInertiaTransverse_kgm2));
  EXPECT_EQ(c.casing_mass_kg, static_cast<float>(g::kCasingMass_kg));
  EXPECT_EQ(c.propellant_mass_kg, static_cast<float>(g::kPropellantMass_kg));
  EXPECT_EQ(c.motor_cg_m, static_cast<float>(g::kMotorCg_m));
  EXPECT_EQ(c.motor_length_m, static_cast<float>(g::kMotorLength_m));
  EXPECT_EQ(c.casing_radius_m, static_cast<float>(g::kCasingRadius_m));
  EXPECT_EQ(c.propellant_radius_m, static_cast<float>(g::kPropellantRadius_m));
  EXPECT_EQ(c.pivot_m, static_cast<float>(g::kPivot_m));
  EXPECT_EQ(c.cd, static_cast<float>(g::kCd));
  EXPECT_EQ(c.reference_area_m2, static_cast<float>(g::kReferenceArea_m2));
  EXPECT_EQ(c.exhaust_velocity_mps, static_cast<float>(g::kExhaustVelocity_mps));
  EXPECT_EQ(c.site_elevation_m, static_cast<float>(g::kSiteElevation_m));
  EXPECT_EQ(c.main_altitude_m, static_cast<float>(g::kMainAltitude_m));
  EXPECT_NEAR(c.max_gimbal_rad, g::kMaxGimbal_deg * 3.14159265358979323846 / 180.0, 1e-7);
  EXPECT_EQ(c.servo_update_hz, static_cast<float>(g::kServoUpdate_hz));
  EXPECT_EQ(std::string(c.provenance).rfind("tool=", 0), 0u);
  EXPECT_NE(std::string(c.provenance).find(g::kProvenanceObjective), std::string::npos);
  EXPECT_TRUE(c.control_enabled);
  EXPECT_TRUE(c.use_gyro_attitude);
  EXPECT_NEAR(c.burnout_thrust_n, 22.24, 0.01);    // 5 lbf
  EXPECT_NEAR(c.ground_altitude_m, 0.6096, 1e-6);  // 2 ft
}

TEST(DefaultConfig, RuntimeBiquadMatchesTheHeader) {
  // The header's coefficients are the double-precision design; the firmware designs in float:
  // tan() and a handful of operations, a few float ulps (6e-8) of O(1) values.
  // (Any header the tool writes holds the double design: tests/tuner/test_gains_header.cpp.)
  constexpr double kTolerance = 1e-6;
  const BiquadCoefficients c = DesignButterworthLowPass(static_cast<float>(g::kControlRate_hz),
                                                        static_cast<float>(g::kCutoff_hz));
  EXPECT_NEAR(c.b0, g::kBiquadB0, kTolerance);
  EXPECT_NEAR(c.b1, g::kBiquadB1, kTolerance);
  EXPECT_NEAR(c.b2, g::kBiquadB2, kTolerance);
  EXPECT_NEAR(c.a1, g::kBiquadA1, kTolerance);
  EXPECT_NEAR(c.a2, g::kBiquadA2, kTolerance);
  // And the header's own coefficients are a unit-DC-gain Butterworth.
  EXPECT_NEAR(g::kBiquadB0 + g::kBiquadB1 + g::kBiquadB2, 1.0 + g::kBiquadA1 + g::kBiquadA2, 1e-12);
}

TEST(DefaultConfig, TheHostBuildCompilesTheReferenceHeader) {
  EXPECT_STREQ(g::kProvenanceTool, "tvc-tune 0.1.0");
  EXPECT_STREQ(g::kProvenanceObjective, "hand-chosen default");
  EXPECT_EQ(g::kProvenanceFlights, 0.0);
}

}  // namespace
}  // namespace tvc::fw
