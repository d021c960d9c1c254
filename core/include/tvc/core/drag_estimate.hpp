// Zero-lift drag coefficient from the airframe's geometry, by the method OpenRocket publishes
// (S. Niskanen, "Development of an Open Source model rocket simulation software", 2009,
// chapter 3.4; OpenRocket's BarrowmanCalculator and component calculators implement it). All
// coefficients are on the reference area pi (body.diameter_m / 2)^2 unless aero.reference_area_m2
// is given.
//
//   C_d = C_f_total + C_pressure + C_base, with
//   Skin friction (turbulent, roughness-limited): Re = V L / nu on the body length L;
//     C_f = 1.48e-2 (Re < 1e4), else 1 / (1.50 ln Re - 5.6)^2; times 1 - 0.1 M^2 (M < 0.9),
//     1 / (1 + 0.15 M^2)^0.58 (M > 1.1), blended in between; at least the roughness-limited
//     0.032 (k / L)^0.2 times 1 - 0.1 M^2 (M < 0.9) or 1 / (1 + 0.18 M^2) (M > 1.1).
//     C_f_total = C_f [(1 + 1 / (2 f_B)) A_wet_body + sum_fins (1 + 2 t / MAC) 2 N S] / A_ref,
//     f_B = L / r_max the body's fineness.
//   Nose pressure drag: C = f(M, shape, fineness) pi R^2 / A_ref, 0 below Mach 0.8-1 for the
//     tangent ogive and the Haack/power/parabolic families (the NACA TR-R-100 data OpenRocket
//     extrapolates from fineness 3 by (f + 1) ln-ratio), 0.8 sin^2(phi) + a M^b for cones and
//     shapes with a shoulder angle phi; supersonic values from the same tables and formulae.
//   Transitions: a boat tail (shrinking) of fineness f = L / (2 |dr|) costs the base drag of its
//     frontal area, times 1 (f <= 1), (3 - f) / 2 (1 < f < 3) or 0 (f >= 3); a growing one is
//     treated as a conical nose of its frontal area.
//   Base drag: (0.12 + 0.13 M^2 for M <= 1, 0.25 / M above) pi r_aft^2 / A_ref.
//   Fins (per fin): leading edge ((1 - M^2)^-0.417 - 1 below M 0.9 for rounded and airfoil
//     edges, the stagnation pressure coefficient 0.85 (1 + M^2/4 + M^4/40) for square ones) times
//     cos^2(LE sweep); trailing edge base drag (square: full, rounded: half, airfoil: none); both
//     on span * thickness.
//   Launch lug: internal pipe flow (Swamee-Jain friction factor, Darcy-Weisbach) on the bore plus
//     0.7 (stagnation + base) on the tube's frontal ring.
//   Rail buttons: cylinder in cross-flow (Gowen and Perkins, NACA TN-2960, fig. 7) on the button's
//     side area, at the mean speed through the boundary layer (0.37 x / Re_x^0.2) where it stands.
//   Finishes and stated coefficients, as OpenRocket applies them per component: each stretch of
//     the body (body_sections), each fin set and lug has its own roughness-limited C_f. A part
//     with a stated C_d (a stretch, a fin set, a lug or button) contributes that value instead of
//     its friction, pressure and base drag, and a stated stretch leaves the body's fineness (the
//     friction correction's f_B is taken over the estimated stretches). A transition's or nose's
//     pressure drag belongs to the stretch holding its mid-station, the base drag to the stretch
//     holding the aft end.
#pragma once

#include <array>
#include <vector>

#include "tvc/core/params.hpp"

namespace tvc {

struct DragBreakdown {
  double friction = 0.0;
  double pressure = 0.0;  // nose, transitions, fins, lugs and buttons
  double base = 0.0;
  double stated = 0.0;  // the parts' stated C_d (overrides) and aero.cd_added
  double total() const { return friction + pressure + base + stated; }
};

// The drag coefficient at Mach `mach`, air speed `speed_mps` and kinematic viscosity `nu_m2s`.
// Throws std::runtime_error on impossible geometry.
DragBreakdown EstimateDrag(const Airframe& a, double mach, double speed_mps, double nu_m2s);

// The curve C_d(M) in sea-level standard air (speed of sound 340.294 m/s, nu 1.4607e-5 m^2/s) at
// the Mach numbers of kGeometryCurveMach (16 points, the flight computer's table size). The curve
// starts at Mach 0.05 (lower speeds hold that value: the friction coefficient's Reynolds number
// falls to zero with the speed, where drag does not matter).
std::vector<std::array<double, 2>> GeometryDragCurve(const Airframe& a);

inline constexpr std::array<double, 16> kGeometryCurveMach = {
    0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.5};

}  // namespace tvc
