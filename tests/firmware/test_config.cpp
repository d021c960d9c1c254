// DefaultConfig() built from the header the host build compiles (the reference header,
// firmware/reference/tvc_gains.h: the hand-chosen default gains), and the run-time biquad design
// against the header's coefficients.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tvc/fw/config.hpp"
#include "tvc/fw/filter.hpp"
#include "tvc/fw/units.hpp"
#include "tvc_gains.h"

namespace tvc::fw {
namespace {

namespace g = tvc::gains;

// Every figure of the header reaches DefaultConfig through config_table.hpp: the tuner's reader
// of the same header gives the same Config (tests/tuner/test_gains_header.cpp, ConfigTable.*).
// What DefaultConfig sets beyond the header:
TEST(DefaultConfig, SetsTheFlightLogicBeyondTheHeader) {
  const Config c = DefaultConfig();
  EXPECT_EQ(std::string(c.provenance).rfind("tool=", 0), 0u);
  EXPECT_NE(std::string(c.provenance).find(g::kProvenanceObjective), std::string::npos);
  EXPECT_TRUE(c.control_enabled);
  EXPECT_TRUE(c.use_gyro_attitude);
  EXPECT_NEAR(c.burnout_thrust_n, 22.24, 0.01);    // 5 lbf
  EXPECT_NEAR(c.ground_altitude_m, 0.6096, 1e-6);  // 2 ft
  // The gimbal limit crosses from the header's degrees to radians.
  EXPECT_NEAR(c.max_gimbal_rad, g::kMaxGimbal_deg * units::kPi / 180.0, 1e-7);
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
