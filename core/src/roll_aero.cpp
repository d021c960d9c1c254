// Roll forcing and damping of the fin sets; see roll_aero.hpp for the method.
#include "tvc/core/roll_aero.hpp"

#include <algorithm>
#include <cmath>

#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/math.hpp"

namespace tvc {
namespace {

// Simpson intervals over the span: exact for a trapezoid's cubic c(y) (r + y)^2.
constexpr int kSimpson = 64;
// OpenRocket's stall of the forcing: full to 20 deg angle of attack, none from 30 deg.
constexpr double kForcingStallRad = 20.0 * kDegToRad;
constexpr double kForcingFadeRad = 10.0 * kDegToRad;

}  // namespace

RollFinSet RollFinSetOf(const FinParams& f, double body_radius_m,
                        const std::vector<double>& fin_misalignment_rad) {
  RollFinSet set;
  set.count = f.count;
  if (f.count <= 0) return set;
  const FinPlanform p = Planform(f);
  const double s = p.span_m, r = body_radius_m;
  set.body_radius_m = r;
  set.span_m = s;
  set.span2_m2 = s * s;
  const double k = s * s / (p.area_m2 * p.cos_mid_sweep);
  set.sweep_ratio2 = k * k;
  set.interference = 1.0 + r / (r + s);
  // The spanwise integrals of one fin: area, first moment (the MAC's span station) and the
  // damping's int c (r + y)^2 dy, by Simpson's rule.
  const double h = s / kSimpson;
  double area = 0.0, moment = 0.0, damping = 0.0;
  for (int i = 0; i <= kSimpson; ++i) {
    const double y = h * i;
    const double w = (i == 0 || i == kSimpson) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    const double c = FinChordAt(f, y);
    area += w * c;
    moment += w * c * y;
    damping += w * c * (r + y) * (r + y);
  }
  area *= h / 3.0;
  moment *= h / 3.0;
  damping *= h / 3.0;
  const double n = static_cast<double>(f.count);
  set.arm_m = r + moment / area;
  set.damping_sum_m4 = n * damping;
  const double dy = s / kRollStrips;
  for (int i = 0; i < kRollStrips; ++i) {
    const double y = (i + 0.5) * dy;
    set.strip_radius_m[i] = r + y;
    set.strip_area_m2[i] = n * FinChordAt(f, y) * dy;
  }
  // Every fin turned by the set's cant, plus its own misalignment from the airframe file and from
  // the flight's draw.
  double turned = n * f.cant_deg * kDegToRad;
  for (int i = 0; i < f.count; ++i) {
    if (static_cast<std::size_t>(i) < f.misalignment_deg.size())
      turned += f.misalignment_deg[i] * kDegToRad;
    if (static_cast<std::size_t>(i) < fin_misalignment_rad.size())
      turned += fin_misalignment_rad[i];
  }
  set.cant_sum_rad = turned;
  return set;
}

double RollBeta(double mach) {
  const double m = std::clamp(mach, 0.0, kRollMaxMach);
  return std::sqrt(1.0 - m * m);
}

double RollFinSlope(const RollFinSet& set, double beta) {
  return 2.0 * kPi * set.span2_m2 / (1.0 + std::sqrt(1.0 + beta * beta * set.sweep_ratio2));
}

double RollForcingMoment(const RollAero& roll, double qbar, double beta, double alpha_rad) {
  if (!roll.forcing) return 0.0;
  double m = 0.0;
  for (const RollFinSet& set : roll.sets) {
    if (set.cant_sum_rad == 0.0) continue;
    m += set.arm_m * RollFinSlope(set, beta) * set.interference * set.cant_sum_rad;
  }
  const double stall =
      std::clamp(1.0 - (std::abs(alpha_rad) - kForcingStallRad) / kForcingFadeRad, 0.0, 1.0);
  return qbar * m * stall;
}

double RollDampingPerRate(const RollAero& roll, double rho, double speed, double beta) {
  double sum = 0.0;
  for (const RollFinSet& set : roll.sets) sum += set.damping_sum_m4;
  return kPi * rho * speed / beta * sum;
}

double RollDampingMoment(const RollAero& roll, double rho, double speed, double beta, double p) {
  if (p == 0.0 || !(speed > 0.0)) return 0.0;
  const double rate = std::abs(p);
  double m = 0.0;
  for (const RollFinSet& set : roll.sets) {
    if (set.count <= 0) continue;
    if (rate * (set.body_radius_m + set.span_m) <= kRollStallRad * speed) {
      m +=
          kPi * rho * speed / beta * set.damping_sum_m4 * rate;  // linear: every strip below 15 deg
      continue;
    }
    // The tips turn the flow past 15 deg: each strip's angle held there (near apogee, or a slow
    // rocket spinning fast).
    double sum = 0.0;
    for (int i = 0; i < kRollStrips; ++i) {
      const double radius = set.strip_radius_m[i];
      sum += set.strip_area_m2[i] * radius * std::min(rate * radius / speed, kRollStallRad);
    }
    m += 0.5 * rho * speed * speed * (2.0 * kPi / beta) * sum;
  }
  return p > 0.0 ? -m : m;
}

}  // namespace tvc
