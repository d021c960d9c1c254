#include "tvc/tuner/fit/fit.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bitset>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "tvc/core/math.hpp"
#include "tvc/core/rigid_body.hpp"
#include "tvc/core/translational.hpp"
#include "tvc/core/vehicle.hpp"

namespace tvc::tuner {

namespace {

enum Channel : int { kAltitude = 0, kAxialAccel = 1, kVerticalSpeed = 2, kChannelCount = 3 };
constexpr std::array<const char*, kChannelCount> kChannelNames = {"altitude", "axial_accel",
                                                                  "vertical_speed"};
constexpr std::array<const char*, kChannelCount> kChannelUnits = {"m", "m/s^2", "m/s"};
// Parameter order, as in FitResult::parameters.
enum Param : int {
  kCd = 0,
  kVe = 1,
  kScale = 2,
  kIgnition = 3,
  kAccelOffset = 4,
  kAltitudeOffset = 5,
  kBaroPortCp = 6,
  kStartSpeed = 7,
  kParamCount = 8
};
constexpr std::array<const char*, kParamCount> kParamNames = {"cd",
                                                              "exhaust_velocity_mps",
                                                              "thrust_scale",
                                                              "ignition_time_s",
                                                              "accel_offset_mps2",
                                                              "pad_altitude_m",
                                                              "baro_port_cp",
                                                              "start_speed_mps"};

// Floors of the estimated noise levels: the logs' resolution (1 cm, 0.01 m/s^2, 1 cm/s) over
// sqrt(12), the RMS of a rounding error, so a quantised, noise-free channel gets a finite weight.
constexpr std::array<double, kChannelCount> kSigmaFloor = {0.01 / 3.4641, 0.01 / 3.4641,
                                                           0.01 / 3.4641};
// Rows within this fraction of the accelerometer's clip limit are not used.
constexpr double kClipMargin = 0.98;
// Threshold altitude of the ignition-time guess: 20 times the barometer noise of a hobby sensor
// (0.25 m), so that noise does not trigger it, and low enough to be within the first second.
constexpr double kGuessAltitude = 5.0;
// Stage one aligns the ignition time on this much of the flight after the guess: drag (speed
// below about 60 m/s) and the propellant burnt (a fraction of the load) barely depend on C_d and
// v_e that early, so the alignment is nearly independent of them.
constexpr double kAlignWindow = 1.5;
// The integration starts this long before the guessed ignition (the rocket at rest on the pad).
constexpr double kLeadTime = 0.5;
// Sample times this close are one integration node.
constexpr double kNodeMerge = 1e-9;
// A log that starts in flight: its start speed's prior comes from a quadratic through the
// altitude samples of this much of the log's start (at least kStartRows of them), with a width of
// kStartSpeedRel of the estimate plus kStartSpeedAbs.
constexpr double kStartWindow = 0.3;
constexpr std::size_t kStartRows = 4;
constexpr double kStartSpeedRel = 0.2;
constexpr double kStartSpeedAbs = 1.0;
// A channel whose residual RMS exceeds this many times its noise level gets a note; so does a
// measured quantity (ignition time, pad offsets) fitted this many prior sigmas from its value
// (a normal posterior lands there once in 16 000).
constexpr double kMisfitRatio = 3.0;
constexpr double kMisfitPull = 4.0;
// Pad rows needed to measure the accelerometer's offset there.
constexpr int kMinPadRows = 20;
// Prior width of the accelerometer's offset when the log has too few pad rows to measure it: the
// BNO055's residual offset after its own calibration, 3 mg one sigma (ImuSpec, sensors.hpp).
constexpr double kAccelOffsetPriorNoPad = 3.0e-3 * kG0;

// Three significant figures, for notes.
std::string FormatFigure(double x) { return fmt::format("{:.3g}", x); }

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

// The point-mass flight along the nodes, for any scalar. `emit(k, p, v, f_axial)` is called at
// every node k with the state there; f_axial (the axial specific force) only when `need_accel`
// says node k needs it.
template <class T>
TranslationalParams<double> ValuesOf(const TranslationalParams<T>& p) {
  return {Val(p.cd), Val(p.exhaust_velocity), Val(p.thrust_scale), Val(p.ignition_time)};
}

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
  // inside it as the 6-DoF model splits its steps.
  void AdvanceFrom(std::size_t k, double t0, double h_total) {
    const int n = std::max(1, static_cast<int>(std::ceil(h_total / d_.max_step - 1e-9)));
    const double h = h_total / n;
    for (int i = 0; i < n; ++i) {
      const double a = t0 + i * h;
      const double b = i + 1 == n ? t0 + h_total : t0 + (i + 1) * h;
      double from = a;
      for (auto it = std::upper_bound(kinks_.begin(), kinks_.end(), a + kNodeMerge);
           it != kinks_.end() && *it < b - kNodeMerge; ++it) {
        Piece(k, from, *it - from);
        from = *it;
      }
      Piece(k, from, b - from);
    }
  }

 private:
  // One RK4 step of h seconds from ts.
  void Piece(std::size_t k, double ts, double h) {
    {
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
      State x;
      x << p_, v_;
      x = Rk4Step(f, ts, x, h);
      p_ = x.template head<3>();
      v_ = x.template tail<3>();
      if (!off_rail_) {
        const double s = Val(d_.rail_axis_W.cast<T>().dot(p_));
        const double vs = Val(d_.rail_axis_W.cast<T>().dot(v_));
        if (s <= 0.0 && vs <= 0.0) {
          p_.setZero();
          v_.setZero();
        } else if (s >= d_.rail_length) {
          off_rail_ = true;
        }
      }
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
  Vec3<T> p_ = Vec3<T>::Zero();
  Vec3<T> v_ = Vec3<T>::Zero();
  bool off_rail_ = false;
};

// The residuals of the whole logged ascent as a function of x = (ln C_d, ln v_e, ln s, t_ign):
// integrates the point-mass model along the log's time base and compares it with every
// observation, r = (model - logged) / sigma, Huber-robustified per sample (see fit.hpp).
class TrajectoryResidual {
 public:
  TrajectoryResidual(const FitData* data, bool robust) : data_(data), robust_(robust) {}

  // The cost function over all kParamCount one-value blocks. Ceres differentiates only the free
  // ones, `stride` of them per pass of the trajectory, so the Jets are made exactly as wide as the
  // free parameters: 5 for a default fit (C_d, v_e, t_ign and the two pad offsets), 1 or 2 for
  // the ignition alignment, where kParamCount-wide ones would carry 3 to 7 zero derivatives.
  static ceres::CostFunction* Create(const FitData* data, bool robust, int free_count) {
    return CreateWithStride<1>(data, robust, std::max(free_count, 1));
  }

  template <class T>
  bool operator()(T const* const* x, T* residuals) const {
    using std::exp;
    using std::sqrt;
    const FitData& d = *data_;
    const TranslationalParams<T> prm{exp(x[kCd][0]), exp(x[kVe][0]), exp(x[kScale][0]),
                                     x[kIgnition][0]};
    PointMassFlight<T> flight(d, prm, x[kStartSpeed][0]);
    std::size_t j = 0;
    const std::size_t nodes = d.t.size();
    for (std::size_t k = 0; k < nodes; ++k) {
      while (j < d.obs.size() && static_cast<std::size_t>(d.obs[j].node) == k) {
        const Observation& o = d.obs[j];
        T model;
        switch (o.channel) {
          case kAltitude:
            // A static port in a pressure field p + C_p q reads C_p V^2 / (2 g0) low.
            model = flight.p().z() + x[kAltitudeOffset][0] -
                    x[kBaroPortCp][0] * flight.v().squaredNorm() * (0.5 / kG0);
            break;
          case kAxialAccel:
            model = flight.AxialSpecificForce(k) + x[kAccelOffset][0];
            break;
          default:
            model = flight.v().z();
            break;
        }
        T r = (model - o.value) * o.weight;
        if (robust_) {
          const double k_h = d.huber_k;
          const double ra = std::abs(Val(r));
          if (ra > k_h) {
            const T r_abs = Val(r) > 0.0 ? r : T(-r);
            r = (Val(r) > 0.0 ? 1.0 : -1.0) * sqrt(2.0 * k_h * r_abs - k_h * k_h);
          }
        }
        residuals[j] = r;
        ++j;
      }
      if (k + 1 < nodes) flight.Advance(k);
      if (!IsFinite(flight.p()) || !IsFinite(flight.v())) return false;
    }
    return true;
  }

 private:
  template <class T>
  static bool IsFinite(const Vec3<T>& v) {
    return std::isfinite(Val(v.x())) && std::isfinite(Val(v.y())) && std::isfinite(Val(v.z()));
  }

  template <int kStride>
  static ceres::CostFunction* CreateWithStride(const FitData* data, bool robust, int stride) {
    if constexpr (kStride < kParamCount) {
      if (stride > kStride) return CreateWithStride<kStride + 1>(data, robust, stride);
    }
    auto* cost = new ceres::DynamicAutoDiffCostFunction<TrajectoryResidual, kStride>(
        new TrajectoryResidual(data, robust));
    for (int i = 0; i < kParamCount; ++i) cost->AddParameterBlock(1);
    cost->SetNumResiduals(static_cast<int>(data->obs.size()));
    return cost;
  }

  const FitData* data_;
  bool robust_;
};

// Soft prior (x - x0) / w on one parameter.
struct PriorResidual {
  PriorResidual(double x0, double w) : x0_(x0), w_(w) {}
  template <class T>
  bool operator()(const T* x, T* r) const {
    r[0] = (x[0] - x0_) / w_;
    return true;
  }
  static ceres::CostFunction* Create(double x0, double w) {
    return new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(new PriorResidual(x0, w));
  }

 private:
  const double x0_;
  const double w_;
};

// Noise level of samples y(t) at `idx` from their high-frequency content (see fit.hpp).
double HighFrequencySigma(const std::vector<double>& t, const std::vector<double>& y,
                          const std::vector<int>& idx) {
  std::vector<double> e;
  for (std::size_t i = 1; i + 1 < idx.size(); ++i) {
    const auto a = static_cast<std::size_t>(idx[i - 1]);
    const auto b = static_cast<std::size_t>(idx[i]);
    const auto c = static_cast<std::size_t>(idx[i + 1]);
    const double w = (t[b] - t[a]) / (t[c] - t[a]);
    const double pred = (1.0 - w) * y[a] + w * y[c];
    e.push_back(std::abs(y[b] - pred) / std::sqrt(1.0 + (1.0 - w) * (1.0 - w) + w * w));
  }
  if (e.empty()) return 0.0;
  const auto mid = e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2);
  std::nth_element(e.begin(), mid, e.end());
  return 1.4826 * *mid;  // median absolute deviation of a normal -> its sigma
}

// The rounding error of a quantised channel, resolution / sqrt(12), the resolution taken as the
// smallest non-zero step between consecutive samples at `idx`. A coarse sensor whose noise is
// below its step (an AltOS TeleMetrum's accelerometer: 0.53 m/s^2 steps) repeats values, so the
// high-frequency estimate of its noise comes out near zero; its rounding error is the floor.
double ResolutionSigma(const std::vector<double>& y, const std::vector<int>& idx) {
  double step = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < idx.size(); ++i) {
    const double d =
        std::abs(y[static_cast<std::size_t>(idx[i])] - y[static_cast<std::size_t>(idx[i - 1])]);
    if (d > 0.0) step = std::min(step, d);
  }
  return std::isfinite(step) ? step / std::sqrt(12.0) : 0.0;
}

ceres::Solver::Options SolverOptions(int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = max_iterations;
  // The cost is smooth only to about 1e-7 of itself (the RK4 steps split where the thrust
  // curve's kinks fall, which moves with the ignition time; the rail exit and the flight-path
  // switch fall between steps), so a tolerance below that chases noise: 1e-8 stops within
  // 0.001 sigma of the optimum of C_d and v_e.
  o.function_tolerance = 1e-8;
  o.gradient_tolerance = 1e-12;
  o.parameter_tolerance = 1e-8;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

// Flies the model (doubles) from the first node on past the last one to its apogee.
double ModelApogee(const FitData& d, const TranslationalParams<double>& prm, double start_speed) {
  PointMassFlight<double> flight(d, prm, start_speed);
  double apogee = 0.0;
  std::size_t k = 0;
  for (; k + 1 < d.t.size(); ++k) {
    flight.Advance(k);
    apogee = std::max(apogee, flight.p().z());
  }
  // Beyond the log: steps of 0.01 s with the last node's axis until the climb stops.
  double t = d.t.back();
  for (int i = 0; i < 60000 && flight.v().z() > 0.0; ++i) {
    flight.AdvanceFrom(d.t.size() - 1, t, 0.01);
    t += 0.01;
    apogee = std::max(apogee, flight.p().z());
  }
  return apogee;
}

}  // namespace

const FitParameter& FitResult::Get(const std::string& name) const {
  for (const FitParameter& p : parameters)
    if (p.name == name) return p;
  throw std::runtime_error("fit: no parameter named " + name);
}

namespace {

// Which parameters a solve fits (the others held at their values), named by Param:
// ParamMask{{kIgnition, true}, {kStartSpeed, in_flight}}.
class ParamMask {
 public:
  ParamMask() = default;
  ParamMask(std::initializer_list<std::pair<Param, bool>> entries) {
    for (const auto& [param, on] : entries) bits_.set(static_cast<std::size_t>(param), on);
  }
  bool operator[](std::size_t param) const { return bits_.test(param); }
  int count() const { return static_cast<int>(bits_.count()); }

 private:
  std::bitset<kParamCount> bits_;
};

struct Problem {
  FitData data;
  std::array<double, kParamCount> x{};
  std::array<double, kParamCount> x0{};  // prior centres
  std::array<double, kParamCount> w{};   // prior widths (log units; seconds for the ignition)
  ParamMask free;
};

struct SolveOutcome {
  int iterations = 0;
  bool converged = false;
  std::string message;
};

// The trajectory and the priors as a Ceres problem on pb.x (the held parameters constant), with
// the Huber loss per sample or (robust false) plain least squares; returns the parameter blocks.
std::array<double*, kParamCount> BuildProblem(Problem& pb, ceres::Problem& problem,
                                              bool robust = true) {
  std::array<double*, kParamCount> blocks{};
  for (std::size_t i = 0; i < kParamCount; ++i) blocks[i] = &pb.x[i];
  const int free_count = pb.free.count();
  problem.AddResidualBlock(TrajectoryResidual::Create(&pb.data, robust, free_count), nullptr,
                           std::vector<double*>(blocks.begin(), blocks.end()));
  for (std::size_t i = 0; i < kParamCount; ++i) {
    problem.AddResidualBlock(PriorResidual::Create(pb.x0[i], pb.w[i]), nullptr, blocks[i]);
    if (!pb.free[i]) problem.SetParameterBlockConstant(blocks[i]);
  }
  return blocks;
}

SolveOutcome Solve(Problem& pb, int max_iterations, bool robust = true) {
  // Nothing of the flight in the window (e.g. a time column in milliseconds read as seconds):
  // a clear error instead of the solver's abort on a residual block without residuals.
  if (pb.data.obs.empty() || pb.data.t.empty())
    throw std::runtime_error(
        "fit: no logged sample lies in the fit window (is the time column in seconds? one in "
        "milliseconds reads 1000 times too long)");
  ceres::Problem problem;
  BuildProblem(pb, problem, robust);
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(max_iterations), &problem, &summary);
  SolveOutcome out;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.message = summary.message;
  if (summary.termination_type == ceres::FAILURE)
    throw std::runtime_error("fit: the solver failed: " + summary.message);
  return out;
}

// Unweighted residuals (model - logged) per observation at the current parameters.
std::vector<double> RawResiduals(const Problem& pb) {
  TrajectoryResidual f(&pb.data, false);
  std::vector<double> r(pb.data.obs.size());
  std::array<const double*, kParamCount> xp{};
  for (std::size_t i = 0; i < kParamCount; ++i) xp[i] = &pb.x[i];
  if (!f(xp.data(), r.data())) throw std::runtime_error("fit: the model diverged");
  for (std::size_t j = 0; j < r.size(); ++j) r[j] /= pb.data.obs[j].weight;
  return r;
}

TranslationalParams<double> ParamsOf(const std::array<double, kParamCount>& x) {
  return {std::exp(x[kCd]), std::exp(x[kVe]), std::exp(x[kScale]), x[kIgnition]};
}

Eigen::Vector3d AxisFromQuaternion(const std::array<double, 4>& q) {
  const Eigen::Quaterniond qw(q[0], q[1], q[2], q[3]);
  return (qw.normalized() * Eigen::Vector3d::UnitZ()).normalized();
}

// The time the prior model, ignited at 0, takes to climb kGuessAltitude.
double ModelTimeToGuessAltitude(const FitData& base, const TranslationalParams<double>& prm) {
  FitData d = base;
  d.axis_W.clear();
  d.t = {0.0};
  d.in_flight = false;
  TranslationalParams<double> p0 = prm;
  p0.ignition_time = 0.0;
  PointMassFlight<double> flight(d, p0, 0.0);
  constexpr double kStep = 0.001;
  double t = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double z0 = flight.p().z();
    flight.AdvanceFrom(0, t, kStep);
    t += kStep;
    const double z1 = flight.p().z();
    if (z1 >= kGuessAltitude) return t - kStep * (z1 - kGuessAltitude) / (z1 - z0);
  }
  throw std::runtime_error("fit: the airframe's model does not climb " +
                           std::to_string(kGuessAltitude) + " m within 20 s of ignition");
}

// Each channel's sigma for the final solve from the residuals at pb.x: the larger of its noise
// level and its residual RMS (model error counted as noise, so the covariance is not
// overconfident), raised for the residuals' lag-one correlation. Outliers are the robust loss's
// business, not the scale's: the residuals are clipped at huber_k times a robust scale (the
// larger of the noise and 1.4826 times their median absolute value) first.
std::array<double, kChannelCount> ChannelSigmas(const Problem& pb,
                                                const std::array<double, kChannelCount>& noise,
                                                double huber_k) {
  std::array<double, kChannelCount> sigma = noise;
  const std::vector<double> r = RawResiduals(pb);
  std::array<std::vector<double>, kChannelCount> per;
  for (std::size_t j = 0; j < r.size(); ++j)
    per[static_cast<std::size_t>(pb.data.obs[j].channel)].push_back(r[j]);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    std::vector<double>& rc = per[c];
    if (rc.empty()) continue;
    std::vector<double> abs_r(rc.size());
    std::transform(rc.begin(), rc.end(), abs_r.begin(), [](double x) { return std::abs(x); });
    const auto mid = abs_r.begin() + static_cast<std::ptrdiff_t>(abs_r.size() / 2);
    std::nth_element(abs_r.begin(), mid, abs_r.end());
    const double cut = huber_k * std::max(noise[c], 1.4826 * *mid);
    for (double& x : rc) x = std::clamp(x, -cut, cut);
    double sq = 0.0;
    double lag1 = 0.0;
    for (std::size_t j = 0; j < rc.size(); ++j) {
      sq += rc[j] * rc[j];
      if (j > 0) lag1 += rc[j] * rc[j - 1];
    }
    // Correlated residuals carry less information than their count says: with a lag-one
    // autocorrelation rho the effective sample count is n (1 - rho) / (1 + rho) (AR(1)), so
    // the sigma is raised by sqrt((1 + rho) / (1 - rho)).
    const double rho = sq > 0.0 ? std::clamp(lag1 / sq, 0.0, 0.99) : 0.0;
    sigma[c] = std::max(noise[c], std::sqrt(sq / static_cast<double>(rc.size()))) *
               std::sqrt((1.0 + rho) / (1.0 - rho));
  }
  return sigma;
}

// The pad mean of y over the rows `idx` and its standard error (the sample standard deviation,
// at least `floor`, over the square root of the count); count 0 when idx is empty.
struct PadMean {
  double mean = 0.0;
  double standard_error = 0.0;
  int count = 0;
};
PadMean MeanOfPadRows(const std::vector<double>& y, const std::vector<std::size_t>& idx,
                      double floor) {
  PadMean m;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (const std::size_t i : idx) {
    sum += y[i];
    sum_sq += y[i] * y[i];
    ++m.count;
  }
  if (m.count < 2) return m;
  m.mean = sum / m.count;
  const double var = std::max(0.0, sum_sq / m.count - m.mean * m.mean) * m.count / (m.count - 1);
  m.standard_error = std::max(std::sqrt(var), floor) / std::sqrt(m.count);
  return m;
}

// Covariance of the parameters in `fitted` at pb.x (dense SVD); zero where not computed, with a
// note when it is rank deficient.
Eigen::MatrixXd FittedCovariance(Problem& pb, const std::vector<int>& fitted, FitResult& res) {
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(kParamCount, kParamCount);
  ceres::Problem problem;
  const std::array<double*, kParamCount> blocks = BuildProblem(pb, problem);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (int a : fitted)
    for (int b : fitted)
      if (a <= b)
        pairs.emplace_back(blocks[static_cast<std::size_t>(a)],
                           blocks[static_cast<std::size_t>(b)]);
  res.covariance_ok = covariance.Compute(pairs, &problem);
  if (!res.covariance_ok) {
    res.notes.push_back("covariance rank deficient: no parameter is identifiable as posed");
    return cov;
  }
  for (int a : fitted) {
    for (int b : fitted) {
      if (a > b) continue;
      double v = 0.0;
      covariance.GetCovarianceBlock(blocks[static_cast<std::size_t>(a)],
                                    blocks[static_cast<std::size_t>(b)], &v);
      cov(a, b) = cov(b, a) = v;
    }
  }
  return cov;
}

// Residual RMS per channel at pb.x, every sample against the model, and a note for a channel
// whose residual is well above its noise (model error: the sigmas carry it, raised to the
// residual RMS in the final solve, but a parameter may absorb it).
void SummariseResiduals(const Problem& pb, const std::vector<double>& t,
                        const std::array<double, kChannelCount>& noise,
                        const std::array<double, kChannelCount>& sigma, FitResult& res) {
  const FitData& d = pb.data;
  const std::vector<double> r = RawResiduals(pb);
  res.samples.reserve(r.size());
  for (std::size_t j = 0; j < r.size(); ++j) {
    const Observation& o = d.obs[j];
    res.samples.push_back({t[static_cast<std::size_t>(o.row)], kChannelNames[o.channel], o.value,
                           o.value + r[j], 1.0 / o.weight});
  }
  std::array<double, kChannelCount> sq{};
  std::array<int, kChannelCount> cnt{};
  for (std::size_t j = 0; j < r.size(); ++j) {
    const auto c = static_cast<std::size_t>(d.obs[j].channel);
    sq[c] += r[j] * r[j];
    ++cnt[c];
  }
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    if (cnt[c] == 0) continue;
    const double rms = std::sqrt(sq[c] / cnt[c]);
    res.channels.push_back({kChannelNames[c], cnt[c], noise[c], sigma[c], rms});
    if (rms > kMisfitRatio * noise[c]) {
      res.notes.push_back(std::string(kChannelNames[c]) + " residual " + FormatFigure(rms) + " " +
                          kChannelUnits[c] + " RMS is " + FormatFigure(rms / noise[c]) +
                          " times its noise: the model does not describe this flight fully" +
                          (c == kAltitude && !pb.free[kBaroPortCp]
                               ? " (a fast flight's barometer: try --fit-baro-port)"
                               : ""));
    }
  }
}

// The parameters in physical units with their priors and one-sigma values, identifiability and
// the correlation of the fitted ones.
void ReportParameters(const Problem& pb, const Vehicle& vehicle, double t_ign_prior,
                      const std::vector<int>& fitted, const Eigen::MatrixXd& cov, FitResult& res) {
  const std::array<double, kParamCount> prior_value = {
      vehicle.cd, vehicle.exhaust_velocity, 1.0, t_ign_prior,
      0.0,        pb.x0[kAltitudeOffset],   0.0, pb.x0[kStartSpeed]};
  for (std::size_t i = 0; i < kParamCount; ++i) {
    FitParameter fp;
    fp.name = kParamNames[i];
    const bool is_log = i == kCd || i == kVe || i == kScale;
    fp.prior = prior_value[i];
    fp.value = is_log ? std::exp(pb.x[i]) : pb.x[i];
    fp.prior_sigma = is_log ? prior_value[i] * pb.w[i] : pb.w[i];
    fp.fitted = pb.free[i];
    if (fp.fitted) {
      const double s_log = std::sqrt(std::max(0.0, cov(static_cast<int>(i), static_cast<int>(i))));
      fp.sigma = is_log ? fp.value * s_log : s_log;
      fp.nuisance = i == kAccelOffset || i == kAltitudeOffset || i == kStartSpeed;
      // A nuisance parameter is there to carry its prior's uncertainty into the others' sigmas;
      // the data need not improve on it.
      fp.identifiable = res.covariance_ok && (fp.nuisance || s_log < 0.5 * pb.w[i]);
    }
    // Measured quantities (the ignition from the early climb, the pad offsets) that end far
    // outside what was measured point at a model that misses something.
    const bool measured =
        i == kIgnition || i == kAccelOffset || i == kAltitudeOffset || i == kStartSpeed;
    if (fp.fitted && measured && fp.prior_sigma > 0.0) {
      const double pull = std::abs(fp.value - fp.prior) / fp.prior_sigma;
      if (pull > kMisfitPull) {
        res.notes.push_back(fp.name + " ended " + FormatFigure(pull) +
                            " prior sigmas from its measured value: the model does not describe "
                            "this flight fully");
      }
    }
    res.parameters.push_back(fp);
  }
  for (int a : fitted) res.correlation_names.emplace_back(kParamNames[static_cast<std::size_t>(a)]);
  for (int a : fitted) {
    std::vector<double> row;
    for (int b : fitted) {
      const double den = std::sqrt(cov(a, a) * cov(b, b));
      row.push_back(den > 0.0 ? cov(a, b) / den : (a == b ? 1.0 : 0.0));
    }
    res.correlation.push_back(row);
  }
}

}  // namespace

namespace {

// One logged sample the fit compares with the model.
struct Sample {
  double t;  // of the state it shows (its time stamp less the channel's latency)
  int channel;
  std::size_t row;
};

// The fit prepared from the log and the airframe, before any solve: the problem (model, priors,
// integration nodes), the samples of every channel with their values and noise levels, and the
// report's notes so far.
struct PreparedFit {
  Problem pb;
  std::vector<Sample> samples;                            // by time
  std::array<std::vector<double>, kChannelCount> values;  // per channel, per log row
  std::array<double, kChannelCount> noise{};              // high-frequency noise levels
  bool have_accel = false;                                // axial acceleration samples used
  double t_ign_guess = 0.0;
  FitResult res;

  // The observations of the samples up to t_max, weighted by 1 / sigma per channel.
  void BuildObservations(const std::array<double, kChannelCount>& sigma, double t_max) {
    FitData& d = pb.data;
    d.obs.clear();
    for (const Sample& sm : samples) {
      if (sm.t > t_max) break;
      const auto cu = static_cast<std::size_t>(sm.channel);
      const int node = static_cast<int>(
          std::lower_bound(d.t.begin(), d.t.end(), sm.t - kNodeMerge) - d.t.begin());
      d.obs.push_back(
          {node, sm.channel, values[cu][sm.row], 1.0 / sigma[cu], static_cast<int>(sm.row)});
    }
  }
};

PreparedFit Prepare(const Vehicle& vehicle, const Airframe& airframe, const LoggedFlight& log,
                    const FitOptions& options) {
  PreparedFit prepared;
  FitResult& res = prepared.res;
  const std::vector<double>& t = log.time_s;
  const std::vector<double>& alt = log.altitude_agl_m;
  const std::size_t n = t.size();
  if (n < kMinLogRows || alt.size() != n)
    throw std::runtime_error(log.source + ": too few rows to fit");

  Problem& pb = prepared.pb;
  FitData& d = pb.data;
  d.model = vehicle.Translational();
  if (airframe.site.elevation_m == 0.0 && log.site_elevation_m) {
    d.model.site_elevation_m = *log.site_elevation_m;
    res.notes.push_back("site elevation from the log: " + std::to_string(*log.site_elevation_m) +
                        " m");
  }
  d.rail_axis_W = (vehicle.initial_attitude * Eigen::Vector3d::UnitZ()).normalized();
  if (options.rail_tilt_deg >= 0.0) {
    if (!(options.rail_tilt_deg < 90.0))
      throw std::runtime_error("fit: rail tilt " + std::to_string(options.rail_tilt_deg) +
                               " deg from vertical: must be below 90");
    const double tilt = options.rail_tilt_deg * kPi / 180.0;
    d.rail_axis_W = Eigen::Vector3d(std::sin(tilt), 0.0, std::cos(tilt));
  }
  d.rail_length = vehicle.rail_length;
  d.max_step = options.max_step_s;
  d.huber_k = options.huber_k;

  pb.x0 = {std::log(vehicle.cd), std::log(vehicle.exhaust_velocity), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  pb.w = {options.prior_cd_rel,       options.prior_ve_rel,
          options.prior_scale_rel,    options.prior_ignition_s,
          kAccelOffsetPriorNoPad,     0.0,
          options.prior_baro_port_cp, 1.0};
  pb.x = pb.x0;

  // The rows with an altitude sample (NaN: that channel was not sampled in the row).
  std::vector<std::size_t> alt_rows;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(alt[i])) alt_rows.push_back(i);
  if (alt_rows.size() < kMinLogRows)
    throw std::runtime_error(log.source + ": too few altitude samples to fit");
  auto finite = [](const std::optional<std::vector<double>>& ch, std::size_t i) {
    return ch && std::isfinite((*ch)[i]);
  };

  // Logged apogee: the highest altitude sample; the fit window ends there.
  std::size_t i_apogee = alt_rows.front();
  for (const std::size_t i : alt_rows)
    if (alt[i] > alt[i_apogee]) i_apogee = i;
  res.logged_apogee_m = alt[i_apogee];

  // Ignition guess: the first of three consecutive altitude samples above kGuessAltitude.
  std::size_t j_guess = alt_rows.size();
  for (std::size_t j = 1; j + 2 < alt_rows.size() && alt_rows[j] <= i_apogee; ++j) {
    if (alt[alt_rows[j]] > kGuessAltitude && alt[alt_rows[j + 1]] > kGuessAltitude &&
        alt[alt_rows[j + 2]] > kGuessAltitude) {
      j_guess = j;
      break;
    }
  }
  if (j_guess == alt_rows.size() || j_guess == 0)
    throw std::runtime_error(log.source + ": no ascent above " + std::to_string(kGuessAltitude) +
                             " m AGL before the apogee (after the first row)");
  const std::size_t ia = alt_rows[j_guess - 1], ib = alt_rows[j_guess];
  const double f_guess = (kGuessAltitude - alt[ia]) / (alt[ib] - alt[ia]);
  const double t_guess_log = t[ia] + std::clamp(f_guess, 0.0, 1.0) * (t[ib] - t[ia]);
  const double t_ign_guess = t_guess_log - ModelTimeToGuessAltitude(d, ParamsOf(pb.x0));

  // Window: from kLeadTime before the guessed ignition (or the first row) to the apogee. A log
  // whose first altitude sample comes after the guessed ignition starts in flight: the model
  // starts at that sample's altitude with a fitted speed along the rail axis, its prior the slope
  // at the start of a quadratic through the first samples.
  std::size_t i0 = 0;
  while (i0 + 1 < n && t[i0 + 1] <= t_ign_guess - kLeadTime) ++i0;
  if (t[alt_rows.front()] > t_ign_guess) {
    i0 = alt_rows.front();
    d.in_flight = true;
    d.start_altitude = alt[i0];
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    std::size_t used = 0;
    for (const std::size_t i : alt_rows) {
      if (used >= kStartRows && t[i] > t[i0] + kStartWindow) break;
      const double dt = t[i] - t[i0];
      const Eigen::Vector3d row(1.0, dt, dt * dt);
      ata += row * row.transpose();
      atb += row * alt[i];
      ++used;
    }
    const double v0 = ata.ldlt().solve(atb)[1];
    pb.x0[kStartSpeed] = pb.x[kStartSpeed] = v0;
    pb.w[kStartSpeed] = kStartSpeedRel * std::abs(v0) + kStartSpeedAbs;
    res.notes.push_back("the log starts in flight (" + FormatFigure(d.start_altitude) + " m, " +
                        FormatFigure(v0) +
                        " m/s from its first samples): the model starts there, its start "
                        "speed fitted");
  }
  const std::size_t i1 = i_apogee;
  if (i1 < i0 + kMinLogRows)
    throw std::runtime_error(log.source + ": too few rows between ignition and apogee");
  res.t_start_s = t[i0];
  res.t_end_s = t[i1];

  // The controller's vertical: the flight computer starts its attitude from the fused quaternion
  // on the pad, so the fusion's error there (the accelerometer's bias tilts its "down") is the
  // angle at which it then holds the rocket, mirrored: where the pad quaternion says the truly
  // vertical axis points, u, the steered axis sits at (-u_x, -u_y, u_z).
  if (options.tvc_held_axis && log.q_WB && log.burnout_time_s && log.launch_time_s) {
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    int count = 0;
    for (std::size_t i = 0; i < n && t[i] < *log.launch_time_s - 0.5; ++i, ++count)
      u += AxisFromQuaternion((*log.q_WB)[i]);
    if (count > 0) {
      u.normalize();
      d.held_axis_W = Eigen::Vector3d(-u.x(), -u.y(), u.z()).normalized();
      d.held_until_t = *log.burnout_time_s;
      res.notes.push_back(
          "axis held by the controller until its burnout at " + std::to_string(d.held_until_t) +
          " s, " +
          std::to_string(std::acos(std::clamp(d.held_axis_W.z(), -1.0, 1.0)) * 180.0 / kPi) +
          " deg from vertical (the pad fusion's error, mirrored)");
    }
  }
  const bool have_attitude = options.use_attitude && log.q_WB.has_value();
  res.axis_source = have_attitude ? "logged attitude" : "flight path";

  // Observations per channel (log row indices) and their high-frequency noise levels.
  std::array<std::vector<int>, kChannelCount> rows;
  {
    double previous = std::numeric_limits<double>::quiet_NaN();
    for (const std::size_t i : alt_rows) {
      const bool held = alt[i] == previous;  // a held barometer sample
      previous = alt[i];
      if (i < i0 || i > i1 || held) continue;
      rows[kAltitude].push_back(static_cast<int>(i));
    }
  }
  double accel_bias = 0.0;
  std::vector<double> accel;
  if (options.use_axial_accel && log.axial_accel_mps2) {
    accel = *log.axial_accel_mps2;
    // The accelerometer's offset: the pad rows (before the window's ignition guess less
    // kLeadTime / 2, while the rocket surely sits still) read g0 plus the bias.
    std::vector<std::size_t> pad;
    for (std::size_t i = 0; i < n && t[i] < t_ign_guess - 0.5 * kLeadTime; ++i)
      if (finite(log.axial_accel_mps2, i)) pad.push_back(i);
    const PadMean m = MeanOfPadRows(accel, pad, kSigmaFloor[kAxialAccel]);
    if (m.count >= kMinPadRows) {
      accel_bias = m.mean - kG0;
      for (double& a : accel) a -= accel_bias;
      // The offset is measured, not known: the pad mean's standard error (white sensor noise,
      // the rocket still) is the prior width of the remaining offset, a nuisance parameter of
      // the fit. Held fixed, its error (about noise / sqrt(pad rows), e.g. 0.012 / sqrt(270) =
      // 7e-4 m/s^2 over a thousand flight rows) would bias C_d and v_e beyond their sigmas.
      pb.w[kAccelOffset] = m.standard_error;
      res.notes.push_back(
          "axial accelerometer offset from the pad rows: " + std::to_string(accel_bias) +
          " m/s^2 +- " + std::to_string(pb.w[kAccelOffset]) + ", removed");
    }
    const double limit = log.axial_accel_facts.clip_limit.value_or(1e300) * kClipMargin;
    int clipped = 0;
    for (std::size_t i = i0; i <= i1; ++i) {
      if (!finite(log.axial_accel_mps2, i)) continue;
      if (t[i] < t_ign_guess) continue;  // on the pad: no information on the parameters
      if (std::abs((*log.axial_accel_mps2)[i]) >= limit) {
        ++clipped;
        continue;
      }
      rows[kAxialAccel].push_back(static_cast<int>(i));
    }
    if (clipped > 0)
      res.notes.push_back(std::to_string(clipped) +
                          " axial acceleration rows at the sensor's clip limit skipped");
  }
  if (options.use_vertical_speed && log.vertical_speed_mps) {
    if (log.vertical_speed_facts.measurement) {
      for (std::size_t i = i0; i <= i1; ++i)
        if (finite(log.vertical_speed_mps, i)) rows[kVerticalSpeed].push_back(static_cast<int>(i));
    } else {
      res.notes.push_back("vertical speed not used: in a " + LogFormatName(log.format) +
                          " log it is an estimator's output, not a measurement");
    }
  }
  std::array<const std::vector<double>*, kChannelCount> values = {
      &alt, &accel, log.vertical_speed_mps ? &*log.vertical_speed_mps : nullptr};
  std::array<double, kChannelCount> noise{};
  for (int c = 0; c < kChannelCount; ++c) {
    const auto cu = static_cast<std::size_t>(c);
    if (rows[cu].empty()) continue;
    noise[cu] = std::max({kSigmaFloor[cu], ResolutionSigma(*values[cu], rows[cu]),
                          HighFrequencySigma(t, *values[cu], rows[cu])});
  }
  // The logged altitude's zero: the pad reading the log (or its reader) subtracted is a mean of
  // noisy samples, so the model's pad sits at an offset h_0 from it, known to the standard error
  // of the pad samples before the window (fresh samples only): a nuisance parameter with that
  // prior. Held at zero, its error (e.g. 0.25 m / sqrt(100) = 0.025 m against a flight's 800
  // samples, which pin a constant to 0.009 m) would bias v_e beyond its sigma.
  {
    std::vector<std::size_t> pad;
    double previous = std::numeric_limits<double>::quiet_NaN();
    for (const std::size_t i : alt_rows) {
      if (i >= i0) break;
      if (alt[i] != previous) pad.push_back(i);  // fresh barometer samples
      previous = alt[i];
    }
    const PadMean m = MeanOfPadRows(alt, pad, kSigmaFloor[kAltitude]);
    if (m.count >= kMinPadRows) {
      pb.x0[kAltitudeOffset] = pb.x[kAltitudeOffset] = m.mean;
      pb.w[kAltitudeOffset] = m.standard_error;
    } else {
      // Too few pad samples to measure: the zero is as good as one sample (or the log's reader
      // took it from a few): the altitude noise.
      pb.w[kAltitudeOffset] = noise[kAltitude];
    }
  }
  // A lagging sensor's sample at t shows the state at t - latency.
  const double latency =
      options.accel_latency_s >= 0.0 ? options.accel_latency_s : log.axial_accel_facts.latency_s;
  std::vector<Sample>& samples = prepared.samples;
  for (int c = 0; c < kChannelCount; ++c) {
    const double lag = c == kAxialAccel ? latency : 0.0;
    for (const int i : rows[static_cast<std::size_t>(c)]) {
      const double ts = t[static_cast<std::size_t>(i)] - lag;
      if (ts >= t[i0] - kNodeMerge)
        samples.push_back({std::max(ts, t[i0]), c, static_cast<std::size_t>(i)});
    }
  }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const Sample& x, const Sample& y) { return x.t < y.t; });
  // Integration nodes: the window's start and every sample's time, those within kNodeMerge one.
  d.t = {t[i0]};
  for (const Sample& sm : samples)
    if (sm.t > d.t.back() + kNodeMerge) d.t.push_back(sm.t);
  if (have_attitude) {
    // The logged axis at each node, between the rows around it.
    std::size_t r = i0;
    for (const double tn : d.t) {
      while (r + 1 <= i1 && t[r + 1] <= tn) ++r;
      const Eigen::Vector3d a0 = AxisFromQuaternion((*log.q_WB)[r]);
      if (r + 1 > i1 || t[r] >= tn) {
        d.axis_W.push_back(a0);
      } else {
        const double w = (tn - t[r]) / (t[r + 1] - t[r]);
        d.axis_W.push_back(
            ((1.0 - w) * a0 + w * AxisFromQuaternion((*log.q_WB)[r + 1])).normalized());
      }
    }
  }
  for (std::size_t c = 0; c < kChannelCount; ++c)
    if (values[c] != nullptr) prepared.values[c] = *values[c];
  prepared.noise = noise;
  prepared.have_accel = !rows[kAxialAccel].empty();
  prepared.t_ign_guess = t_ign_guess;
  return prepared;
}

// The solve in three stages (see fit.hpp): the ignition alone on the early flight, then every
// fitted parameter, then again with each channel's sigma raised to its residual RMS. Returns the
// last solve's outcome with the iterations of all of them, and the sigmas of the last.
struct Solved {
  SolveOutcome outcome;
  int iterations = 0;
  std::array<double, kChannelCount> sigma{};
  double t_ign_prior = 0.0;
};

Solved SolveStages(PreparedFit& prepared, const FitOptions& options) {
  Problem& pb = prepared.pb;
  FitData& d = pb.data;
  const std::array<double, kChannelCount>& noise = prepared.noise;
  const double t_ign_guess = prepared.t_ign_guess;
  auto build_obs = [&](const std::array<double, kChannelCount>& sigma, double t_max) {
    prepared.BuildObservations(sigma, t_max);
  };
  Solved solved;
  int& iterations = solved.iterations;
  // Stage one: the ignition time (and a log's start speed) alone on the early flight.
  {
    pb.x0[kIgnition] = pb.x[kIgnition] = t_ign_guess;
    Problem align = pb;
    const double t_max = t_ign_guess + kAlignWindow;
    std::size_t k_end = 0;
    while (k_end + 1 < d.t.size() && d.t[k_end + 1] <= t_max) ++k_end;
    build_obs(noise, t_max);
    align.data.obs = d.obs;
    align.data.t.resize(k_end + 1);
    if (!align.data.axis_W.empty()) align.data.axis_W.resize(k_end + 1);
    align.free = {{kIgnition, true}, {kStartSpeed, d.in_flight}};
    // Least squares first, then the Huber loss, as in stage two (below).
    iterations += Solve(align, options.max_iterations, false).iterations;
    iterations += Solve(align, options.max_iterations).iterations;
    pb.x0[kIgnition] = pb.x[kIgnition] = align.x[kIgnition];
    pb.x[kStartSpeed] = align.x[kStartSpeed];
  }
  solved.t_ign_prior = pb.x0[kIgnition];

  pb.free = {{kCd, true},
             {kVe, true},
             {kScale, options.fit_thrust_scale},
             {kIgnition, options.fit_time_offset},
             {kAccelOffset, prepared.have_accel},
             {kAltitudeOffset, true},
             {kBaroPortCp, options.fit_baro_port},
             {kStartSpeed, d.in_flight}};
  // Stage two: every parameter with the high-frequency noise levels, first in plain least
  // squares, then under the Huber loss; stage three: with each channel's sigma raised to its
  // residual RMS where larger. At the priors most residuals lie in the Huber loss's linear tail,
  // where r' grows as sqrt|r| and each Gauss-Newton step goes only part of the way (15 to 30
  // iterations); least squares gets there in 3 or 4, and the robust solve then starts inside
  // its quadratic zone and finishes in 1 or 2.
  build_obs(noise, 1e300);
  iterations += Solve(pb, options.max_iterations, false).iterations;
  SolveOutcome outcome = Solve(pb, options.max_iterations);
  iterations += outcome.iterations;
  solved.sigma = ChannelSigmas(pb, noise, options.huber_k);
  build_obs(solved.sigma, 1e300);
  outcome = Solve(pb, options.max_iterations);
  iterations += outcome.iterations;
  solved.outcome = outcome;
  return solved;
}

// The report: residual summaries, the covariance and the parameters with their uncertainty,
// the apogees of the fitted and the prior model.
void Report(PreparedFit& prepared, const Solved& solved, const Vehicle& vehicle,
            const LoggedFlight& log, const FitOptions& options) {
  Problem& pb = prepared.pb;
  const FitData& d = pb.data;
  FitResult& res = prepared.res;
  const SolveOutcome& outcome = solved.outcome;
  SummariseResiduals(pb, log.time_s, prepared.noise, solved.sigma, res);

  // Covariance of the fitted parameters, priors included.
  std::vector<int> fitted;
  for (int i = 0; i < kParamCount; ++i)
    if (pb.free[static_cast<std::size_t>(i)]) fitted.push_back(i);
  const Eigen::MatrixXd cov = FittedCovariance(pb, fitted, res);

  ReportParameters(pb, vehicle, solved.t_ign_prior, fitted, cov, res);

  res.predicted_apogee_m = ModelApogee(d, ParamsOf(pb.x), pb.x[kStartSpeed]);
  res.prior_apogee_m = ModelApogee(d, ParamsOf(pb.x0), pb.x0[kStartSpeed]);
  res.prior_widths = fmt::format(
      "C_d +-{:g} %, v_e +-{:g} %, thrust scale +-{:g} % (one sigma, on the logarithm); "
      "ignition time +-{:g} s; accelerometer offset: the pad mean's standard error ({:g} mg "
      "without pad rows); pad altitude: the pad samples' standard error (the altitude noise "
      "without pad rows); static-port C_p (--fit-baro-port) 0 +-{:g}; start speed (a log "
      "starting in flight): the slope of its first samples, +-({:g} % + {:g} m/s)",
      100.0 * options.prior_cd_rel, 100.0 * options.prior_ve_rel, 100.0 * options.prior_scale_rel,
      options.prior_ignition_s, 1000.0 * kAccelOffsetPriorNoPad / kG0, options.prior_baro_port_cp,
      100.0 * kStartSpeedRel, kStartSpeedAbs);
  res.iterations = solved.iterations;
  res.converged = outcome.converged;
  res.termination = outcome.message;
  res.notes.insert(res.notes.end(), log.notes.begin(), log.notes.end());
}

}  // namespace

FitResult FitFlight(const Airframe& airframe, const LoggedFlight& log, const FitOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  const Vehicle vehicle = BuildVehicle(airframe);
  PreparedFit prepared = Prepare(vehicle, airframe, log, options);
  const Solved solved = SolveStages(prepared, options);
  Report(prepared, solved, vehicle, log, options);
  prepared.res.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return std::move(prepared.res);
}

}  // namespace tvc::tuner
