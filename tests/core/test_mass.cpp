// The mass model of the default airframe (docs/DESIGN.md, "The default airframe and motor") against
// sums done by hand: mass, centre of mass and inertia at liftoff, mid-burn and burnout, the
// propellant burnt as impulse / v_e, and the clamp at the loaded propellant.
//
// Hand figures (docs/DESIGN.md, "The default airframe and motor", and the I59WN-P's RASP header):
//   rocket without motor 1.9 kg at 0.85 m, I_t 0.30, I_a 0.0030 kg m^2 about its own CG;
//   motor loaded 0.487 kg, propellant 0.272 kg, so casing 0.215 kg; motor CG 0.116 m forward of
//   the nozzle exit at 1.45 m: 1.334 m; casing a thin tube r = 0.019 m, L = 0.232 m; propellant a
//   solid cylinder of the motor's 38 mm diameter and length.
// Liftoff: m = 1.9 + 0.487 = 2.387 kg, x = (1.9 * 0.85 + 0.487 * 1.334) / 2.387 = 0.94875 m.
// Burnout: m = 1.9 + 0.215 = 2.115 kg, x = (1.9 * 0.85 + 0.215 * 1.334) / 2.115 = 0.89920 m.
// Inertia: each part's own inertia plus m d^2 about the combined CG (parallel axis). The test
// sums it a second way, about the nose tip and shifted once: I_cg = sum(I_i + m_i x_i^2) - m x^2,
// which at liftoff is 2.54164 - 2.387 * 0.94875^2 = 0.3931 kg m^2.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core_test_util.hpp"
#include "tvc/core/mass_model.hpp"
#include "tvc/core/vehicle.hpp"

namespace tvc {
namespace {

// The hand sums and the model are the same few double operations in a different order: they
// agree to rounding (1e-12 relative is a thousand times that, far below any modelling slip).
constexpr double kRound = 1e-12;

constexpr double kRocketMass = 1.9, kRocketCg = 0.85, kRocketIt = 0.30, kRocketIa = 0.0030;
constexpr double kLoaded = 0.487, kPropellant = 0.272, kCasing = kLoaded - kPropellant;
constexpr double kMotorCg = 1.45 - 0.116, kMotorLength = 0.232;
constexpr double kCasingRadius = 0.019, kPropellantRadius = 0.038 / 2;

// The default airframe's mass properties with `propellant` kg left, summed about the nose tip.
MassProperties HandSum(double propellant) {
  const double m = kRocketMass + kCasing + propellant;
  const double x = (kRocketMass * kRocketCg + (kCasing + propellant) * kMotorCg) / m;
  const double l2 = kMotorLength * kMotorLength;
  const double rc2 = kCasingRadius * kCasingRadius, rp2 = kPropellantRadius * kPropellantRadius;
  const double casing_it = kCasing * (rc2 / 2 + l2 / 12);         // thin tube
  const double propellant_it = propellant * (3 * rp2 + l2) / 12;  // solid cylinder
  const double about_tip = kRocketIt + kRocketMass * kRocketCg * kRocketCg + casing_it +
                           propellant_it + (kCasing + propellant) * kMotorCg * kMotorCg;
  const double axial = kRocketIa + kCasing * rc2 + propellant * rp2 / 2;
  return {m, x, about_tip - m * x * x, axial};
}

void ExpectSame(const MassProperties& got, const MassProperties& want) {
  EXPECT_NEAR(got.mass, want.mass, kRound * want.mass);
  EXPECT_NEAR(got.cg_m, want.cg_m, kRound * want.cg_m);
  // The nose-tip sum cancels ~2.5 against ~2.1 kg m^2: allow for that loss of digits.
  EXPECT_NEAR(got.inertia_transverse, want.inertia_transverse, 100 * kRound);
  EXPECT_NEAR(got.inertia_axial, want.inertia_axial, kRound * want.inertia_axial);
}

TEST(MassModel, LiftoffMatchesTheHandSum) {
  const Vehicle v = BuildVehicle(test::DefaultAirframe());
  const MassProperties want = HandSum(kPropellant);
  // The hand figures of the banner, to the digits written there.
  EXPECT_NEAR(want.mass, 2.387, 1e-12);
  EXPECT_NEAR(want.cg_m, 0.94875, 5e-6);
  EXPECT_NEAR(want.inertia_transverse, 0.3931, 5e-5);
  ExpectSame(v.liftoff, want);
  ExpectSame(v.mass.Properties(0.0, v.exhaust_velocity), want);
}

TEST(MassModel, BurnoutMatchesTheHandSum) {
  const Vehicle v = BuildVehicle(test::DefaultAirframe());
  const MassProperties want = HandSum(0.0);
  EXPECT_NEAR(want.mass, 2.115, 1e-12);
  EXPECT_NEAR(want.cg_m, 0.89920, 5e-6);
  // The default v_e = total impulse / propellant burns exactly the loaded propellant: at the
  // total impulse nothing is left but rounding.
  EXPECT_NEAR(v.mass.PropellantLeft(v.total_impulse, v.exhaust_velocity), 0.0, 1e-15);
  ExpectSame(v.burnout, want);
  // The CG moves forward as the propellant (aft of the CG) burns.
  EXPECT_LT(v.burnout.cg_m, v.liftoff.cg_m);
  EXPECT_LT(v.burnout.inertia_transverse, v.liftoff.inertia_transverse);
}

TEST(MassModel, MidBurnFollowsImpulseOverExhaustVelocity) {
  const Vehicle v = BuildVehicle(test::DefaultAirframe());
  const double ve = v.exhaust_velocity;
  for (double impulse : {50.0, 200.0, 400.0}) {
    SCOPED_TRACE(impulse);
    const double left = kPropellant - impulse / ve;  // mdot = T / v_e, integrated
    EXPECT_NEAR(v.mass.PropellantLeft(impulse, ve), left, kRound * kPropellant);
    EXPECT_NEAR(v.mass.Mass(impulse, ve), kRocketMass + kCasing + left, kRound);
    ExpectSame(v.mass.Properties(impulse, ve), HandSum(left));
  }
}

TEST(MassModel, BurntPropellantIsClampedAtTheLoadedMass) {
  const Vehicle v = BuildVehicle(test::DefaultAirframe());
  // An exhaust velocity below impulse / propellant would burn more than is loaded: half the
  // default burns it all by half the impulse, and the mass then stays at the burnt-out figure.
  const double ve = 0.5 * v.total_impulse / kPropellant;
  for (double impulse : {0.5 * v.total_impulse, 0.75 * v.total_impulse, v.total_impulse}) {
    SCOPED_TRACE(impulse);
    EXPECT_EQ(v.mass.PropellantLeft(impulse, ve), 0.0);
    EXPECT_NEAR(v.mass.Mass(impulse, ve), kRocketMass + kCasing, kRound);
    ExpectSame(v.mass.Properties(impulse, ve), HandSum(0.0));
  }
  // Before that point it burns at twice the default rate.
  const double impulse = 0.25 * v.total_impulse;
  EXPECT_NEAR(v.mass.PropellantLeft(impulse, ve), 0.5 * kPropellant, kRound * kPropellant);
}

TEST(MassModel, JetDerivativeOfMassWithExhaustVelocity) {
  // m = m_dry + m_p - I / v_e, so dm/dv_e = I / v_e^2 while propellant is left, 0 once clamped.
  const Vehicle v = BuildVehicle(test::DefaultAirframe());
  using J = ceres::Jet<double, 1>;
  const double ve = v.exhaust_velocity, impulse = 200.0;
  const J m = v.mass.Mass(J(impulse), J(ve, 0));
  EXPECT_NEAR(m.a, v.mass.Mass(impulse, ve), kRound);
  EXPECT_NEAR(m.v[0], impulse / (ve * ve), kRound * impulse / (ve * ve));
  const J clamped = v.mass.Mass(J(v.total_impulse), J(0.5 * ve, 0));
  EXPECT_EQ(clamped.v[0], 0.0);
}

}  // namespace
}  // namespace tvc
