// Drag coefficient from geometry; see drag_estimate.hpp for the method and its sources.
#include "tvc/core/drag_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/math.hpp"

namespace tvc {
namespace {

double Sq(double x) { return x * x; }

// Piecewise-linear table, held at its end values beyond them.
class Table {
 public:
  Table() = default;
  Table(std::initializer_list<double> x, std::initializer_list<double> y) {
    auto yi = y.begin();
    for (double xv : x) Add(xv, *yi++);
  }
  void Add(double x, double y) {
    auto it =
        std::lower_bound(pts_.begin(), pts_.end(), x,
                         [](const std::pair<double, double>& p, double v) { return p.first < v; });
    if (it != pts_.end() && it->first == x) {
      it->second = y;
    } else {
      pts_.insert(it, {x, y});
    }
  }
  double At(double x) const {
    if (pts_.empty()) return 0.0;
    if (x <= pts_.front().first) return pts_.front().second;
    if (x >= pts_.back().first) return pts_.back().second;
    auto hi =
        std::lower_bound(pts_.begin(), pts_.end(), x,
                         [](const std::pair<double, double>& p, double v) { return p.first < v; });
    auto lo = hi - 1;
    return lo->second + (hi->second - lo->second) * (x - lo->first) / (hi->first - lo->first);
  }
  std::vector<double> Xs() const {
    std::vector<double> xs;
    for (const auto& p : pts_) xs.push_back(p.first);
    return xs;
  }
  bool empty() const { return pts_.empty(); }

 private:
  std::vector<std::pair<double, double>> pts_;
};

// Stagnation-pressure drag coefficient of a blunt forward face (Niskanen eq. 3.81, 0.85 q_stag/q).
double StagnationCd(double m) {
  const double q = m <= 1.0 ? 1.0 + m * m / 4.0 + Sq(m * m) / 40.0
                            : 1.84 - 0.76 / Sq(m) + 0.166 / Sq(m * m) + 0.035 / Sq(m * m * m);
  return 0.85 * q;
}

double BaseCd(double m) { return m <= 1.0 ? 0.12 + 0.13 * m * m : 0.25 / m; }

// Fineness-3 pressure drag of nose families against Mach (NASA TR-R-100, p. 16, as OpenRocket
// tabulates it).
const Table& Ellipsoid() {
  static const Table t{{1.2, 1.25, 1.3, 1.4, 1.6, 2.0, 2.4},
                       {0.110, 0.128, 0.140, 0.148, 0.152, 0.159, 0.162}};
  return t;
}
const Table& Power14() {
  static const Table t{{1.2, 1.3, 1.4, 1.6, 1.8, 2.2, 2.6, 3.0, 3.6},
                       {0.140, 0.156, 0.169, 0.192, 0.206, 0.227, 0.241, 0.249, 0.252}};
  return t;
}
const Table& Power12() {
  static const Table t{{0.925, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3, 1.7, 2.0},
                       {0, 0.014, 0.050, 0.060, 0.059, 0.081, 0.084, 0.085, 0.078}};
  return t;
}
const Table& Power34() {
  static const Table t{{0.8, 0.9, 1.0, 1.06, 1.2, 1.4, 1.6, 2.0, 2.8, 3.4},
                       {0, 0.015, 0.078, 0.121, 0.110, 0.098, 0.090, 0.084, 0.078, 0.074}};
  return t;
}
const Table& VonKarman() {
  static const Table t{{0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 2.0, 3.0},
                       {0, 0.010, 0.027, 0.055, 0.070, 0.081, 0.095, 0.097, 0.091, 0.083}};
  return t;
}
const Table& LvHaack() {
  static const Table t{{0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 2.0},
                       {0, 0.010, 0.024, 0.066, 0.084, 0.100, 0.114, 0.117, 0.113}};
  return t;
}
const Table& Parabolic1() {
  static const Table t{{0.95, 0.975, 1.0, 1.05, 1.1, 1.2, 1.4, 1.7},
                       {0, 0.016, 0.041, 0.092, 0.109, 0.119, 0.113, 0.108}};
  return t;
}
const Table& Parabolic12() {
  static const Table t{{0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.3, 1.5, 1.8},
                       {0, 0.016, 0.042, 0.100, 0.126, 0.125, 0.100, 0.090, 0.088}};
  return t;
}
const Table& Parabolic34() {
  static const Table t{{0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.7},
                       {0, 0.023, 0.073, 0.098, 0.107, 0.106, 0.089, 0.082}};
  return t;
}
const Table& Blunt() {
  static const Table t = [] {
    Table b;
    for (int i = 0; i < 60; ++i) b.Add(0.05 * i, StagnationCd(0.05 * i));
    return b;
  }();
  return t;
}

// Cones and ogives of shoulder angle phi (Niskanen 3.4.3): transonic cubic from M 1 to 1.3,
// then 2.1 sin^2 phi + 0.5 sin phi / sqrt(M^2 - 1); the ogive parameter p scales it by
// 0.72 (p - 1/2)^2 + 0.82.
Table OgiveTable(double p, double sinphi) {
  constexpr double kGamma = 1.4;
  const double v0 = sinphi, v1 = 2.1 * sinphi * sinphi + 0.6019 * sinphi;
  const double d0 = 4.0 / (kGamma + 1.0) * (1.0 - 0.5 * v0), d1 = -1.1341 * sinphi;
  const double mul = 0.72 * Sq(p - 0.5) + 0.82;
  Table t;
  const double h = 0.3;
  for (int i = 0; i <= 15; ++i) {
    const double m = 1.0 + 0.02 * i;
    const double s = (m - 1.0) / h;  // cubic Hermite on [1, 1.3]
    const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
    const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
    t.Add(m, mul * (h00 * v0 + h10 * h * d0 + h01 * v1 + h11 * h * d1));
  }
  for (int i = 0; i < 134; ++i) {
    const double m = 1.32 + 0.02 * i;
    t.Add(m, mul * (2.1 * sinphi * sinphi + 0.5 * sinphi / std::sqrt(m * m - 1.0)));
  }
  return t;
}

Table Blend(const Table& a, const Table& b, double p) {
  Table out;
  for (double m : a.Xs()) out.Add(m, p * b.At(m) + (1 - p) * a.At(m));
  for (double m : b.Xs()) out.Add(m, p * b.At(m) + (1 - p) * a.At(m));
  return out;
}

// Pressure drag coefficient (on the component's frontal area) of a nose or growing transition.
double NosePressureCd(NoseShape shape, double param, double fineness, double sinphi, double mach) {
  Table direct;
  const Table* t1 = nullptr;
  Table blended;
  const double cone_sinphi = 1.0 / std::sqrt(1.0 + 4.0 * fineness * fineness);
  switch (shape) {
    case NoseShape::kConical:
      direct = OgiveTable(0.0, sinphi);
      break;
    case NoseShape::kOgive:
      direct = OgiveTable(1.0, sinphi);
      break;
    case NoseShape::kEllipsoid:
      t1 = &Ellipsoid();
      break;
    case NoseShape::kParabolic:
    case NoseShape::kPower: {
      const double n = shape == NoseShape::kParabolic ? 0.5 : param;
      if (n <= 0.25) {
        blended = Blend(Blunt(), Power14(), n * 4);
      } else if (n <= 0.5) {
        blended = Blend(Power14(), Power12(), (n - 0.25) * 4);
      } else if (n <= 0.75) {
        blended = Blend(Power12(), Power34(), (n - 0.5) * 4);
      } else {
        blended = Blend(Power34(), OgiveTable(0.0, cone_sinphi), std::min(1.0, (n - 0.75) * 4));
      }
      t1 = &blended;
      break;
    }
    case NoseShape::kParabolicSeries:
      if (param <= 0.5) {
        blended = Blend(OgiveTable(0.0, cone_sinphi), Parabolic12(), param * 2);
      } else if (param <= 0.75) {
        blended = Blend(Parabolic12(), Parabolic34(), (param - 0.5) * 4);
      } else {
        blended = Blend(Parabolic34(), Parabolic1(), std::min(1.0, (param - 0.75) * 4));
      }
      t1 = &blended;
      break;
    case NoseShape::kVonKarman:
    case NoseShape::kHaack: {
      const double c = shape == NoseShape::kVonKarman ? 0.0 : param;
      blended = Blend(VonKarman(), LvHaack(), std::clamp(c * 3, 0.0, 1.0));
      t1 = &blended;
      break;
    }
  }
  Table table = direct;
  if (t1 != nullptr) {
    // Fineness-3 data carried to this fineness (OpenRocket's extrapolation).
    const double e = std::log(fineness + 1.0) / std::log(4.0);
    for (double m : t1->Xs()) {
      const double stag = Blunt().At(m);
      table.Add(m, stag * std::pow(t1->At(m) / stag, e));
    }
  }
  // Subsonic region below the table: C = a M^b + 0.8 sin^2 phi, matched in value and slope.
  const double min = table.Xs().front();
  const double min_value = table.At(min);
  if (mach < min && min_value >= 0.001) {
    const double cd0 = 0.8 * sinphi * sinphi;
    const double min_deriv = (table.At(min + 0.01) - min_value) / 0.01;
    if (cd0 < min_value - 0.01 && min_deriv > 0.01) {
      const double b = min * min_deriv / (min_value - cd0);
      const double a = (min_value - cd0) / std::pow(min, b);
      // OpenRocket tabulates this every 0.05 in Mach and interpolates; so do we.
      Table sub;
      for (double m = 0.0; m < min; m += 0.05) sub.Add(m, a * std::pow(m, b) + cd0);
      sub.Add(min, min_value);
      return sub.At(mach);
    }
  }
  return table.At(mach);
}

double FrictionCoefficient(double mach, double re) {
  double cf = re < 1e4 ? 1.48e-2 : 1.0 / Sq(1.50 * std::log(re) - 5.6);
  const double c1 = 1.0 - 0.1 * mach * mach;
  const double c2 = 1.0 / std::pow(1.0 + 0.15 * mach * mach, 0.58);
  if (mach < 0.9) {
    cf *= c1;
  } else if (mach < 1.1) {
    cf *= c2 * (mach - 0.9) / 0.2 + c1 * (1.1 - mach) / 0.2;
  } else {
    cf *= c2;
  }
  return cf;
}

double RoughnessCorrection(double mach) {
  if (mach < 0.9) return 1.0 - 0.1 * mach * mach;
  if (mach > 1.1) return 1.0 / (1.0 + 0.18 * mach * mach);
  const double c1 = 1.0 - 0.1 * 0.81, c2 = 1.0 / (1.0 + 0.18 * 1.21);
  return c2 * (mach - 0.9) / 0.2 + c1 * (1.1 - mach) / 0.2;
}

double RailButtonCd(double mach) {
  static const Table t{{0.0, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 1.0, 1.6, 2.0, 2.8, 100.0},
                       {1.2, 1.22, 1.25, 1.3, 1.4, 1.5, 1.6, 2.1, 1.5, 1.45, 1.33, 1.33}};
  return t.At(mach);
}

// sin of the angle the profile meets its aft end with (0 for the tangent ogive).
double ShoulderSin(const BodyProfile& profile, const ProfileSegment& s) {
  if (s.kind == ProfileSegment::Kind::kNose && profile.nose().shape == NoseShape::kOgive) {
    return 0.0;
  }
  const double len = s.x1 - s.x0;
  const double r = profile.RadiusAt(s.x0 + 0.99 * len);
  return (s.r1 - r) / std::hypot(s.r1 - r, 0.01 * len);
}

// The stretch of `sections` that holds station x, or nullptr.
const BodySectionParams* SectionAt(const std::vector<BodySectionParams>& sections, double x) {
  for (const BodySectionParams& b : sections) {
    if (x >= b.from_m && x < b.to_m) return &b;
  }
  return nullptr;
}

bool Stated(const BodySectionParams* b) { return b != nullptr && b->cd.has_value(); }

// The part of segment s between stations p0 and p1 (radii interpolated; the nose keeps its
// profile, which BodyProfile::WettedArea follows).
ProfileSegment Piece(const ProfileSegment& s, double p0, double p1) {
  if (p0 == s.x0 && p1 == s.x1) return s;
  ProfileSegment q = s;
  const double len = s.x1 - s.x0;
  const auto r = [&](double x) {
    return len > 0.0 ? s.r0 + (s.r1 - s.r0) * (x - s.x0) / len : s.r1;
  };
  q.x0 = p0;
  q.x1 = p1;
  if (s.kind != ProfileSegment::Kind::kNose) {
    q.r0 = r(p0);
    q.r1 = r(p1);
  }
  return q;
}

}  // namespace

DragBreakdown EstimateDrag(const Airframe& a, double mach, double speed, double nu) {
  const BodyProfile profile(a.body, a.nose, a.transitions);
  const double a_ref = a.aero.reference_area_m2.value_or(kPi * Sq(profile.reference_radius()));
  const double length = profile.length();
  const double stagnation = StagnationCd(mach);
  const double base = BaseCd(mach);
  const std::vector<BodySectionParams>& sections = a.body_sections;
  DragBreakdown d;

  // Skin friction: C_f is the larger of the turbulent value and the roughness-limited one of each
  // part's finish.
  const double re = speed * length / nu;
  const double cf_smooth = FrictionCoefficient(mach, re);
  const double roughness_correction = RoughnessCorrection(mach);
  const auto cf_of = [&](double k) {
    return std::max(cf_smooth, 0.032 * std::pow(k / length, 0.2) * roughness_correction);
  };
  // The body's wetted area by finish (stretches with a stated C_d left out), and the extent and
  // widest radius of the estimated stretches for the fineness correction.
  std::vector<std::array<double, 2>> wet_by_finish;  // {roughness, area}
  double min_x = length, max_x = 0.0, max_r = 0.0;
  for (const ProfileSegment& s : profile.segments()) {
    std::vector<double> cuts = {s.x0};
    for (const BodySectionParams& b : sections) {
      for (double x : {b.from_m, b.to_m}) {
        if (x > s.x0 && x < s.x1) cuts.push_back(x);
      }
    }
    cuts.push_back(s.x1);
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const BodySectionParams* b = SectionAt(sections, 0.5 * (cuts[i] + cuts[i + 1]));
      if (Stated(b)) continue;
      const ProfileSegment q = Piece(s, cuts[i], cuts[i + 1]);
      const double k = b != nullptr && b->surface_roughness_m ? *b->surface_roughness_m
                                                              : a.aero.surface_roughness_m;
      auto it = std::find_if(wet_by_finish.begin(), wet_by_finish.end(),
                             [&](const std::array<double, 2>& w) { return w[0] == k; });
      if (it == wet_by_finish.end()) it = wet_by_finish.insert(wet_by_finish.end(), {k, 0.0});
      (*it)[1] += profile.WettedArea(q);
      min_x = std::min(min_x, q.x0);
      max_x = std::max(max_x, q.x1);
      max_r = std::max({max_r, q.r0, q.r1});
    }
  }
  if (!wet_by_finish.empty()) {
    const double fineness_body = (max_x - min_x + 0.0001) / max_r;
    for (const auto& [k, wet] : wet_by_finish) {
      d.friction += cf_of(k) * (1.0 + 1.0 / (2.0 * fineness_body)) * wet / a_ref;
    }
  }

  // Body pressure drag: nose and transitions.
  for (const ProfileSegment& s : profile.segments()) {
    if (s.kind == ProfileSegment::Kind::kCylinder || std::abs(s.r1 - s.r0) < 1e-12) continue;
    if (Stated(SectionAt(sections, 0.5 * (s.x0 + s.x1)))) continue;
    const double len = s.x1 - s.x0;
    const double frontal = kPi * std::abs(s.r0 * s.r0 - s.r1 * s.r1);
    if (len < 0.001) {
      d.pressure += (s.r0 < s.r1 ? stagnation : base) * frontal / a_ref;
      continue;
    }
    const double fineness = len / (2.0 * std::abs(s.r1 - s.r0));
    if (s.r1 < s.r0) {  // boat tail
      if (fineness >= 3.0) continue;
      const double cd = base * frontal / a_ref;
      d.pressure += fineness <= 1.0 ? cd : cd * (3.0 - fineness) / 2.0;
      continue;
    }
    const bool nose = s.kind == ProfileSegment::Kind::kNose;
    const NoseShape shape = nose ? a.nose.shape : NoseShape::kConical;
    const double param = nose ? a.nose.shape_parameter : 0.0;
    d.pressure +=
        NosePressureCd(shape, param, fineness, ShoulderSin(profile, s), mach) * frontal / a_ref;
  }

  // Base drag of the aft end.
  if (!Stated(SectionAt(sections, length - 1e-9))) {
    d.base = base * kPi * Sq(profile.aft_radius()) / a_ref;
  }

  // Stated coefficients.
  for (const BodySectionParams& b : sections) d.stated += b.cd.value_or(0.0);
  for (const FinParams& f : a.fin_sets) {
    if (f.count > 0) d.stated += f.cd.value_or(0.0);
  }
  for (const ProtuberanceParams& q : a.protuberances) d.stated += q.count * q.cd.value_or(0.0);
  d.stated += a.aero.cd_added;

  // Fins: friction, leading-edge pressure and trailing-edge base drag.
  for (const FinParams& f : a.fin_sets) {
    if (f.count == 0 || f.cd) continue;
    const double cf = cf_of(f.surface_roughness_m.value_or(a.aero.surface_roughness_m));
    const FinPlanform p = Planform(f);
    const double n = static_cast<double>(f.count);
    d.friction += n * cf * (1.0 + 2.0 * f.thickness_m / p.mac_m) * 2.0 * p.area_m2 / a_ref;
    double le = 0.0, te = 0.0;
    if (f.cross_section == FinCrossSection::kSquare) {
      le = stagnation;
      te = base;
    } else {
      if (mach < 0.9) {
        le = std::pow(1.0 - mach * mach, -0.417) - 1.0;
      } else if (mach < 1.0) {
        le = 1.0 - 1.785 * (mach - 0.9);
      } else {
        le = 1.214 - 0.502 / Sq(mach) + 0.1095 / Sq(mach * mach);
      }
      te = f.cross_section == FinCrossSection::kRounded ? base / 2.0 : 0.0;
    }
    le *= Sq(p.cos_le_sweep);
    d.pressure += n * (le + te) * p.span_m * f.thickness_m / a_ref;
  }

  // Launch lugs and rail buttons.
  for (const ProtuberanceParams& q : a.protuberances) {
    if (q.cd) continue;
    const double n = static_cast<double>(q.count);
    if (q.kind == ProtuberanceParams::Kind::kLaunchLug) {
      if (speed <= 1e-9) continue;
      const double ri = 0.5 * q.inner_diameter_m, ro = 0.5 * q.outer_diameter_m;
      const double inner = kPi * ri * ri, frontal = kPi * (ro * ro - ri * ri);
      double tube = 0.0;
      if (inner > 1e-12) {
        const double dia = 2.0 * ri;
        const double re_d = speed * dia / nu;
        const double f =
            0.25 /
            Sq(std::log10(q.surface_roughness_m.value_or(a.aero.surface_roughness_m) / (3.7 * dia) +
                          5.74 / std::pow(re_d, 0.9)));
        tube = f * q.length_m / dia;
      }
      d.pressure += n * (tube * inner + 0.7 * (stagnation + base) * frontal) / a_ref;
    } else {
      const double ht = q.height_m;
      const double area =
          ht * q.outer_diameter_m - (q.outer_diameter_m - q.inner_diameter_m) * q.inner_height_m;
      double mul = 0.0;
      if (mach > 1e-9) {
        for (int i = 0; i < q.count; ++i) {
          const double x = std::max(q.position_m + i * q.separation_m, 1e-6);
          const double del = 0.37 * x / std::pow(speed * x / nu, 0.2);
          const double m_eff = ht > del ? (ht - 0.5 * del) * mach / ht : 0.5 * ht / del * mach;
          mul += RailButtonCd(m_eff) * Sq(m_eff / mach);
        }
        mul /= n;
      }
      d.pressure += n * mul * stagnation * area / a_ref;
    }
  }
  return d;
}

std::vector<std::array<double, 2>> GeometryDragCurve(const Airframe& a) {
  constexpr double kSoundSpeed = 340.294;  // m/s, ISA sea level
  constexpr double kNu = 1.4607e-5;        // m^2/s, ISA sea level
  std::vector<std::array<double, 2>> curve;
  for (double m : kGeometryCurveMach) {
    curve.push_back({m, EstimateDrag(a, m, m * kSoundSpeed, kNu).total()});
  }
  return curve;
}

}  // namespace tvc
