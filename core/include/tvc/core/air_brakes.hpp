// Passive air brakes on a schedule (the airframe's [air_brakes], params.hpp AirBrakesParams):
// a deployment level in [0, 1] against time from ignition, piecewise linear between the
// schedule's points (a time given twice is a step: from it on the second level holds) and held
// beyond the ends, and the brakes' drag coefficient C_b(level, Mach) on their own reference area
// A_b, bilinear on the (level, Mach) grid and held at its edges. While deployed (level > 0) the
// rocket's axial C_d on its reference area A becomes
//   C_d + s C_b A_b / A       (added to the rocket's drag), or
//   s C_b A_b / A             (override_rocket_drag: the brakes' C_d replaces the rocket's),
// as RocketPy's Flight.u_dot does with its AirBrakes; s: the flight's drag scale (the per-flight
// C_d spread, or a fit's C_d over the nominal). Retracted (level 0) the rocket's C_d is untouched.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace tvc {

class AirBrakes {
 public:
  AirBrakes() = default;
  // cd: (level, Mach, C_b) rows covering a full grid (checked by the loader), any order;
  // schedule: (time from ignition s, level), times non-decreasing; area_ratio: A_b / A.
  AirBrakes(const std::vector<std::array<double, 3>>& cd,
            const std::vector<std::array<double, 2>>& schedule, double area_ratio,
            bool override_rocket_drag);

  bool empty() const { return levels_.empty() || times_.empty(); }
  bool override_rocket_drag() const { return override_; }
  double area_ratio() const { return area_ratio_; }

  // The deployment level at time t_ign from ignition.
  template <class T>
  T Deployment(const T& t_ign) const {
    const std::size_t n = times_.size();
    if (!(t_ign >= times_.front())) return T(deploy_.front());
    if (!(t_ign < times_.back())) return T(deploy_.back());
    // The first point later than t_ign is hi; lo the last at or before it (the step's second).
    std::size_t lo = 0;
    std::size_t hi = n - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (t_ign < times_[mid]) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    const double slope = (deploy_[hi] - deploy_[lo]) / (times_[hi] - times_[lo]);
    return T(deploy_[lo]) + slope * (t_ign - T(times_[lo]));
  }

  // C_b at deployment `level` and Mach `mach`, bilinear, held at the grid's edges.
  template <class T>
  T Coefficient(const T& level, const T& mach) const {
    std::size_t i = 0;
    std::size_t j = 0;
    const T u = Cell(levels_, level, i);
    const T v = Cell(machs_, mach, j);
    const std::size_t m = machs_.size();
    const std::size_t i1 = levels_.size() > 1 ? i + 1 : i;
    const std::size_t j1 = m > 1 ? j + 1 : j;
    const T c0 = T(cd_[i * m + j]) + v * (cd_[i * m + j1] - cd_[i * m + j]);
    const T c1 = T(cd_[i1 * m + j]) + v * (cd_[i1 * m + j1] - cd_[i1 * m + j]);
    return c0 + u * (c1 - c0);
  }

  // The rocket's axial C_d `rocket_cd` with the brakes at time t_ign from ignition and Mach
  // `mach`, the brakes' C_d scaled by `scale` (see the top of this file).
  template <class T>
  T DragCoefficient(const T& rocket_cd, const T& t_ign, const T& mach, const T& scale) const {
    if (empty()) return rocket_cd;
    const T level = Deployment(t_ign);
    if (!(level > 0.0)) return rocket_cd;
    const T brakes = scale * Coefficient(level, mach) * area_ratio_;
    return override_ ? brakes : T(rocket_cd + brakes);
  }

 private:
  // The cell of the sorted axis holding x: its index (the cell's lower point) and the fraction
  // in [0, 1] across it, clamped at the ends.
  template <class T>
  static T Cell(const std::vector<double>& axis, const T& x, std::size_t& index) {
    index = 0;
    if (axis.size() < 2 || !(x > axis.front())) return T(0.0);
    if (!(x < axis.back())) {
      index = axis.size() - 2;
      return T(1.0);
    }
    std::size_t lo = 0;
    std::size_t hi = axis.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (x < axis[mid]) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    index = lo;
    return (x - T(axis[lo])) / (axis[hi] - axis[lo]);
  }

  std::vector<double> levels_;  // ascending
  std::vector<double> machs_;   // ascending
  std::vector<double> cd_;      // cd_[i * machs_.size() + j] at (levels_[i], machs_[j])
  std::vector<double> times_;
  std::vector<double> deploy_;
  double area_ratio_ = 1.0;
  bool override_ = false;
};

}  // namespace tvc
