// Barrowman's method against configurations published with their Barrowman results, and against a
// hand calculation of the default airframe's geometry with the equations as published
// (Barrowman & Barrowman 1966, NAR TIR-33; reproduced in Stine's Handbook of Model Rocketry and
// on Culp's Barrowman page).
//
// Published configurations (inputs and results in inches, as printed):
//   [TIR-33] J. S. Barrowman, "Calculating the Center of Pressure of a Model Rocket", Centuri
//            Technical Information Report TIR-33, 1970: the Javelin (pp. 21-22) and the
//            Arcon-Hi sustainer alone (pp. 27-29).
//   [NARAM-8] J. S. and J. A. Barrowman, "The Theoretical Prediction of the Center of Pressure",
//            NARAM-8 R&D report, 1966: the Aerobee 350 (pp. 47-50).
// All three are an ogive nose, a cylindrical body and one set of four trapezoidal fins: exactly
// the components tvc::Barrowman models (no transition, shoulder or boat tail). The other worked
// examples of those reports (Testbed II with its boat tail, the Recruiter with its shoulder and six
// fins, the two-stage Arcon-Hi with two fin sets) contain components we do not model and are left
// out. The printed values are slide-rule results to three or four figures, and the printed
// fin slopes use mid-chord lengths measured from the drawings (Aerobee: 39.7 in, where the
// geometry gives 40.5 in), which moves the fin slope by a few tenths of a percent; the issue's
// 2 % bar is well clear of both.
#include <gtest/gtest.h>

#include <cmath>

#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/barrowman.hpp"
#include "tvc/core/math.hpp"

namespace tvc {
namespace {

// The bar: 2 % on C_N_alpha and CP.
constexpr double kRel = 0.02;
constexpr double kInch = 0.0254;  // m

struct PublishedCase {
  const char* name;
  // Geometry, inches.
  double nose_length, diameter, root_chord, tip_chord, span, sweep, root_le_station;
  // Printed results: fins' slope and CP station, total slope and CP station (inches).
  double fin_cn_alpha, fin_cp, cn_alpha, cp;
};

// Geometry and printed results as published (see the banner for the pages).
constexpr PublishedCase kPublished[] = {
    // [TIR-33] pp. 21-22: nose 2.0 at 1.68 in, fins 33.9 at 11.86 in, total 35.9 at 11.3 in.
    {"Javelin (TIR-33 pp. 21-22)", 3.6, 0.75, 1.6, 0.85, 1.65, 0.75, 11.2, 33.9, 11.86, 35.9, 11.3},
    // [TIR-33] pp. 27-29: nose 2.0 at 2.45 in, sustainer fins 30.2 at 18.86 in, sustainer alone
    // 32.2 at 17.9 in.
    {"Arcon-Hi sustainer (TIR-33 pp. 27-29)", 5.25, 1.04, 1.9, 1.05, 2.2, 0.85, 18.1, 30.2, 18.86,
     32.2, 17.9},
    // [NARAM-8] pp. 47-50: nose 2.0 at 51.3 in, fins 19.5 at 425.37 in, total 21.5 at 391 in.
    {"Aerobee 350 (NARAM-8 pp. 47-50)", 110.0, 22.0, 50.0, 25.0, 34.2, 34.2, 400.45, 19.5, 425.37,
     21.5, 391.0},
};

TEST(Barrowman, PublishedWorkedExamplesWithinTwoPercent) {
  for (const PublishedCase& c : kPublished) {
    SCOPED_TRACE(c.name);
    BodyParams body;
    body.diameter_m = c.diameter * kInch;
    NoseParams nose{NoseShape::kOgive, c.nose_length * kInch};
    FinParams fins;
    fins.count = 4;
    fins.root_chord_m = c.root_chord * kInch;
    fins.tip_chord_m = c.tip_chord * kInch;
    fins.span_m = c.span * kInch;
    fins.sweep_m = c.sweep * kInch;
    fins.position_m = c.root_le_station * kInch;
    const BarrowmanResult r = Barrowman(body, nose, fins);
    EXPECT_DOUBLE_EQ(r.nose.cn_alpha, 2.0);
    EXPECT_NEAR(r.fins.cn_alpha, c.fin_cn_alpha, kRel * c.fin_cn_alpha);
    EXPECT_NEAR(r.fins.cp_m / kInch, c.fin_cp, kRel * c.fin_cp);
    EXPECT_NEAR(r.cn_alpha, c.cn_alpha, kRel * c.cn_alpha);
    EXPECT_NEAR(r.cp_m / kInch, c.cp, kRel * c.cp);
  }
}

TEST(Barrowman, ResultsDoNotDependOnTheLengthUnit) {
  // Slopes are ratios of lengths and CPs are lengths: the Javelin in inches and in metres agree.
  const PublishedCase& c = kPublished[0];
  auto run = [&](double unit) {
    BodyParams body;
    body.diameter_m = c.diameter * unit;
    FinParams fins;
    fins.root_chord_m = c.root_chord * unit;
    fins.tip_chord_m = c.tip_chord * unit;
    fins.span_m = c.span * unit;
    fins.sweep_m = c.sweep * unit;
    fins.position_m = c.root_le_station * unit;
    return Barrowman(body, NoseParams{NoseShape::kOgive, c.nose_length * unit}, fins);
  };
  const BarrowmanResult inches = run(1.0), metres = run(kInch);
  EXPECT_NEAR(metres.cn_alpha, inches.cn_alpha, 1e-12 * inches.cn_alpha);
  EXPECT_NEAR(metres.cp_m / kInch, inches.cp_m, 1e-12 * inches.cp_m);
}

TEST(Barrowman, DefaultAirframeMatchesHandCalculation) {
  // d = 0.0762, ogive nose L = 0.25: (CN)n = 2, Xn = 0.466 * 0.25 = 0.1165.
  // Fins N = 4, CR = 0.150, CT = 0.060, S = 0.060, XR = 0.090, XB = 1.30, R = 0.0381:
  //   LF = sqrt(0.06^2 + (0.09 + 0.03 - 0.075)^2) = 0.075;  2 LF / (CR + CT) = 0.7143
  //   (CN)f = 16 (0.06/0.0762)^2 / (1 + sqrt(1 + 0.7143^2)) = 9.920 / 2.2289 = 4.4506
  //   K = 1 + 0.0381 / (0.06 + 0.0381) = 1.3884;  (CN)f K = 6.1793
  //   Xf = 1.30 + 0.09 (0.15 + 0.12) / (3 * 0.21) + (0.21 - 0.009 / 0.21) / 6
  //      = 1.30 + 0.038571 + 0.027857 = 1.366429
  //   CN = 8.1793;  X = (2 * 0.1165 + 6.1793 * 1.366429) / 8.1793 = 1.06082
  const BarrowmanResult r = Barrowman(BodyParams{}, NoseParams{}, FinParams{});
  EXPECT_NEAR(r.cn_alpha, 8.1793, kRel * 8.1793);
  EXPECT_NEAR(r.cp_m, 1.06082, kRel * 1.06082);
  EXPECT_NEAR(r.fins.cp_m, 1.366429, kRel * 1.366429);
}

TEST(Barrowman, ConicalNoseAloneHasCpAtTwoThirds) {
  FinParams none;
  none.count = 0;
  NoseParams cone{NoseShape::kConical, 0.3};
  const BarrowmanResult r = Barrowman(BodyParams{}, cone, none);
  EXPECT_DOUBLE_EQ(r.cn_alpha, 2.0);
  EXPECT_NEAR(r.cp_m, 0.2, 1e-12);
}

// One or two fins fly their lift averaged over roll: a pair's is 2 sin^2(phi) fins' in a plane at
// phi to it, 1 on average, so N fins give N/2 of a pair's lift as three or four do (no
// interference factor below five): the fins' lift is N/3 of three fins', at the same CP.
TEST(Barrowman, OneOrTwoFinsGiveTheirLiftAveragedOverRoll) {
  FinParams three;
  three.count = 3;
  const BarrowmanResult r3 = Barrowman(BodyParams{}, NoseParams{}, three);
  const double nose = r3.nose.cn_alpha;
  for (int n : {1, 2}) {
    FinParams f = three;
    f.count = n;
    const BarrowmanResult r = Barrowman(BodyParams{}, NoseParams{}, f);
    EXPECT_NEAR(r.cn_alpha - nose, (r3.cn_alpha - nose) * n / 3.0, 1e-12) << n;
    EXPECT_NEAR(r.components.back().cp_m, r3.components.back().cp_m, 1e-12) << n;
  }
  FinParams negative = three;
  negative.count = -1;
  EXPECT_THROW(Barrowman(BodyParams{}, NoseParams{}, negative), std::runtime_error);
}

// Components beyond the classical configuration, each against Barrowman's closed form as
// published (TIR-33 eqs. for the conical transition; the fin equation with the planform figures of
// the shape) or an exact slender-body result. OpenRocket's own CPs for its example designs are
// matched in tests/tuner/test_ork_import.cpp.

TEST(Barrowman, BoatTailMatchesBarrowmansTransitionEquation) {
  // d = 0.1 nose base, transition at X_p = 1.0 of length L_T = 0.1 to d_R = 0.08:
  //   (C_N)_T = 2 ((d_R/d)^2 - (d_F/d)^2) = 2 (0.64 - 1) = -0.72
  //   X_T = X_p + L_T/3 (1 + (1 - d_F/d_R) / (1 - (d_F/d_R)^2))
  //       = 1.0 + 0.1/3 (1 + (-0.25) / (-0.5625)) = 1.048148
  BodyParams body{0.1, 1.1};
  const std::vector<TransitionParams> tail = {{1.0, 0.1, 0.08}};
  FinParams none;
  none.count = 0;
  const BarrowmanResult r = Barrowman(body, NoseParams{NoseShape::kConical, 0.3}, tail, {none});
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_NEAR(r.components[1].cn_alpha, -0.72, 1e-12);
  EXPECT_NEAR(r.components[1].cp_m, 1.048148148, 1e-9);
  // Total: nose 2 at 0.2, tail -0.72 at 1.048: the boat tail moves the CP forward.
  EXPECT_NEAR(r.cn_alpha, 1.28, 1e-12);
  EXPECT_NEAR(r.cp_m, (2.0 * 0.2 - 0.72 * 1.048148148) / 1.28, 1e-9);
}

TEST(Barrowman, NarrowingBodyAndItsFinsUseTheLocalRadius) {
  // A team rocket that narrows from 203 to 155 mm: the transition's lift is negative, and the
  // fins on the narrow section see the body-fin interference of its 77.5 mm radius.
  BodyParams body{0.203, 3.0};
  const std::vector<TransitionParams> step = {{1.2, 0.3, 0.155}};
  FinParams fins;
  fins.count = 4;
  fins.root_chord_m = 0.3;
  fins.tip_chord_m = 0.1;
  fins.span_m = 0.15;
  fins.sweep_m = 0.2;
  fins.position_m = 2.7;
  const BarrowmanResult r = Barrowman(body, NoseParams{NoseShape::kOgive, 0.8}, step, {fins});
  const double ratio = 0.155 / 0.203;
  EXPECT_NEAR(r.components[1].cn_alpha, 2.0 * (ratio * ratio - 1.0), 1e-12);
  const double d = 0.203, s = 0.15, R = 0.0775;
  const double lm = std::hypot(s, 0.2 + 0.05 - 0.15);
  const double expected = (1.0 + R / (s + R)) * 16.0 * (s / d) * (s / d) /
                          (1.0 + std::sqrt(1.0 + std::pow(2.0 * lm / 0.4, 2)));
  EXPECT_NEAR(r.fins.cn_alpha, expected, 1e-9 * expected);
}

TEST(Barrowman, SeveralFinSetsAddUp) {
  // Canards and main fins: each set is Barrowman's one-set result, the total their sum.
  FinParams canard;
  canard.count = 4;
  canard.root_chord_m = 0.05;
  canard.tip_chord_m = 0.03;
  canard.span_m = 0.03;
  canard.sweep_m = 0.02;
  canard.position_m = 0.4;
  const FinParams main;  // the default set
  const BarrowmanResult one = Barrowman(BodyParams{}, NoseParams{}, main);
  const BarrowmanResult can = Barrowman(BodyParams{}, NoseParams{}, canard);
  const BarrowmanResult both = Barrowman(BodyParams{}, NoseParams{}, {}, {canard, main});
  EXPECT_NEAR(both.cn_alpha, one.cn_alpha + can.fins.cn_alpha, 1e-12);
  EXPECT_NEAR(both.fins.cn_alpha * both.fins.cp_m,
              one.fins.cn_alpha * one.fins.cp_m + can.fins.cn_alpha * can.fins.cp_m, 1e-12);
  EXPECT_LT(both.cp_m, one.cp_m);  // canards move the CP forward
}

TEST(Barrowman, SixFinsCarryOpenRocketsInterferenceFactor) {
  FinParams four, six;
  six.count = 6;
  const double f4 = Barrowman(BodyParams{}, NoseParams{}, four).fins.cn_alpha;
  const double f6 = Barrowman(BodyParams{}, NoseParams{}, six).fins.cn_alpha;
  EXPECT_NEAR(f6 / f4, 1.5 * 0.913, 1e-12);
}

TEST(Barrowman, FreeformOutlineOfATrapezoidEqualsTheTrapezoid) {
  // The default trapezoid as a freeform polygon: strips (200) against the closed form.
  FinParams trap;
  FinParams poly = trap;
  poly.shape = FinShape::kFreeform;
  poly.points = {{0, 0}, {0.09, 0.06}, {0.15, 0.06}, {0.15, 0}};
  const FinPlanform a = Planform(trap), b = Planform(poly);
  EXPECT_NEAR(b.area_m2, a.area_m2, 1e-3 * a.area_m2);
  EXPECT_NEAR(b.mac_m, a.mac_m, 2e-3 * a.mac_m);
  EXPECT_NEAR(b.mac_le_m, a.mac_le_m, 2e-3 * a.mac_m);
  EXPECT_NEAR(b.cos_mid_sweep, a.cos_mid_sweep, 1e-3);
  const double ca = Barrowman(BodyParams{}, NoseParams{}, trap).fins.cn_alpha;
  const double cb = Barrowman(BodyParams{}, NoseParams{}, poly).fins.cn_alpha;
  EXPECT_NEAR(cb, ca, 2e-3 * ca);
}

TEST(Barrowman, EllipticalFinsFollowTheirClosedForm) {
  // Half-ellipse of root a and span s: S = pi a s / 4, MAC = 8 a / (3 pi), mid-chord unswept,
  // CP = root LE + a/2 - MAC/2 + MAC/4.
  FinParams e;
  e.shape = FinShape::kElliptical;
  e.root_chord_m = 0.12;
  e.span_m = 0.07;
  e.position_m = 1.3;
  const double s = 0.07, area = kPi * 0.12 * 0.07 / 4.0, mac = 8.0 * 0.12 / (3.0 * kPi);
  const double d = 0.0762, R = 0.0381, a_ref = kPi * R * R;
  const double k = s * s / area;
  const double cna =
      2.0 * 2.0 * kPi * s * s / (a_ref * (1.0 + std::sqrt(1.0 + k * k))) * (1.0 + R / (s + R));
  const BarrowmanResult r = Barrowman(BodyParams{d, 1.45}, NoseParams{}, e);
  EXPECT_NEAR(r.fins.cn_alpha, cna, 1e-9 * cna);
  EXPECT_NEAR(r.fins.cp_m, 1.3 + 0.06 - mac / 4.0, 1e-12);
}

TEST(Barrowman, NoseCpFromItsVolumeForEachShape) {
  // CP = L - V / A_base: 1/2 L for the paraboloid and von Karman (V = A L / 2), 1/3 L for the
  // ellipsoid (V = 2/3 A L), L (1 - 1/(2n + 1)) for the power series r ~ t^n.
  FinParams none;
  none.count = 0;
  const double L = 0.4;
  auto cp = [&](NoseShape shape, double p) {
    NoseParams n{shape, L, p};
    return Barrowman(BodyParams{}, n, none).cp_m;
  };
  EXPECT_NEAR(cp(NoseShape::kParabolic, 0.0), 0.5 * L, 1e-4 * L);
  EXPECT_NEAR(cp(NoseShape::kVonKarman, 0.0), 0.5 * L, 1e-4 * L);
  EXPECT_NEAR(cp(NoseShape::kEllipsoid, 0.0), L / 3.0, 1e-4 * L);
  EXPECT_NEAR(cp(NoseShape::kPower, 0.75), L * (1.0 - 1.0 / 2.5), 1e-4 * L);
  // Tangent ogive: Barrowman's 0.466 L is its slender limit; at fineness 5 within 1 %.
  EXPECT_NEAR(cp(NoseShape::kOgive, 0.0), 0.466 * L, 0.01 * L);
}

}  // namespace
}  // namespace tvc
