// Subsonic normal-force slope and centre of pressure by Barrowman's method, per component.
//
// J. S. Barrowman and J. A. Barrowman, "The Theoretical Prediction of the Center of Pressure",
// NARAM-8 R&D report, 1966 (also NAR TIR-33), in the form OpenRocket uses (S. Niskanen,
// "Development of an Open Source model rocket simulation software", 2009, sections 3.2-3.3).
// Normal-force slopes are per radian on the reference area pi d^2 / 4 (d = body.diameter_m);
// stations are measured from the nose tip.
//   Body of revolution, each segment from radius r0 to r1 over length L with volume V
//   (airframe_geometry.hpp): C_N_alpha = 2 (r1^2 - r0^2) / (d/2)^2,
//   CP = x0 + (L A1 - V) / (A1 - A0)  (slender-body theory). For the nose (r0 = 0) this is
//   CP = L - V / A_base: 2/3 L for a cone, 1/2 L for the paraboloid and von Karman, 0.466 L for
//   the tangent ogive. For a conical transition it is Barrowman's
//   x0 + L/3 (1 + (1 - r0/r1) / (1 - (r0/r1)^2)). Cylinders carry no normal force at small angle.
//   A fin set of N fins, one fin's area S, span s, mid-chord sweep cosine cos G, body radius R at
//   the fin root (airframe_geometry.hpp's FinPlanform):
//     C_N_alpha = (N/2) * 2 pi s^2 / (A_ref (1 + sqrt(1 + (s^2 / (S cos G))^2))) * K * I_N,
//     K = 1 + R / (s + R) (fin-body interference), I_N = 1 for N <= 4 and 0.948, 0.913, 0.854,
//     0.81 for 5 to 8 fins (fin-fin interference, Niskanen table 3.4);
//     CP = root LE + MAC leading edge + MAC / 4.
//   For a trapezoid (root a, tip b, sweep x_t, mid-chord length l_m) this is Barrowman's
//     C_N_alpha = K 4 N (s/d)^2 / (1 + sqrt(1 + (2 l_m / (a + b))^2)),
//     X_f = X_B + x_t (a + 2b) / (3 (a + b)) + ((a + b) - a b / (a + b)) / 6.
//   CP = sum(C_N_alpha_i X_i) / sum(C_N_alpha_i).
#pragma once

#include <string>
#include <vector>

#include "tvc/core/params.hpp"

namespace tvc {

struct AeroComponent {
  double cn_alpha = 0.0;  // per rad
  double cp_m = 0.0;      // station
  std::string name;       // "nose", "transition 1", "fins 1", ...
};

struct BarrowmanResult {
  AeroComponent nose;
  AeroComponent fins;  // all fin sets together (zero when there are none)
  // Every lifting component (nose, transitions, fin sets), for the damping sums.
  std::vector<AeroComponent> components;
  double cn_alpha = 0.0;
  double cp_m = 0.0;
};

// Throws std::runtime_error on impossible geometry (non-positive lengths, 1 or 2 fins,
// overlapping transitions).
BarrowmanResult Barrowman(const BodyParams& body, const NoseParams& nose,
                          const std::vector<TransitionParams>& transitions,
                          const std::vector<FinParams>& fin_sets);

// One fin set on a plain body (the classical configuration).
BarrowmanResult Barrowman(const BodyParams& body, const NoseParams& nose, const FinParams& fins);

inline BarrowmanResult Barrowman(const Airframe& a) {
  return Barrowman(a.body, a.nose, a.transitions, a.fin_sets);
}

// Fin-fin interference factor I_N (above).
double FinInterference(int count);

}  // namespace tvc
