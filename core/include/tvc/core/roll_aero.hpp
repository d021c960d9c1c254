// Roll about the rocket's own axis: the forcing of canted (and misaligned) fins and the damping of
// every fin set, by the method OpenRocket documents (S. Niskanen, "Development of an Open Source
// model rocket simulation software", 2009, section 3.3.4; its FinSetCalc), one definition for the
// 6-DoF model (rocket_sim.cpp) and the tests' closed forms.
//
// One fin of a set: span s, planform area S, mid-chord sweep cosine cos G, chord c(y) at the
// height y above its root, body radius r at the root (airframe_geometry.hpp), beta = sqrt(1 - M^2)
// with M held at kRollMaxMach above it (OpenRocket blends to supersonic forms there; this model
// carries only the subsonic ones).
//   Its normal-force slope alone, times the reference area (Barrowman's one-fin term, as
//   barrowman.hpp's, at Mach M):  N1 = 2 pi s^2 / (1 + sqrt(1 + beta^2 (s^2 / (S cos G))^2)).
//   Forcing: a fin turned by delta (the set's cant plus the fin's own misalignment) meets the flow
//   at delta; its normal force N1 delta qbar (1 + tau), tau = r / (r + s) the body's
//   interference, acts at the span station of its mean aerodynamic chord, r + y_mac
//   (y_mac = int y c dy / S), so  M_f = qbar (r + y_mac) N1 (1 + tau) delta.  Above 20 deg angle
//   of attack the fins stall and M_f fades linearly to 0 at 30 deg (OpenRocket's rule).
//   Damping: a roll rate p turns the flow at radius R = r + y by p R / V; each chord strip lifts
//   as a thin airfoil, 2 pi / beta per radian, so
//     M_d = -qbar (2 pi / beta) int c(y) R min(|p| R / V, 15 deg) dy  sign(p),
//   which while the tips turn the flow less than 15 deg is linear in p:
//     M_d = -(pi rho V / beta) p int c(y) (r + y)^2 dy.
// Both sum over every fin of every set. At a constant speed the roll rate settles where forcing
// equals damping (linear branch):
//     p_ss = V beta sum(delta_i (r + y_mac) N1 (1 + tau)) / (2 pi sum int c (r + y)^2 dy),
// and approaches it as 1 - exp(-t / tau_roll), tau_roll = I_axial beta / (pi rho V sum int ...).
// With no cant and no misalignment M_f is exactly 0, and M_d is exactly 0 at p = 0.
#pragma once

#include <array>
#include <vector>

#include "tvc/core/params.hpp"

namespace tvc {

// The largest |cant| (and per-fin misalignment) an airframe may give, deg: OpenRocket's own limit,
// within which a fin's flow stays below the forcing's 20 deg stall.
inline constexpr double kMaxFinCantDeg = 15.0;
// Mach above which the roll laws hold their value (the subsonic forms end there).
inline constexpr double kRollMaxMach = 0.9;
// The damping's strips turn the flow by at most this much (OpenRocket's limit).
inline constexpr double kRollStallRad = 15.0 * 3.14159265358979323846 / 180.0;
// Spanwise strips of the stalled-tip damping.
inline constexpr int kRollStrips = 32;

// One fin set's roll figures, from its geometry (RollFinSetOf).
struct RollFinSet {
  int count = 0;
  double body_radius_m = 0.0;  // r at the fin root
  double span_m = 0.0;
  double span2_m2 = 0.0;        // s^2
  double sweep_ratio2 = 0.0;    // (s^2 / (S cos G))^2
  double arm_m = 0.0;           // r + y_mac
  double interference = 1.0;    // 1 + tau
  double cant_sum_rad = 0.0;    // sum over the set's fins of cant + misalignment
  double damping_sum_m4 = 0.0;  // count * int c(y) (r + y)^2 dy
  std::array<double, kRollStrips> strip_radius_m{};  // R at each strip's middle
  std::array<double, kRollStrips> strip_area_m2{};   // count * c dy of each strip
};

struct RollAero {
  std::vector<RollFinSet> sets;
  bool forcing = false;  // some fin turned (a nonzero cant_sum_rad)
};

// One set's figures; fin_misalignment_rad are each fin's own errors (fewer than the count: the rest
// 0), added to the set's cant. Throws std::runtime_error on an impossible planform.
RollFinSet RollFinSetOf(const FinParams& fins, double body_radius_m,
                        const std::vector<double>& fin_misalignment_rad = {});

// beta of the roll laws at Mach `mach`.
double RollBeta(double mach);

// N1 of one fin of the set at beta (above), m^2.
double RollFinSlope(const RollFinSet& set, double beta);

// Forcing moment about body z, N m, at dynamic pressure qbar, beta and angle of attack alpha_rad.
double RollForcingMoment(const RollAero& roll, double qbar, double beta, double alpha_rad);

// Damping moment about body z, N m, at air density rho, air speed V, beta and roll rate p (rad/s):
// against p, exactly 0 at p = 0.
double RollDampingMoment(const RollAero& roll, double rho, double speed, double beta, double p);

// The linear branch's damping per unit roll rate, N m s (positive; the moment is minus this
// times p).
double RollDampingPerRate(const RollAero& roll, double rho, double speed, double beta);

}  // namespace tvc
