// The fit's Ceres problem and its solve in stages; see solve.hpp.
#include "solve.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <utility>

#include "noise.hpp"

namespace tvc::tuner::fit_detail {

namespace {

// Stage one aligns the ignition time on this much of the flight after the guess: drag (speed
// below about 60 m/s) and the propellant burnt (a fraction of the load) barely depend on C_d and
// v_e that early, so the alignment is nearly independent of them.
constexpr double kAlignWindow = 1.5;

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

// Why the model could not be evaluated, in the log's and the model's terms rather than the
// solver's: too few samples for the free parameters, a parameter driven outside any rocket's
// range, or the first log time at which the point-mass flight is no longer finite.
std::string Diagnose(const Problem& pb) {
  const FitData& d = pb.data;
  const std::size_t free = pb.free.count();
  if (d.obs.size() < 2 * free) {
    return fmt::format(
        "only {} logged samples in the fit window for {} free parameters (a log "
        "cut short, or a window that misses the flight?)",
        d.obs.size(), free);
  }
  const TranslationalParams<double> prm = ParamsOf(pb.x);
  if (!(prm.cd > 0.01 && prm.cd < 20.0)) {
    return fmt::format(
        "C_d reached {:.4g}, outside any rocket's (0.01, 20): the log's "
        "speed and altitude disagree with the motor's thrust (the wrong motor, "
        "or altitude in feet read as metres?)",
        prm.cd);
  }
  if (!(prm.exhaust_velocity > 100.0 && prm.exhaust_velocity < 10000.0)) {
    return fmt::format(
        "the exhaust velocity reached {:.4g} m/s, outside any motor's (100, "
        "10000): the log's climb disagrees with the motor's impulse and mass (the "
        "wrong motor or rocket mass?)",
        prm.exhaust_velocity);
  }
  // The model's own values along the log: the first that is not finite, and its time.
  TrajectoryResidual f(&d, false);
  std::vector<double> r(d.obs.size());
  std::array<const double*, kParamCount> xp{};
  for (std::size_t i = 0; i < kParamCount; ++i) xp[i] = &pb.x[i];
  const bool finite_flight = f(xp.data(), r.data());
  for (std::size_t j = 0; j < r.size(); ++j) {
    if (!finite_flight || !std::isfinite(r[j])) {
      const double at = finite_flight ? d.t[static_cast<std::size_t>(d.obs[j].node)] : d.t.back();
      return fmt::format(
          "the model's flight is not finite {} t = {:.3f} s of the log (C_d {:.4g}, "
          "exhaust velocity {:.4g} m/s, ignition at {:.3f} s)",
          finite_flight ? "at" : "by", at, prm.cd, prm.exhaust_velocity, prm.ignition_time);
    }
  }
  return fmt::format(
      "the model's sensitivities are not finite at C_d {:.4g}, exhaust velocity "
      "{:.4g} m/s: the airframe flies far from the logged flight (its mass, "
      "motor and C_d against the log's)",
      prm.cd, prm.exhaust_velocity);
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
  if (summary.termination_type == ceres::FAILURE) {
    throw std::runtime_error("fit: " + Diagnose(pb) + " (the solver: " + summary.message + ")");
  }
  return out;
}

}  // namespace

std::vector<double> RawResiduals(const Problem& pb) {
  TrajectoryResidual f(&pb.data, false);
  std::vector<double> r(pb.data.obs.size());
  std::array<const double*, kParamCount> xp{};
  for (std::size_t i = 0; i < kParamCount; ++i) xp[i] = &pb.x[i];
  if (!f(xp.data(), r.data())) {
    throw std::runtime_error("fit: " + Diagnose(pb));
  }
  for (std::size_t j = 0; j < r.size(); ++j) r[j] /= pb.data.obs[j].weight;
  return r;
}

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

}  // namespace tvc::tuner::fit_detail
