// The shape of the axial drag coefficient against Mach number: C_d(M) = C_d0 r(M), with r the
// airframe's (Mach, C_d) table divided by its first C_d, piecewise linear between the points and
// held at the end values beyond them. An empty curve is r = 1 (a constant C_d, the default).
//
// C_d0 is the airframe's `aero.cd` (the table's first C_d when the file gives none), so a fit of
// C_d scales the whole curve, and the per-flight C_d spread scales it as well.
#pragma once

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

  // r(M) for any scalar (double or ceres::Jet: the slope carries the derivative). A linear scan:
  // a drag table has a dozen points.
  template <class T>
  T Ratio(const T& mach) const {
    if (mach_.empty()) return T(1.0);
    if (!(mach > mach_.front())) return T(ratio_.front());
    for (std::size_t i = 1; i < mach_.size(); ++i) {
      if (mach < mach_[i]) {
        const double slope = (ratio_[i] - ratio_[i - 1]) / (mach_[i] - mach_[i - 1]);
        return T(ratio_[i - 1]) + slope * (mach - T(mach_[i - 1]));
      }
    }
    return T(ratio_.back());
  }

 private:
  std::vector<double> mach_;
  std::vector<double> ratio_;
};

}  // namespace tvc
