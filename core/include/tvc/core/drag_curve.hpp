// The shape of the axial drag coefficient against Mach number: C_d(M) = C_d0 r(M), with r the
// airframe's (Mach, C_d) table divided by its first C_d, piecewise linear between the points and
// held at the end values beyond them. An empty curve is r = 1 (a constant C_d, the default).
//
// C_d0 is the airframe's `aero.cd` (the table's first C_d when the file gives none), so a fit of
// C_d scales the whole curve, and the per-flight C_d spread scales it as well.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace tvc {

class DragCurve {
 public:
  DragCurve() = default;
  // points: (Mach, C_d), Mach strictly increasing from >= 0, C_d > 0 (checked by the loader).
  explicit DragCurve(const std::vector<std::array<double, 2>>& points) {
    for (const auto& p : points) {
      mach_.push_back(p[0]);
      ratio_.push_back(p[1] / points.front()[1]);
    }
  }

  bool empty() const { return mach_.empty(); }

  // r(M) for any scalar (double or ceres::Jet: the slope carries the derivative).
  template <class T>
  T Ratio(const T& mach) const {
    if (mach_.empty()) return T(1.0);
    const double m = Value(mach);
    if (!(m > mach_.front())) return T(ratio_.front());
    if (m >= mach_.back()) return T(ratio_.back());
    const auto it = std::upper_bound(mach_.begin(), mach_.end(), m);
    const auto i = static_cast<std::size_t>(it - mach_.begin()) - 1;
    const double slope = (ratio_[i + 1] - ratio_[i]) / (mach_[i + 1] - mach_[i]);
    return T(ratio_[i]) + slope * (mach - T(mach_[i]));
  }

 private:
  static double Value(double x) { return x; }
  template <class J>
  static double Value(const J& x) {
    return x.a;
  }

  std::vector<double> mach_;
  std::vector<double> ratio_;
};

}  // namespace tvc
