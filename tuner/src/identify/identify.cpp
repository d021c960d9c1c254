// IdentifyFlight: Prepare, SolveStages, then the parameters with their sigmas (identify.hpp).
#include "tvc/tuner/identify/identify.hpp"

#include <Eigen/Core>
#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bench.hpp"
#include "prepare.hpp"
#include "solve.hpp"
#include "tvc/core/math.hpp"
#include "tvc/tuner/base/residual_stats.hpp"

namespace tvc::tuner {

using namespace identify_detail;

namespace {

// A fit whose servo or effectiveness ends this far from anything a gimbal does ran away.
constexpr double kLeastScale = 0.2, kMostScale = 5.0;

std::string Figure(double x) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3g", x);
  return b;
}

// The covariance's index of global parameter g and of axis a's parameter i.
int GlobalIndex(int g) { return g; }
int AxisIndex(int a, int i) { return kGlobalCount + a * kPerAxisCount + i; }

constexpr int kCovSize = kGlobalCount + kAxes * kPerAxisCount;

Eigen::VectorXd Flatten(const Parameters& x) {
  Eigen::VectorXd v(kCovSize);
  for (int g = 0; g < kGlobalCount; ++g) v[GlobalIndex(g)] = x.global[static_cast<std::size_t>(g)];
  for (int a = 0; a < kAxes; ++a)
    for (int i = 0; i < kPerAxisCount; ++i)
      v[AxisIndex(a, i)] = x.axis[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)];
  return v;
}

// The profile's parameters at delay D (linear between its points, held beyond its ends).
Eigen::VectorXd ProfileAt(const Profile& pr, double delay) {
  if (delay <= pr.delay.front()) return Flatten(pr.x.front());
  if (delay >= pr.delay.back()) return Flatten(pr.x.back());
  std::size_t i = 0;
  while (pr.delay[i + 1] < delay) ++i;
  const double w = (delay - pr.delay[i]) / (pr.delay[i + 1] - pr.delay[i]);
  return (1.0 - w) * Flatten(pr.x[i]) + w * Flatten(pr.x[i + 1]);
}

// Where the profile's cost has risen by 1/2 (a chi-square of 1) on one side of its optimum;
// `open`: it never did within the profile.
double ProfileCrossing(const Profile& pr, int dir, bool& open) {
  const double c0 = pr.cost[pr.best];
  auto i = static_cast<std::ptrdiff_t>(pr.best);
  const auto n = static_cast<std::ptrdiff_t>(pr.delay.size());
  while (true) {
    const std::ptrdiff_t j = i + dir;
    if (j < 0 || j >= n) {
      open = true;
      return pr.delay[static_cast<std::size_t>(i)];
    }
    const double cj = pr.cost[static_cast<std::size_t>(j)] - c0;
    if (cj >= 0.5) {
      const double ci = std::max(0.0, pr.cost[static_cast<std::size_t>(i)] - c0);
      const double w = (0.5 - ci) / (cj - ci);
      return pr.delay[static_cast<std::size_t>(i)] +
             w * (pr.delay[static_cast<std::size_t>(j)] - pr.delay[static_cast<std::size_t>(i)]);
    }
    i = j;
  }
}

// The covariance of the parameters: the robust (cluster sandwich) one, widened along the ridge
// the other parameters follow as the delay moves (the profile's slope g, 1 at the delay) by the
// part of the profile's width (its 1/2 rise in cost on both sides) the local curvature misses,
// at the robust scale: cov = robust + max(0, sigma_prof^2 - naive_DD) (robust_DD / naive_DD)
// g g^T.
Eigen::MatrixXd ProfiledCovariance(const Eigen::MatrixXd& naive, const Eigen::MatrixXd& robust,
                                   const Profile& pr, bool& delay_open) {
  bool open_lo = false, open_hi = false;
  const double lo = ProfileCrossing(pr, -1, open_lo);
  const double hi = ProfileCrossing(pr, 1, open_hi);
  delay_open = open_lo || open_hi;
  const double sigma_prof = std::max(0.5 * (hi - lo), 1e-6);
  const double d0 = pr.delay[pr.best];
  Eigen::VectorXd g =
      (ProfileAt(pr, d0 + sigma_prof) - ProfileAt(pr, d0 - sigma_prof)) / (2.0 * sigma_prof);
  g[GlobalIndex(kDelay)] = 1.0;
  const int D = GlobalIndex(kDelay);
  const double extra = std::max(0.0, sigma_prof * sigma_prof - naive(D, D)) *
                       (naive(D, D) > 0.0 ? robust(D, D) / naive(D, D) : 1.0);
  return robust + extra * g * g.transpose();
}

void ReportParameters(const Prepared& p, const Eigen::MatrixXd& cov, bool cov_ok, bool delay_open,
                      IdentifyResult& res) {
  const Problem& pb = p.pb;
  const Parameters& x = pb.x;
  const Priors& pr = pb.prior;
  auto sd = [&](int i) { return cov_ok ? std::sqrt(std::max(0.0, cov(i, i))) : NAN; };
  auto log_param = [&](const char* name, const char* unit, int g, double unit_scale) {
    IdentifiedParameter q;
    q.name = name;
    q.unit = unit;
    q.value = std::exp(x.global[static_cast<std::size_t>(g)]) * unit_scale;
    q.sigma = q.value * sd(GlobalIndex(g));
    q.prior = std::exp(pr.centre.global[static_cast<std::size_t>(g)]) * unit_scale;
    q.prior_sigma = q.prior * pr.global_w[static_cast<std::size_t>(g)];
    q.identifiable = cov_ok && sd(GlobalIndex(g)) < 0.5 * pr.global_w[static_cast<std::size_t>(g)];
    res.parameters.push_back(q);
  };
  log_param("servo_time_constant_s", "s", kLnTau, 1.0);
  log_param("servo_rate_dps", "deg/s", kLnRate, kRadToDeg);
  // The rate limit is fitted (a log whose commands drive the servo at its rate moves it), but a
  // controlled flight does not identify it: on the calibration's 100 flights
  // (docs/commands/identify.md) its error was 12 deg/s on average, against the prior's 27 deg/s,
  // and of the 42 flights whose sigma looked small (under 15 deg/s) 8 had the truth outside 2
  // sigma (the smoothed limit takes up the unmodelled servo's share). Flagged, and left out of
  // --write-scenario.
  res.parameters.back().identifiable = false;
  const double s_delay = sd(GlobalIndex(kDelay));
  // The delay has no prior: identifiable when its profile closes on both sides within the range
  // and its sigma is under a control tick. The IMU latency's sigma adds the loop part's own
  // uncertainty: the servo frame's phase against the loop (uniform over a frame).
  const bool delay_ok = cov_ok && !delay_open && s_delay < 1.0 / res.control_rate_hz;
  const double s_latency = std::hypot(s_delay, res.loop_delay_sigma_s);
  // The model's delay runs from a row to its command's latch; the whole delay adds the command's
  // hold over the tick (half a tick, on average).
  const double delay_total = x.global[kDelay] + 0.5 / res.control_rate_hz;
  res.parameters.push_back(
      {"delay_total_s", "s", delay_total, s_delay, 0.0, 0.0, true, delay_ok, false});
  res.parameters.push_back({"imu_latency_s", "s", delay_total - res.loop_delay_s, s_latency, 0.0,
                            0.0, true, delay_ok, false});
  res.parameters.push_back(
      {"loop_delay_s", "s", res.loop_delay_s, 0.0, res.loop_delay_s, 0.0, false, false, false});
  log_param("control_effectiveness_scale", "", kLnScale, 1.0);
  {
    // The play: the servo's deadband and the linkage's backlash, each and in all.
    const int d = GlobalIndex(kPlay), b = GlobalIndex(kBacklash);
    const double s_dead = sd(d), s_back = sd(b);
    const double s_play =
        cov_ok ? std::sqrt(std::max(0.0, cov(d, d) + cov(b, b) + 2.0 * cov(d, b))) : NAN;
    const double w_play = std::hypot(pr.global_w[kPlay], pr.global_w[kBacklash]);
    res.parameters.push_back(
        {"servo_play_deg", "deg", (x.global[kPlay] + x.global[kBacklash]) * kRadToDeg,
         s_play * kRadToDeg, (pr.centre.global[kPlay] + pr.centre.global[kBacklash]) * kRadToDeg,
         w_play * kRadToDeg, true, cov_ok && s_play < 0.5 * w_play, false});
    res.parameters.push_back({"servo_deadband_deg", "deg", x.global[kPlay] * kRadToDeg,
                              s_dead * kRadToDeg, pr.centre.global[kPlay] * kRadToDeg,
                              pr.global_w[kPlay] * kRadToDeg, true,
                              cov_ok && s_dead < 0.5 * pr.global_w[kPlay], false});
    res.parameters.push_back({"linkage_backlash_deg", "deg", x.global[kBacklash] * kRadToDeg,
                              s_back * kRadToDeg, pr.centre.global[kBacklash] * kRadToDeg,
                              pr.global_w[kBacklash] * kRadToDeg, true,
                              cov_ok && s_back < 0.5 * pr.global_w[kBacklash], false});
  }
  const char* axis_names[kAxes] = {"x", "y"};
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    const double s0 = sd(AxisIndex(a, kZero));
    res.parameters.push_back(
        {std::string("gimbal_zero_") + axis_names[a] + "_deg", "deg", x.axis[ua][kZero] * kRadToDeg,
         std::hypot(s0 * kRadToDeg, res.zero_floor_deg), 0.0, pr.axis_w[ua][kZero] * kRadToDeg,
         true, cov_ok && s0 < 0.5 * pr.axis_w[ua][kZero], false});
  }
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    res.parameters.push_back({std::string("gyro_bias_") + axis_names[a] + "_radps", "rad/s",
                              x.axis[ua][kBias], sd(AxisIndex(a, kBias)), pr.centre.axis[ua][kBias],
                              pr.axis_w[ua][kBias], true, cov_ok, true});
  }
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    res.parameters.push_back({std::string("incidence_offset_") + axis_names[a] + "_deg", "deg",
                              x.axis[ua][kIncidence] * kRadToDeg,
                              sd(AxisIndex(a, kIncidence)) * kRadToDeg, 0.0,
                              pr.axis_w[ua][kIncidence] * kRadToDeg, true, cov_ok, true});
  }
  const char* wind_names[2] = {"wind_x_mps", "wind_y_mps"};
  for (int i = 0; i < 2; ++i) {
    const int g = kWindX + i;
    res.parameters.push_back({wind_names[i], "m/s", x.global[static_cast<std::size_t>(g)],
                              sd(GlobalIndex(g)), 0.0, pr.global_w[static_cast<std::size_t>(g)],
                              true, cov_ok, true});
  }
  // The correlation of the fitted parameters (global, then per axis).
  const char* global_names[kGlobalCount] = {
      "servo_time_constant_s", "servo_rate_dps", "delay_total_s", "control_effectiveness_scale",
      "servo_deadband_deg",    "wind_x_mps",     "wind_y_mps",    "linkage_backlash_deg"};
  const char* axis_param[kPerAxisCount] = {"gimbal_zero_", "gyro_bias_", "incidence_offset_"};
  for (int g = 0; g < kGlobalCount; ++g) res.correlation_names.emplace_back(global_names[g]);
  for (int a = 0; a < kAxes; ++a)
    for (int i = 0; i < kPerAxisCount; ++i)
      res.correlation_names.push_back(std::string(axis_param[i]) + axis_names[a]);
  if (!cov_ok) return;
  for (int i = 0; i < cov.rows(); ++i) {
    std::vector<double> row;
    for (int j = 0; j < cov.cols(); ++j) {
      const double den = std::sqrt(cov(i, i) * cov(j, j));
      row.push_back(den > 0.0 ? cov(i, j) / den : (i == j ? 1.0 : 0.0));
    }
    res.correlation.push_back(row);
  }
}

}  // namespace

const IdentifiedParameter& IdentifyResult::Get(const std::string& name) const {
  for (const IdentifiedParameter& p : parameters)
    if (p.name == name) return p;
  throw std::out_of_range("no identified parameter '" + name + "'");
}

IdentifyResult IdentifyFlight(const Airframe& airframe, const LoggedFlight& log,
                              const IdentifyOptions& options) {
  if (!log.bench_row.empty()) return IdentifyBench(airframe, log, options);
  const auto t0 = std::chrono::steady_clock::now();
  Prepared p = Prepare(airframe, log, options);
  const Solved solved = SolveStages(p, options);
  Problem& pb = p.pb;
  IdentifyResult& res = p.res;
  res.iterations = solved.iterations;
  res.converged = solved.converged;

  Eigen::MatrixXd naive, robust;
  res.covariance_ok = ParameterCovariances(pb, naive, robust);
  if (!res.covariance_ok)
    res.notes.push_back("covariance rank deficient: no parameter is identifiable as posed");
  bool delay_open = false;
  const Eigen::MatrixXd cov = res.covariance_ok
                                  ? ProfiledCovariance(naive, robust, solved.profile, delay_open)
                                  : Eigen::MatrixXd::Zero(kCovSize, kCovSize);
  if (delay_open)
    res.notes.push_back("the delay's profile does not close within 0-" +
                        Figure(options.max_delay_s + 0.02) +
                        " s: the log does not tell the delay from the servo's lag");
  ReportParameters(p, cov, res.covariance_ok, delay_open, res);

  const char* axis_names[kAxes] = {"x", "y"};
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    const std::vector<double> r = RawResiduals(pb, a);
    double sq = 0.0;
    for (double e : r) sq += e * e;
    IdentifyAxis ax;
    ax.name = axis_names[a];
    ax.samples = static_cast<int>(r.size());
    ax.noise_sigma = p.noise[ua];
    ax.sigma = pb.sigma[ua];
    ax.rms = std::sqrt(sq / static_cast<double>(r.size()));
    ax.lag_one_correlation = LagOneCorrelation(r);
    ax.command_rms_deg = p.command_rms[ua] * kRadToDeg;
    res.axes.push_back(ax);
  }

  // A fit that ran away: the servo at a bound, an effectiveness no gimbal has, a delay at the
  // scan's end.
  const double tau = res.Get("servo_time_constant_s").value;
  const double scale = res.Get("control_effectiveness_scale").value;
  const double delay = res.Get("delay_total_s").value;
  std::string why;
  if (!(tau > 1.01e-3 && tau < 0.99)) why = "servo time constant " + Figure(tau) + " s";
  if (!(scale > kLeastScale && scale < kMostScale))
    why = "control effectiveness scale " + Figure(scale);
  if (!(delay < options.max_delay_s + 0.02)) why = "delay " + Figure(delay) + " s";
  if (!why.empty()) {
    throw std::runtime_error(log.source + ": the identification ran away (" + why +
                             "): the model does not describe this log");
  }
  for (const IdentifyAxis& ax : res.axes) {
    if (ax.rms > 3.0 * ax.noise_sigma)
      res.notes.push_back("axis " + ax.name + " residual " + Figure(ax.rms) + " rad/s RMS is " +
                          Figure(ax.rms / ax.noise_sigma) +
                          " times the gyro's noise: the model does not describe this flight "
                          "fully (deadband, backlash, turbulence); the sigmas carry it");
  }
  res.notes.push_back(
      "servo rate limit not identifiable from a flight log (the commands moved at "
      "most " +
      Figure(res.command_rate_max_dps) +
      " deg/s row to row; the value stays near the airframe's, its prior)");
  res.notes.insert(res.notes.end(), log.notes.begin(), log.notes.end());
  res.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace tvc::tuner
