// The geometry drag estimate term by term against hand calculations of the published equations
// (Niskanen 2009, section 3.4; drag_estimate.hpp). Its agreement with OpenRocket's own stored
// curves for two published designs is in tests/tuner/test_ork_import.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "tvc/core/drag_estimate.hpp"
#include "tvc/core/math.hpp"

namespace tvc {
namespace {

// A finless cone-cylinder: every wetted area in closed form.
Airframe ConeCylinder() {
  Airframe a;
  a.body = {0.1, 1.0};
  a.nose = {NoseShape::kConical, 0.3, 0.0};
  a.fin_sets = {FinParams{}};
  a.fin_sets[0].count = 0;
  a.aero.surface_roughness_m = 0.0;  // no roughness limit: the turbulent formula alone
  return a;
}

constexpr double kNu = 1.4607e-5;

TEST(DragEstimate, FrictionIsTheTurbulentFlatPlateOnTheWettedArea) {
  const Airframe a = ConeCylinder();
  const double m = 0.3, v = 100.0;
  const double re = v * 1.0 / kNu;
  const double cf = (1.0 - 0.1 * m * m) / std::pow(1.50 * std::log(re) - 5.6, 2);
  const double r = 0.05;
  const double wet = kPi * r * std::hypot(r, 0.3) + 2.0 * kPi * r * 0.7;
  const double fineness = (1.0 + 0.0001) / r;
  const double expected = cf * (1.0 + 1.0 / (2.0 * fineness)) * wet / (kPi * r * r);
  const DragBreakdown d = EstimateDrag(a, m, v, kNu);
  // The cone's surface is integrated in 400 chords: exact for a cone to rounding.
  EXPECT_NEAR(d.friction, expected, 1e-6 * expected);
}

TEST(DragEstimate, RoughnessLimitsTheFrictionCoefficient) {
  Airframe a = ConeCylinder();
  const double smooth = EstimateDrag(a, 0.5, 170.0, kNu).friction;
  a.aero.surface_roughness_m = 500e-6;  // OpenRocket's "rough"
  const double rough = EstimateDrag(a, 0.5, 170.0, kNu).friction;
  // Roughness-limited C_f = 0.032 (k/L)^0.2 (1 - 0.1 M^2) = 0.00704 here, above the turbulent
  // value at Re = 1.16e7 (0.00284).
  const double cf_rough = 0.032 * std::pow(500e-6, 0.2) * (1.0 - 0.1 * 0.25);
  EXPECT_NEAR(rough / smooth,
              cf_rough / ((1.0 - 0.1 * 0.25) / std::pow(1.5 * std::log(170.0 / kNu) - 5.6, 2)),
              1e-9);
}

TEST(DragEstimate, BaseDragOnTheAftAreaAndTheBoatTailsShare) {
  Airframe a = ConeCylinder();
  const double m = 0.4;
  const double base = 0.12 + 0.13 * m * m;
  EXPECT_NEAR(EstimateDrag(a, m, 136.0, kNu).base, base, 1e-12);
  // A long boat tail (fineness L / (2 dr) = 0.1 / 0.02 = 5 >= 3): no pressure drag of its own,
  // base drag on the smaller aft area.
  a.transitions = {{0.9, 0.1, 0.06}};
  const DragBreakdown d = EstimateDrag(a, m, 136.0, kNu);
  EXPECT_NEAR(d.base, base * 0.36, 1e-12);
  // A short one (fineness 0.08 / 0.04 = 2): half of the base drag of its frontal ring, (3 - f) / 2.
  Airframe b = ConeCylinder();
  b.transitions = {{0.92, 0.08, 0.06}};
  const DragBreakdown e = EstimateDrag(b, m, 136.0, kNu);
  const DragBreakdown none = EstimateDrag(ConeCylinder(), m, 136.0, kNu);
  EXPECT_NEAR(e.pressure - none.pressure, base * (1.0 - 0.36) * 0.5, 1e-12);
}

TEST(DragEstimate, ConePressureDragFollowsItsShoulderAngle) {
  // A cone's shoulder angle phi: C = 0.8 sin^2(phi) at M = 0, sin(phi) at M = 1 (on the nose's
  // frontal area, here the reference area).
  const Airframe a = ConeCylinder();
  const double sinphi = 0.05 / std::hypot(0.05, 0.3);
  const double p0 = EstimateDrag(a, 0.0, 0.0, kNu).pressure;
  EXPECT_NEAR(p0, 0.8 * sinphi * sinphi, 1e-9);
  EXPECT_NEAR(EstimateDrag(a, 1.0, 340.0, kNu).pressure, sinphi, 1e-9);
  EXPECT_GT(EstimateDrag(a, 1.2, 408.0, kNu).pressure, EstimateDrag(a, 0.8, 272.0, kNu).pressure);
}

TEST(DragEstimate, FinsLugsAndButtonsAddDrag) {
  const Airframe bare = ConeCylinder();
  Airframe a = bare;
  a.fin_sets = {FinParams{}};
  a.fin_sets[0].position_m = 0.85;
  const DragBreakdown bd = EstimateDrag(bare, 0.3, 102.0, kNu);
  const DragBreakdown fd = EstimateDrag(a, 0.3, 102.0, kNu);
  // Fin friction: C_f (1 + 2 t / MAC) 2 N S / A_ref.
  const double re = 102.0 / kNu;
  const double cf = (1.0 - 0.1 * 0.09) / std::pow(1.5 * std::log(re) - 5.6, 2);
  const FinParams& f = a.fin_sets[0];
  const double s_fin = 0.5 * (f.root_chord_m + f.tip_chord_m) * f.span_m;
  const double mac = 2.0 / 3.0 * (0.15 + 0.06 - 0.15 * 0.06 / 0.21);
  const double a_ref = kPi * 0.05 * 0.05;
  EXPECT_NEAR(fd.friction - bd.friction, cf * (1 + 2 * 0.003 / mac) * 2 * 4 * s_fin / a_ref, 1e-9);
  EXPECT_GT(fd.pressure, bd.pressure);  // rounded edges: leading edge and half a trailing base

  ProtuberanceParams lug;
  lug.kind = ProtuberanceParams::Kind::kLaunchLug;
  lug.count = 1;
  lug.position_m = 0.5;
  lug.length_m = 0.05;
  lug.outer_diameter_m = 0.008;
  lug.inner_diameter_m = 0.006;
  Airframe l = bare;
  l.protuberances = {lug};
  EXPECT_GT(EstimateDrag(l, 0.3, 102.0, kNu).pressure, bd.pressure);
  EXPECT_EQ(EstimateDrag(l, 0.0, 0.0, kNu).pressure, EstimateDrag(bare, 0.0, 0.0, kNu).pressure);

  ProtuberanceParams buttons;
  buttons.count = 2;
  buttons.position_m = 0.5;
  buttons.separation_m = 0.3;
  buttons.outer_diameter_m = 0.0097;
  buttons.inner_diameter_m = 0.008;
  buttons.height_m = 0.0097;
  buttons.inner_height_m = 0.0057;
  Airframe b = bare;
  b.protuberances = {buttons};
  const double added = EstimateDrag(b, 0.3, 102.0, kNu).pressure - bd.pressure;
  // Upper bound: the cylinder's C_d (1.25 at M 0.3) on both side areas at the full stagnation
  // pressure; the boundary layer slows the air over them, so the estimate lies below.
  const double area = 0.0097 * 0.0097 - (0.0097 - 0.008) * 0.0057;
  const double stagnation = 0.85 * (1 + 0.09 / 4 + 0.0081 / 40);
  EXPECT_GT(added, 0.0);
  EXPECT_LT(added, 2 * 1.25 * stagnation * area / a_ref);
}

// Finishes part by part: each stretch of the body is limited by its own roughness. A cylinder's
// two halves, one smooth and one rough, give the two flat-plate frictions on half the area each.
TEST(DragEstimate, EachStretchOfTheBodyHasItsOwnFinish) {
  Airframe a = ConeCylinder();
  a.aero.surface_roughness_m = 0.0;
  const double m = 0.3, v = 102.0;
  const double smooth = EstimateDrag(a, m, v, kNu).friction;
  Airframe rough = a;
  rough.aero.surface_roughness_m = 500e-6;
  const double all_rough = EstimateDrag(rough, m, v, kNu).friction;
  // The aft 0.35 m of the cylinder rough (half the cylinder's area).
  a.body_sections = {BodySectionParams{0.65, 1.0, 500e-6, std::nullopt}};
  const double r = 0.05;
  const double wet_cone = kPi * r * std::hypot(r, 0.3), wet_cyl = 2.0 * kPi * r * 0.7;
  const double wet = wet_cone + wet_cyl;
  const double mixed = EstimateDrag(a, m, v, kNu).friction;
  const double expected = smooth * (wet - 0.5 * wet_cyl) / wet + all_rough * 0.5 * wet_cyl / wet;
  EXPECT_NEAR(mixed, expected, 1e-6 * expected);
  // A stretch given the default finish changes nothing (but the order of the sums).
  a.body_sections = {BodySectionParams{0.1, 0.65, std::nullopt, std::nullopt}};
  EXPECT_NEAR(EstimateDrag(a, m, v, kNu).friction, smooth, 1e-12 * smooth);
}

// A stated C_d replaces the part's estimate (OpenRocket's component override): the fins' stated
// value stands for their friction and edge drag; the nose's for its friction and pressure drag,
// with the body's fineness then taken over the cylinder alone; the aft stretch's for the base.
TEST(DragEstimate, AStatedCoefficientReplacesThePartsEstimate) {
  const double m = 0.5, v = 170.0;
  Airframe bare = ConeCylinder();
  Airframe finned = bare;
  finned.fin_sets = {FinParams{}};
  finned.fin_sets[0].position_m = 0.85;
  finned.fin_sets[0].root_chord_m = 0.12;
  finned.fin_sets[0].sweep_m = 0.06;
  const DragBreakdown b = EstimateDrag(bare, m, v, kNu);
  finned.fin_sets[0].cd = 0.25;
  const DragBreakdown f = EstimateDrag(finned, m, v, kNu);
  EXPECT_DOUBLE_EQ(f.total(), b.total() + 0.25);
  EXPECT_EQ(f.stated, 0.25);

  // The nose stated at 0.1: the cylinder's friction over its own fineness, no nose pressure drag.
  Airframe nose = bare;
  nose.body_sections = {BodySectionParams{0.0, 0.3, std::nullopt, 0.1}};
  const DragBreakdown n = EstimateDrag(nose, m, v, kNu);
  const double r = 0.05;
  const double re = v * 1.0 / kNu;
  const double cf = (1.0 - 0.1 * m * m) / std::pow(1.50 * std::log(re) - 5.6, 2);
  const double fineness_cyl = (0.7 + 0.0001) / r;
  const double cyl = cf * (1.0 + 1.0 / (2.0 * fineness_cyl)) * 2.0 * kPi * r * 0.7 / (kPi * r * r);
  EXPECT_NEAR(n.friction, cyl, 1e-9 * cyl);
  EXPECT_EQ(n.pressure, 0.0);
  EXPECT_EQ(n.base, b.base);
  EXPECT_EQ(n.stated, 0.1);

  // The aft stretch stated: its friction and the base drag go, the stated value comes in.
  Airframe aft = bare;
  aft.body_sections = {BodySectionParams{0.8, 1.0, std::nullopt, 0.05}};
  const DragBreakdown t = EstimateDrag(aft, m, v, kNu);
  EXPECT_EQ(t.base, 0.0);
  EXPECT_LT(t.friction, b.friction);
  EXPECT_NEAR(t.total(), b.total() - b.base - (b.friction - t.friction) + 0.05, 1e-12);

  // Everything stated at zero and the rocket's own C_d added: that value at every Mach.
  Airframe whole = finned;
  whole.fin_sets[0].cd = 0.0;
  whole.body_sections = {BodySectionParams{0.0, 1.0, std::nullopt, 0.0}};
  whole.aero.cd_added = 0.62;
  for (double mach : {0.1, 0.5, 0.9, 1.3}) {
    EXPECT_DOUBLE_EQ(EstimateDrag(whole, mach, mach * 340.0, kNu).total(), 0.62);
  }
}

TEST(DragEstimate, DefaultAirframesCurve) {
  // The default airframe (its geometry, with no aero.cd): printed for docs/VALIDATION.md; the curve
  // is flat within a few percent below Mach 0.5 and rises through Mach 1.
  const auto curve = GeometryDragCurve(Airframe{});
  ASSERT_EQ(curve.size(), kGeometryCurveMach.size());
  for (const auto& [m, cd] : curve) std::printf("  M %.2f  C_d %.4f\n", m, cd);
  EXPECT_NEAR(curve[3][1] / curve[1][1], 1.0, 0.05);  // M 0.3 against M 0.1
  EXPECT_GT(curve[13][1], curve[8][1]);               // M 1.1 above M 0.8
}

}  // namespace
}  // namespace tvc
