// The point-mass flight the fit integrates (fit.hpp, "Model"): the core's translational dynamics
// (translational.hpp, the force laws of force_laws.hpp) on the rail and off it, from node to node
// of the log's time base, for any scalar (double, or ceres::Jet for the derivatives).
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "tvc/core/math.hpp"
#include "tvc/core/rk4.hpp"
#include "tvc/core/translational.hpp"
#include "tvc/tuner/fit/fit.hpp"

namespace tvc::tuner::fit_detail {

// Sample times this close are one integration node.
constexpr double kNodeMerge = 1e-9;

inline double Val(double x) { return x; }
template <class T, int N>
double Val(const ceres::Jet<T, N>& x) {
  return x.a;
}

struct Observation {
  int node;
  int channel;
  double value;
  double weight;  // 1 / sigma
  int row;        // the log row it comes from
};

// Everything the trajectory functor reads: the fixed model, the time base and the observations.
struct FitData {
  TranslationalModel model;
  Eigen::Vector3d rail_axis_W = Eigen::Vector3d::UnitZ();
  double rail_length = 0.0;
  std::vector<double> t;                // integration nodes (log times)
  std::vector<Eigen::Vector3d> axis_W;  // logged rocket axis per node; empty: flight path
  // A TVC rocket's flight computer holds its own idea of vertical while it steers (until its
  // burnout): off the rail and before held_until_t the axis is held_axis_W, not the flight path.
  Eigen::Vector3d held_axis_W = Eigen::Vector3d::UnitZ();
  double held_until_t = -std::numeric_limits<double>::infinity();
  std::vector<Observation> obs;  // sorted by node
  // A log that starts in flight: the point mass starts there, start_altitude up the rail (or off
  // it, beyond its length) at the fitted start speed along the rail axis; otherwise at rest on
  // the pad.
  bool in_flight = false;
  double start_altitude = 0.0;
  double max_step = 0.01;
  double huber_k = 3.0;
};

template <class T>
TranslationalParams<double> ValuesOf(const TranslationalParams<T>& p) {
  return {Val(p.cd), Val(p.exhaust_velocity), Val(p.thrust_scale), Val(p.ignition_time)};
}

// The point-mass flight along the nodes, for any scalar: construct it at the first node, read
// p(), v() and AxialSpecificForce(k) at node k, Advance(k) to node k + 1.
template <class T>
class PointMassFlight {
 public:
  PointMassFlight(const FitData& d, const TranslationalParams<T>& prm, const T& start_speed)
      : d_(d), prm_(prm), kinks_(TranslationalKinks(d.model, ValuesOf(prm), d.rail_axis_W.z())) {
    if (d.in_flight) {
      const Eigen::Vector3d rail = d.rail_axis_W;
      const double s0 = d.start_altitude / rail.z();
      p_ = (s0 * rail).cast<T>();
      v_ = rail.cast<T>() * T(start_speed / rail.z());
      off_rail_ = s0 >= d.rail_length;
    }
  }

  using State = Eigen::Matrix<T, 6, 1>;

  // Acceleration at time t; axis_W is the logged axis (nullptr: flight path).
  Vec3<T> Accel(double t, const Vec3<T>& p, const Vec3<T>& v, const Eigen::Vector3d* axis_W,
                Vec3<T>* axis_used) const {
    const Vec3<T> zero = Vec3<T>::Zero();
    Vec3<T> axis = d_.rail_axis_W.cast<T>();
    if (off_rail_) {
      if (axis_W != nullptr) {
        axis = axis_W->cast<T>();
      } else if (t < d_.held_until_t) {
        axis = d_.held_axis_W.cast<T>();
      } else if (Val(v.norm()) > kFlightPathSpeed) {
        axis = v / v.norm();
      }
    }
    if (axis_used != nullptr) *axis_used = axis;
    Vec3<T> a = TranslationalAccel(d_.model, prm_, T(t), p, v, axis, zero);
    if (!off_rail_) {
      // On the rail the motion is along it; the pad (its lower stop) holds the rocket until the
      // net force points up the rail.
      const Vec3<T> rail = d_.rail_axis_W.cast<T>();
      a = RailAcceleration(T(rail.dot(a)), Val(rail.dot(p)), Val(rail.dot(v))) * rail;
    }
    return a;
  }

  // Axial specific force (what an axial accelerometer reads) at node k.
  T AxialSpecificForce(std::size_t k) const {
    Vec3<T> axis;
    const Vec3<T> a = Accel(d_.t[k], p_, v_, LoggedAxis(k), &axis);
    return axis.dot(a) + T(kG0) * axis.z();
  }

  const Vec3<T>& p() const { return p_; }
  const Vec3<T>& v() const { return v_; }

  // Integrates from node k to node k + 1.
  void Advance(std::size_t k) { AdvanceFrom(k, d_.t[k], d_.t[k + 1] - d_.t[k]); }

  // Integrates h_total seconds from time t0 in node k's interval (beyond the last node the axis
  // is held at the last node's): RK4 steps of at most max_step, each split at the forcing's kinks
  // inside it as the 6-DoF model splits its steps (rk4.hpp), the pad and the rail's end checked
  // after every piece.
  void AdvanceFrom(std::size_t k, double t0, double h_total) {
    const int n = std::max(1, static_cast<int>(std::ceil(h_total / d_.max_step - 1e-9)));
    const double h = h_total / n;
    auto f = [&](double t, const State& x) {
      const Vec3<T> p = x.template head<3>();
      const Vec3<T> v = x.template tail<3>();
      Eigen::Vector3d axis_i;
      const Eigen::Vector3d* axis_ptr = nullptr;
      if (!d_.axis_W.empty()) {
        axis_i = InterpolatedAxis(k, t);
        axis_ptr = &axis_i;
      }
      State dx;
      dx.template head<3>() = v;
      dx.template tail<3>() = Accel(t, p, v, axis_ptr, nullptr);
      return dx;
    };
    auto rail_stops = [&](State& x) { ApplyRailStops(x); };
    State x;
    x << p_, v_;
    for (int i = 0; i < n; ++i) {
      const double a = t0 + i * h;
      const double b = i + 1 == n ? t0 + h_total : t0 + (i + 1) * h;
      x = Rk4AcrossKinks(f, a, b, x, kinks_, next_kink_, kNodeMerge,
                         Rk4LastStage::kAtStartPlusLength, rail_stops);
    }
    p_ = x.template head<3>();
    v_ = x.template tail<3>();
  }

 private:
  // On the rail, after a piece: the pad holds a rocket that has come back to it (at rest there),
  // and the rail releases it at its end.
  void ApplyRailStops(State& x) {
    if (off_rail_) return;
    const Vec3<T> p = x.template head<3>();
    const Vec3<T> v = x.template tail<3>();
    const double s = Val(d_.rail_axis_W.cast<T>().dot(p));
    const double vs = Val(d_.rail_axis_W.cast<T>().dot(v));
    if (s <= 0.0 && vs <= 0.0) {
      x.setZero();
    } else if (s >= d_.rail_length) {
      off_rail_ = true;
    }
  }

  const Eigen::Vector3d* LoggedAxis(std::size_t k) const {
    return d_.axis_W.empty() ? nullptr : &d_.axis_W[k];
  }
  Eigen::Vector3d InterpolatedAxis(std::size_t k, double t) const {
    if (k + 1 >= d_.t.size()) return d_.axis_W[k];
    const double w = std::clamp((t - d_.t[k]) / (d_.t[k + 1] - d_.t[k]), 0.0, 1.0);
    return ((1.0 - w) * d_.axis_W[k] + w * d_.axis_W[k + 1]).normalized();
  }

  const FitData& d_;
  TranslationalParams<T> prm_;
  std::vector<double> kinks_;  // of the forcing at prm_'s values (force_laws.hpp)
  std::size_t next_kink_ = 0;  // the integration's cursor into kinks_ (rk4.hpp)
  Vec3<T> p_ = Vec3<T>::Zero();
  Vec3<T> v_ = Vec3<T>::Zero();
  bool off_rail_ = false;
};

// Flies the model (doubles) from the first node on past the last one to its apogee.
double ModelApogee(const FitData& d, const TranslationalParams<double>& prm, double start_speed);

}  // namespace tvc::tuner::fit_detail
