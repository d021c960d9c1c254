// Barrowman's method; see barrowman.hpp for the equations and the references.
#include "tvc/core/barrowman.hpp"

#include <cmath>
#include <stdexcept>

#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/math.hpp"

namespace tvc {

double FinInterference(int count) {
  switch (count) {
    case 5:
      return 0.948;
    case 6:
      return 0.913;
    case 7:
      return 0.854;
    case 8:
      return 0.81;
    default:
      return count > 8 ? 0.75 : 1.0;
  }
}

BarrowmanResult Barrowman(const BodyParams& body, const NoseParams& nose,
                          const std::vector<TransitionParams>& transitions,
                          const std::vector<FinParams>& fin_sets) {
  if (!(body.diameter_m > 0.0)) throw std::runtime_error("barrowman: body diameter must be > 0");
  if (!(nose.length_m > 0.0)) throw std::runtime_error("barrowman: nose length must be > 0");
  const BodyProfile profile(body, nose, transitions);
  const double r_ref = profile.reference_radius();
  const double a_ref = kPi * r_ref * r_ref;
  BarrowmanResult r;
  int transition_index = 0;
  for (const ProfileSegment& s : profile.segments()) {
    if (s.kind == ProfileSegment::Kind::kCylinder) continue;
    const std::string name = s.kind == ProfileSegment::Kind::kNose
                                 ? "nose"
                                 : "transition " + std::to_string(++transition_index);
    const double a0 = kPi * s.r0 * s.r0, a1 = kPi * s.r1 * s.r1;
    if (std::abs(a1 - a0) < 1e-15) continue;
    AeroComponent c;
    c.name = name;
    c.cn_alpha = 2.0 * (a1 - a0) / a_ref;
    c.cp_m = s.x0 + ((s.x1 - s.x0) * a1 - profile.Volume(s)) / (a1 - a0);
    if (s.kind == ProfileSegment::Kind::kNose) r.nose = c;
    r.components.push_back(c);
  }
  double fin_cna = 0.0, fin_moment = 0.0;
  for (std::size_t i = 0; i < fin_sets.size(); ++i) {
    const FinParams& f = fin_sets[i];
    if (f.count == 0) continue;
    // 1 or 2 fins: the same N/2 sum, which is their lift averaged over the roll angle (a pair's
    // lift in its own plane is twice that, across it none; the model is axisymmetric).
    if (f.count < 0) throw std::runtime_error("barrowman: fin count must not be negative");
    const FinPlanform p = Planform(f);
    const double s = p.span_m;
    // Body radius at the fin root: at its mid-root station.
    const double radius = profile.RadiusAt(f.position_m + 0.5 * p.length_m);
    const double n = static_cast<double>(f.count);
    const double k = s * s / (p.area_m2 * p.cos_mid_sweep);
    const double cna1 = 2.0 * kPi * s * s / (a_ref * (1.0 + std::sqrt(1.0 + k * k)));
    const double interference = 1.0 + radius / (s + radius);
    AeroComponent c;
    c.name = "fins " + std::to_string(i + 1);
    c.cn_alpha = 0.5 * n * cna1 * interference * FinInterference(f.count);
    c.cp_m = f.position_m + p.mac_le_m + 0.25 * p.mac_m;
    fin_cna += c.cn_alpha;
    fin_moment += c.cn_alpha * c.cp_m;
    r.components.push_back(c);
  }
  r.fins.name = "fins";
  if (fin_cna > 0.0) r.fins = {fin_cna, fin_moment / fin_cna, "fins"};
  double moment = 0.0;
  for (const AeroComponent& c : r.components) {
    r.cn_alpha += c.cn_alpha;
    moment += c.cn_alpha * c.cp_m;
  }
  r.cp_m = moment / r.cn_alpha;
  return r;
}

BarrowmanResult Barrowman(const BodyParams& body, const NoseParams& nose, const FinParams& fins) {
  return Barrowman(body, nose, {}, std::vector<FinParams>{fins});
}

}  // namespace tvc
