// Body profile and fin planform figures; see airframe_geometry.hpp.
#include "tvc/core/airframe_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tvc/core/math.hpp"

namespace tvc {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw std::runtime_error("geometry: " + what); }

// Simpson's rule on [a, b] with n (even) intervals.
template <class F>
double Simpson(F f, double a, double b, int n = 200) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += f(a + i * h) * ((i % 2) ? 4.0 : 2.0);
  return sum * h / 3.0;
}

}  // namespace

double DefaultShapeParameter(NoseShape shape) {
  switch (shape) {
    case NoseShape::kPower:
      return 0.5;
    case NoseShape::kParabolicSeries:
      return 1.0;
    default:
      return 0.0;
  }
}

double NoseRadiusFraction(NoseShape shape, double p, double fineness, double t) {
  t = std::clamp(t, 0.0, 1.0);
  switch (shape) {
    case NoseShape::kConical:
      return t;
    case NoseShape::kOgive: {
      // Tangent ogive in units of R: L = fineness * 2 (fineness = L / d).
      const double l = 2.0 * fineness;
      const double rho = (1.0 + l * l) / 2.0;
      const double dx = l * (1.0 - t);
      return std::sqrt(std::max(0.0, rho * rho - dx * dx)) + 1.0 - rho;
    }
    case NoseShape::kEllipsoid:
      return std::sqrt(std::max(0.0, 1.0 - (1.0 - t) * (1.0 - t)));
    case NoseShape::kParabolic:
      return std::sqrt(t);
    case NoseShape::kPower:
      return std::pow(t, p);
    case NoseShape::kParabolicSeries:
      return (2.0 * t - p * t * t) / (2.0 - p);
    case NoseShape::kVonKarman:
      p = 0.0;
      [[fallthrough]];
    case NoseShape::kHaack: {
      const double th = std::acos(1.0 - 2.0 * t);
      const double s = std::sin(th);
      return std::sqrt(std::max(0.0, (th - std::sin(2.0 * th) / 2.0 + p * s * s * s) / kPi));
    }
  }
  return t;
}

BodyProfile::BodyProfile(const BodyParams& body, const NoseParams& nose,
                         const std::vector<TransitionParams>& transitions)
    : nose_(nose), length_(body.length_m), reference_radius_(0.5 * body.diameter_m) {
  if (!(body.diameter_m > 0.0)) Fail("body diameter must be > 0");
  if (!(nose.length_m > 0.0)) Fail("the nose length must be > 0");
  segments_.push_back({ProfileSegment::Kind::kNose, 0.0, nose.length_m, 0.0, reference_radius_});
  double x = nose.length_m;
  double r = reference_radius_;
  for (std::size_t i = 0; i < transitions.size(); ++i) {
    const TransitionParams& t = transitions[i];
    const std::string which = "transition " + std::to_string(i + 1);
    if (t.position_m < x - 1e-9) Fail(which + " starts inside the nose or the previous transition");
    if (!(t.length_m >= 0.0) || !(t.aft_diameter_m > 0.0)) {
      Fail(which + ": length must be >= 0 and aft diameter > 0");
    }
    if (t.position_m + t.length_m > body.length_m + 1e-9) Fail(which + " runs past the aft end");
    if (t.position_m > x)
      segments_.push_back({ProfileSegment::Kind::kCylinder, x, t.position_m, r, r});
    const double r_aft = 0.5 * t.aft_diameter_m;
    segments_.push_back(
        {ProfileSegment::Kind::kTransition, t.position_m, t.position_m + t.length_m, r, r_aft});
    x = t.position_m + t.length_m;
    r = r_aft;
  }
  if (body.length_m > x + 1e-12) {
    segments_.push_back({ProfileSegment::Kind::kCylinder, x, body.length_m, r, r});
  }
  length_ = std::max(body.length_m, x);
}

double BodyProfile::NoseRadius(double x) const {
  const double fineness = nose_.length_m / (2.0 * reference_radius_);
  return reference_radius_ *
         NoseRadiusFraction(nose_.shape, nose_.shape_parameter, fineness, x / nose_.length_m);
}

double BodyProfile::RadiusAt(double station) const {
  for (const ProfileSegment& s : segments_) {
    if (station >= s.x0 && station <= s.x1) {
      if (s.kind == ProfileSegment::Kind::kNose) return NoseRadius(station);
      if (s.x1 <= s.x0) return std::max(s.r0, s.r1);
      return s.r0 + (s.r1 - s.r0) * (station - s.x0) / (s.x1 - s.x0);
    }
  }
  // Past the aft end (a body length left at its default by a caller that only needs the nose and
  // fins): the aft radius.
  return station > 0.0 ? segments_.back().r1 : 0.0;
}

double BodyProfile::max_radius() const {
  double r = 0.0;
  for (const ProfileSegment& s : segments_) r = std::max({r, s.r0, s.r1});
  return r;
}

double BodyProfile::Volume(const ProfileSegment& s) const {
  if (s.kind == ProfileSegment::Kind::kNose) {
    return Simpson([&](double x) { return kPi * NoseRadius(x) * NoseRadius(x); }, s.x0, s.x1);
  }
  // Frustum (a cylinder when r0 == r1).
  return kPi * (s.x1 - s.x0) * (s.r0 * s.r0 + s.r0 * s.r1 + s.r1 * s.r1) / 3.0;
}

double BodyProfile::WettedArea(const ProfileSegment& s) const {
  if (s.kind == ProfileSegment::Kind::kNose) {
    // 2 pi r ds along the profile, in 400 chords (the nose tip's infinite slope integrates fine).
    const int n = 400;
    double area = 0.0;
    double x_prev = s.x0, r_prev = NoseRadius(s.x0);
    for (int i = 1; i <= n; ++i) {
      const double x = s.x0 + (s.x1 - s.x0) * i / n;
      const double r = NoseRadius(x);
      area += kPi * (r + r_prev) * std::hypot(x - x_prev, r - r_prev);
      x_prev = x;
      r_prev = r;
    }
    return area;
  }
  return kPi * (s.r0 + s.r1) * std::hypot(s.x1 - s.x0, s.r1 - s.r0);
}

namespace {

// The leading and trailing edges of a freeform outline at height y: its extreme crossings (both
// 0 where it has none).
void FreeformEdges(const std::vector<std::array<double, 2>>& pts, double y, double& lo,
                   double& hi) {
  lo = 1e300;
  hi = -1e300;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto& p0 = pts[k];
    const auto& p1 = pts[(k + 1) % pts.size()];
    if ((p0[1] - y) * (p1[1] - y) > 0.0 || p0[1] == p1[1]) continue;
    const double x = p0[0] + (p1[0] - p0[0]) * (y - p0[1]) / (p1[1] - p0[1]);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  if (lo > hi) lo = hi = 0.0;
}

}  // namespace

double FinChordAt(const FinParams& f, double y) {
  const double a = f.root_chord_m, s = f.span_m;
  if (f.shape == FinShape::kTrapezoidal) {
    if (y < 0.0 || y > s) return 0.0;
    return a + (f.tip_chord_m - a) * (y / s);
  }
  if (f.shape == FinShape::kElliptical) {
    const double t = y / s;
    return t < 0.0 || t > 1.0 ? 0.0 : a * std::sqrt(std::max(0.0, 1.0 - t * t));
  }
  double span = 0.0;
  for (const auto& q : f.points) span = std::max(span, q[1]);
  // Just inside the root and the tip, as Planform's strips: on them an outline's edge is no
  // crossing.
  const double yc = std::clamp(y, 1e-9 * span, (1.0 - 1e-9) * span);
  double lo = 0.0, hi = 0.0;
  FreeformEdges(f.points, yc, lo, hi);
  return hi - lo;
}

FinPlanform Planform(const FinParams& f) {
  FinPlanform p;
  const double a = f.root_chord_m;
  const double s = f.span_m;
  if (f.shape == FinShape::kTrapezoidal) {
    const double b = f.tip_chord_m;
    const double xt = f.sweep_m;
    if (!(a > 0.0) || !(b >= 0.0) || !(s > 0.0)) {
      Fail("fin root chord and span must be > 0, tip chord >= 0");
    }
    p.span_m = s;
    p.area_m2 = 0.5 * (a + b) * s;
    p.mac_m = 2.0 / 3.0 * (a + b - a * b / (a + b));
    p.mac_le_m = xt * (a + 2.0 * b) / (3.0 * (a + b));
    p.cos_mid_sweep = s / std::hypot(s, xt + 0.5 * b - 0.5 * a);
    p.cos_le_sweep = s / std::hypot(s, xt);
    p.length_m = std::max(a, xt + b);
    return p;
  }
  if (f.shape == FinShape::kElliptical) {
    if (!(a > 0.0) || !(s > 0.0)) Fail("elliptical fin root chord and span must be > 0");
    // Chord c(y) = a sqrt(1 - (y/s)^2), centred on the root's mid-chord.
    p.span_m = s;
    p.area_m2 = kPi * a * s / 4.0;
    p.mac_m = 8.0 * a / (3.0 * kPi);
    p.mac_le_m = 0.5 * a - 0.5 * p.mac_m;
    p.cos_mid_sweep = 1.0;
    // Mean cosine of the leading edge's slope: by strips like the freeform case below.
    const int n = 400;
    double sum = 0.0;
    for (int i = 1; i <= n; ++i) {
      const double y0 = s * (i - 1) / n, y1 = s * i / n;
      const double le0 = 0.5 * a * (1.0 - std::sqrt(std::max(0.0, 1.0 - (y0 / s) * (y0 / s))));
      const double le1 = 0.5 * a * (1.0 - std::sqrt(std::max(0.0, 1.0 - (y1 / s) * (y1 / s))));
      sum += (y1 - y0) / std::hypot(le1 - le0, y1 - y0);
    }
    p.cos_le_sweep = sum / n;
    p.length_m = a;
    return p;
  }
  // Freeform: a closed polygon from (0, 0) out and back to (root chord, 0). Spanwise strips: at
  // each height the leading and trailing edges are the extreme crossings of the outline.
  const auto& pts = f.points;
  if (pts.size() < 3) Fail("a freeform fin needs at least 3 points");
  if (std::abs(pts.front()[0]) > 1e-9 || std::abs(pts.front()[1]) > 1e-9) {
    Fail("a freeform fin's first point must be (0, 0), the root leading edge");
  }
  if (std::abs(pts.back()[1]) > 1e-9 || !(pts.back()[0] > 0.0)) {
    Fail("a freeform fin's last point must lie on the root (y = 0), aft of the first");
  }
  double span = 0.0, xmin = 0.0, xmax = 0.0;
  for (const auto& q : pts) {
    if (q[1] < -1e-9) Fail("freeform fin points must have y >= 0 (outward from the body)");
    span = std::max(span, q[1]);
    xmin = std::min(xmin, q[0]);
    xmax = std::max(xmax, q[0]);
  }
  if (!(span > 0.0)) Fail("a freeform fin must reach out from the body (some y > 0)");
  const int n = 200;
  std::vector<double> lead(n + 1), trail(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double y = span * (i == n ? 1.0 - 1e-9 : (i == 0 ? 1e-9 : static_cast<double>(i) / n));
    double lo = 0.0, hi = 0.0;
    FreeformEdges(pts, y, lo, hi);
    lead[i] = lo;
    trail[i] = hi;
  }
  const double dy = span / n;
  double area = 0.0, c2 = 0.0, lec = 0.0, cos_mid = 0.0, cos_le = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 0.5 : 1.0;
    const double c = trail[i] - lead[i];
    area += w * c * dy;
    c2 += w * c * c * dy;
    lec += w * lead[i] * c * dy;
    if (i > 0) {
      const double dm = 0.5 * (lead[i] + trail[i]) - 0.5 * (lead[i - 1] + trail[i - 1]);
      cos_mid += dy / std::hypot(dm, dy);
      cos_le += dy / std::hypot(lead[i] - lead[i - 1], dy);
    }
  }
  if (!(area > 0.0)) Fail("a freeform fin's outline encloses no area");
  p.span_m = span;
  p.area_m2 = area;
  p.mac_m = c2 / area;
  p.mac_le_m = lec / area;
  p.cos_mid_sweep = cos_mid / n;
  p.cos_le_sweep = cos_le / n;
  p.length_m = xmax - xmin;
  return p;
}

}  // namespace tvc
