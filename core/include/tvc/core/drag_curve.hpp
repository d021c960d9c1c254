// The shape of the axial drag coefficient against Mach number: C_d(M) = C_d0 r(M), with r the
// airframe's (Mach, C_d) table divided by its first C_d, piecewise linear between the points and
// held at the end values beyond them. An empty curve is r = 1 (a constant C_d, the default).
//
// C_d0 is the airframe's `aero.cd` (the table's first C_d when the file gives none), so a fit of
// C_d scales the whole curve, and the per-flight C_d spread scales it as well. The power-on curve
// (aero.cd_mach_power_on, flown while the motor burns) is divided by the power-off table's first
// C_d, so one C_d0 (and one fitted scale) carries both.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace tvc {

class DragCurve {
 public:
  DragCurve() = default;
  // points: (Mach, C_d), Mach strictly increasing from >= 0, C_d > 0 (checked by the loader).
  explicit DragCurve(const std::vector<std::array<double, 2>>& points)
      : DragCurve(points, points.empty() ? 1.0 : points.front()[1]) {}
  // The same divided by `reference_cd` (the power-off table's first C_d for the power-on curve).
  DragCurve(const std::vector<std::array<double, 2>>& points, double reference_cd) {
    for (const auto& p : points) {
      mach_.push_back(p[0]);
      ratio_.push_back(p[1] / reference_cd);
    }
  }

  bool empty() const { return mach_.empty(); }

  // r(M) for any scalar (double or ceres::Jet: the slope carries the derivative). A bisection for
  // the segment: the curves teams have (RASAero, CFD) hold hundreds of points.
  template <class T>
  T Ratio(const T& mach) const {
    if (mach_.empty()) return T(1.0);
    if (!(mach > mach_.front())) return T(ratio_.front());
    if (!(mach < mach_.back())) return T(ratio_.back());
    // mach_[lo] < mach <= ... < mach_[hi]: the first point above mach is hi.
    std::size_t lo = 0;
    std::size_t hi = mach_.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (mach < mach_[mid]) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    const double slope = (ratio_[hi] - ratio_[lo]) / (mach_[hi] - mach_[lo]);
    return T(ratio_[lo]) + slope * (mach - T(mach_[lo]));
  }

 private:
  std::vector<double> mach_;
  std::vector<double> ratio_;
};

}  // namespace tvc
