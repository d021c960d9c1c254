// A motor's thrust curve: piecewise-linear thrust F(t) through the RASP points, and its running
// impulse I(t) = integral_0^t F, which is piecewise quadratic (continuous with a continuous first
// derivative, so it differentiates cleanly in a fit).
//
// Time is measured from ignition; F = 0 before ignition and after the last point. The cumulative
// impulse at every table point is precomputed, so evaluating I(t) costs one segment lookup. The
// double-precision hot path takes a caller-held segment hint (a cursor): simulation time moves
// forward, so the lookup is O(1) amortised and never searches the table. The templated overloads
// (for ceres::Jet) use a binary search on the scalar's value.
#pragma once

#include <cstddef>
#include <vector>

namespace tvc {

// The impulse of the piecewise-linear curve through (time_s, thrust_n): the trapezoids summed in
// the order of the points, 0.5 dt (F_i + F_i+1) each, the arithmetic of ThrustCurve's running
// impulse (so TrapezoidImpulse(c.time(), c.thrust()) == c.total_impulse(), bit for bit). Points
// past the end of the shorter vector are left out; fewer than 2 points give 0.
double TrapezoidImpulse(const std::vector<double>& time_s, const std::vector<double>& thrust_n);

class ThrustCurve {
 public:
  ThrustCurve() = default;
  // time_s strictly increasing (at least 2 points), thrust_n >= 0; thrust is multiplied by scale.
  // Throws std::runtime_error on an invalid table.
  ThrustCurve(const std::vector<double>& time_s, const std::vector<double>& thrust_n,
              double scale = 1.0);

  double burn_time() const { return time_.empty() ? 0.0 : time_.back(); }
  double total_impulse() const { return impulse_.empty() ? 0.0 : impulse_.back(); }
  double peak_thrust() const;
  const std::vector<double>& time() const { return time_; }
  const std::vector<double>& thrust() const { return thrust_; }

  // Thrust and impulse at time t since ignition; `hint` is the segment index of the previous call
  // (start at 0) and is updated.
  double Thrust(double t, std::size_t& hint) const {
    if (!(t >= time_.front()) || t >= time_.back()) return 0.0;
    const std::size_t k = Locate(t, hint);
    return thrust_[k] + slope_[k] * (t - time_[k]);
  }
  double Impulse(double t, std::size_t& hint) const {
    if (!(t > time_.front())) return 0.0;
    if (t >= time_.back()) return impulse_.back();
    const std::size_t k = Locate(t, hint);
    const double dt = t - time_[k];
    return impulse_[k] + dt * (thrust_[k] + 0.5 * slope_[k] * dt);
  }

  // Templated versions (no hint) for automatic differentiation.
  template <class T>
  T ThrustAt(const T& t) const {
    if (!(t >= time_.front()) || t >= time_.back()) return T(0.0);
    const std::size_t k = Search(t);
    return thrust_[k] + slope_[k] * (t - time_[k]);
  }
  template <class T>
  T ImpulseAt(const T& t) const {
    if (!(t > time_.front())) return T(0.0);
    if (t >= time_.back()) return T(impulse_.back());
    const std::size_t k = Search(t);
    const T dt = t - time_[k];
    return impulse_[k] + dt * (thrust_[k] + 0.5 * slope_[k] * dt);
  }

 private:
  std::size_t Locate(double t, std::size_t& hint) const {
    std::size_t k = hint < time_.size() - 1 ? hint : time_.size() - 2;
    while (k + 2 < time_.size() && t >= time_[k + 1]) ++k;
    while (k > 0 && t < time_[k]) --k;
    hint = k;
    return k;
  }
  template <class T>
  std::size_t Search(const T& t) const {
    std::size_t lo = 0;
    std::size_t hi = time_.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (t < time_[mid]) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    return lo;
  }

  std::vector<double> time_;
  std::vector<double> thrust_;
  std::vector<double> slope_;    // per segment, N/s
  std::vector<double> impulse_;  // cumulative impulse at each point
};

}  // namespace tvc
