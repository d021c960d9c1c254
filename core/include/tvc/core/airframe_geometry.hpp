// The outer shape of an airframe, as Barrowman's method and the drag estimate need it.
//
// The body of revolution is the nose (its profile r(x) from the tip, below), then a cylinder of
// body.diameter_m, changed by each transition (a conical frustum from the diameter it meets to its
// aft diameter) and cylindrical again after it, to the aft end at body.length_m. The reference
// diameter is body.diameter_m (the nose base).
//
// Nose profiles, t = x / L, R the base radius (OpenRocket's Transition shapes, Niskanen 2009,
// section 3.1.2, and its technical documentation):
//   conical          r = R t
//   ogive (tangent)  r = sqrt(rho^2 - (L - x)^2) + R - rho,  rho = (R^2 + L^2) / (2 R)
//   ellipsoid        r = R sqrt(1 - (1 - t)^2)
//   power n          r = R t^n            (parabolic: n = 1/2, the paraboloid)
//   parabolic K      r = R (2t - K t^2) / (2 - K)
//   haack C          r = R sqrt((th - sin(2 th) / 2 + C sin^3 th) / pi),  th = acos(1 - 2t)
//                    (von_karman: C = 0)
//
// Fin planforms are reduced to the figures Barrowman's method and the drag estimate use: planform
// area S, span s, mean aerodynamic chord MAC and the station of its leading edge, the mean cosine
// of the mid-chord and leading-edge sweep. Trapezoids in closed form; elliptical and freeform fins
// by spanwise strips.
#pragma once

#include <vector>

#include "tvc/core/params.hpp"

namespace tvc {

// r / R of the nose at t = x / L in [0, 1].
double NoseRadiusFraction(NoseShape shape, double shape_parameter, double fineness, double t);

// The parameter a shape takes when the file gives none (power 0.5, parabolic series 1, haack 0).
double DefaultShapeParameter(NoseShape shape);

struct ProfileSegment {
  enum class Kind { kNose, kCylinder, kTransition };
  Kind kind = Kind::kCylinder;
  double x0 = 0.0, x1 = 0.0;  // stations of the fore and aft ends
  double r0 = 0.0, r1 = 0.0;  // radii there
};

class BodyProfile {
 public:
  // Throws std::runtime_error on transitions that overlap, leave the body or have impossible sizes.
  BodyProfile(const BodyParams& body, const NoseParams& nose,
              const std::vector<TransitionParams>& transitions);

  double RadiusAt(double station) const;  // outer radius; 0 before the tip, aft radius past the end
  const std::vector<ProfileSegment>& segments() const { return segments_; }
  double length() const { return length_; }
  double reference_radius() const { return reference_radius_; }
  double max_radius() const;
  double aft_radius() const { return segments_.back().r1; }
  // Volume and lateral (wetted) area of one segment; the nose by Simpson's rule.
  double Volume(const ProfileSegment& s) const;
  double WettedArea(const ProfileSegment& s) const;
  const NoseParams& nose() const { return nose_; }

 private:
  double NoseRadius(double x) const;
  NoseParams nose_;
  double length_ = 0.0;
  double reference_radius_ = 0.0;
  std::vector<ProfileSegment> segments_;
};

struct FinPlanform {
  double area_m2 = 0.0;  // one fin
  double span_m = 0.0;
  double mac_m = 0.0;     // mean aerodynamic chord
  double mac_le_m = 0.0;  // its leading edge, aft of the root leading edge
  double cos_mid_sweep = 1.0;
  double cos_le_sweep = 1.0;
  double length_m = 0.0;  // axial extent of the fin
};

// Throws std::runtime_error on an impossible planform (non-positive chord or span, freeform
// points that do not start at (0, 0) and end on the root).
FinPlanform Planform(const FinParams& fins);

// One fin's chord at the height y above its root (0 outside [0, span]); freeform fins by the
// outline's crossings there.
double FinChordAt(const FinParams& fins, double y);

}  // namespace tvc
