// IdentifyBench: the servo's lag, rate limit, play, delay and the ring's tilt at zero from a
// bench log (bench.hpp), by output error with Ceres on the gyro and the accelerometer together.
#include "bench.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "model.hpp"
#include "tvc/core/math.hpp"
#include "tvc/tuner/base/residual_stats.hpp"

namespace tvc::tuner::identify_detail {

namespace {

// Global: ln tau, ln R, D, play. Per axis: zero (rad), linkage gain, gyro bias (rad/s).
enum BenchGlobal : int { kBLnTau = 0, kBLnRate, kBDelay, kBPlay, kBGlobalCount };
enum BenchAxis : int { kBZero = 0, kBGain, kBBias, kBAxisCount };
constexpr int kBCov = kBGlobalCount + kAxes * kBAxisCount;

// The least movement identifiable from: the command's RMS about its mean at the servo's
// resolution (the default airframe's 0.05 deg), on the more active axis.
constexpr double kLeastActivityRad = 0.05 * kDegToRad;
constexpr double kLeastBenchS = 1.0;
constexpr double kGapTicks = 3.0;
// BenchPriors (one sigma) the flight's identification has no counterpart for.
constexpr double kPriorGain = 0.2;                          // the linkage's gain about 1
constexpr double kPriorGyroBias = 1.0 * kDegToRad;          // BNO055 zero-rate offset
constexpr double kGyroFloor = (kDegToRad / 16.0) / 3.4641;  // 1/16 deg/s over sqrt(12)
constexpr double kTiltFloor = 0.01 / kG0 / 3.4641;          // 0.01 m/s^2 over sqrt(12), as an angle

// One servo step of length h toward u: the exact first-order lag (alpha = 1 - exp(-h / tau)), its
// change limited to R h smoothly but sharply: change (1 + (change / limit)^16)^(-1/16), within 5 %
// of the hard clip at the knee (a tanh's 24 % would read a slower servo as a faster one with a
// higher rate limit on a step that reaches it).
template <class T>
void SharpServoStep(T& servo, const T& u, const T& alpha, const T& rate, double h) {
  using std::pow;
  const T change = (u - servo) * alpha;
  const T limit = rate * h;
  // Far past the knee the clip itself (the formula's 4^-16 from it; its power would overflow).
  if (Scalar(change) > 4.0 * Scalar(limit)) {
    servo += limit;
    return;
  }
  if (Scalar(change) < -4.0 * Scalar(limit)) {
    servo -= limit;
    return;
  }
  T r = change / limit;
  r = r * r;  // ^2
  r = r * r;  // ^4
  r = r * r;  // ^8
  r = r * r;  // ^16
  servo += change * pow(T(1.0) + r, -1.0 / 16.0);
}

struct BenchData {
  IdData d;  // t, the commands (axis[a].command), the gyro (axis[a].gyro)
  std::array<std::vector<double>, kAxes> tilt;
  std::vector<Segment> segments;
  std::array<double, kAxes> sigma_gyro{}, sigma_tilt{};
};

struct BenchParams {
  std::array<double, kBGlobalCount> g{};
  std::array<std::array<double, kBAxisCount>, kAxes> a{};
};

// Axis a's residuals: per row of every segment, the gyro's then the tilt's, over their sigmas.
struct AxisCost {
  const BenchData* b;
  int a;
  template <class T>
  bool operator()(const T* g, const T* p, T* out) const {
    using std::exp;
    const IdData& d = b->d;
    const AxisData& ax = d.axis[static_cast<std::size_t>(a)];
    const auto ua = static_cast<std::size_t>(a);
    const T tau = exp(g[kBLnTau]);
    const T rate = exp(g[kBLnRate]);
    const T delay = g[kBDelay];
    const T play = g[kBPlay];
    const double h = d.substep_s;
    const T alpha = T(1.0) - exp(-T(h) / tau);
    std::size_t r = 0;
    for (const Segment& s : b->segments) {
      const auto first = static_cast<std::size_t>(s.first);
      T set = CommandAt(d, ax, T(d.t[first]) - delay);
      T servo = set;
      T before = servo;
      for (auto k = first; k <= static_cast<std::size_t>(s.last); ++k) {
        if (k > first) {
          const double t0 = d.t[k - 1], t1 = d.t[k];
          const int steps = std::max(1, static_cast<int>(std::ceil((t1 - t0) / h - 1e-9)));
          const double hk = (t1 - t0) / steps;
          const T alpha_k = hk == h ? alpha : T(1.0) - exp(-T(hk) / tau);
          for (int j = 1; j <= steps; ++j) {
            PlayStep(CommandAt(d, ax, T(t0 + (j - 0.5) * hk) - delay), play, set);
            before = servo;
            SharpServoStep(servo, set, alpha_k, rate, hk);
          }
          out[r++] =
              (ax.gyro[k] - (p[kBGain] * (servo - before) / hk + p[kBBias])) / b->sigma_gyro[ua];
        } else {
          out[r++] = (ax.gyro[k] - p[kBBias]) / b->sigma_gyro[ua];
        }
        out[r++] = (b->tilt[ua][k] - (p[kBGain] * servo + p[kBZero])) / b->sigma_tilt[ua];
      }
    }
    return true;
  }
};

struct PriorCost {
  int index;
  double centre, width;
  template <class T>
  bool operator()(const T* x, T* out) const {
    out[0] = (x[index] - centre) / width;
    return true;
  }
};

int RowCount(const BenchData& b) {
  int n = 0;
  for (const Segment& s : b.segments) n += s.last - s.first + 1;
  return n;
}

struct BenchPriors {
  BenchParams centre, width;  // width 0: none
};

// The bench's least-squares problem at x: both axes' residuals and the priors (a prior of width
// 0 left out).
void BuildProblem(const BenchData& b, const BenchPriors& pr, BenchParams& x,
                  ceres::Problem& problem) {
  const int n = RowCount(b);
  for (int a = 0; a < kAxes; ++a) {
    auto* cost =
        new ceres::AutoDiffCostFunction<AxisCost, ceres::DYNAMIC, kBGlobalCount, kBAxisCount>(
            new AxisCost{&b, a}, 2 * n);
    problem.AddResidualBlock(cost, nullptr, x.g.data(), x.a[static_cast<std::size_t>(a)].data());
  }
  for (int i = 0; i < kBGlobalCount; ++i) {
    const double w = pr.width.g[static_cast<std::size_t>(i)];
    if (w <= 0.0) continue;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 1, kBGlobalCount>(
                                 new PriorCost{i, pr.centre.g[static_cast<std::size_t>(i)], w}),
                             nullptr, x.g.data());
  }
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    for (int i = 0; i < kBAxisCount; ++i) {
      const double w = pr.width.a[ua][static_cast<std::size_t>(i)];
      if (w <= 0.0) continue;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<PriorCost, 1, kBAxisCount>(
              new PriorCost{i, pr.centre.a[ua][static_cast<std::size_t>(i)], w}),
          nullptr, x.a[ua].data());
    }
  }
}

// One solve from x (in place); the delay held when !delay_free. Returns the final cost.
double Solve(const BenchData& b, const BenchPriors& pr, BenchParams& x, bool delay_free,
             double max_delay, int* iterations, bool* converged) {
  ceres::Problem problem;
  BuildProblem(b, pr, x, problem);
  problem.SetParameterLowerBound(x.g.data(), kBLnTau, std::log(1e-3));
  problem.SetParameterUpperBound(x.g.data(), kBLnTau, std::log(1.0));
  problem.SetParameterLowerBound(x.g.data(), kBDelay, 0.0);
  problem.SetParameterUpperBound(x.g.data(), kBDelay, max_delay);
  problem.SetParameterLowerBound(x.g.data(), kBPlay, 0.0);
  if (!delay_free) {
    problem.SetManifold(x.g.data(), new ceres::SubsetManifold(kBGlobalCount, {kBDelay}));
  }
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 100;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  if (iterations) *iterations += static_cast<int>(summary.iterations.size());
  if (converged) *converged = summary.termination_type == ceres::CONVERGENCE;
  return summary.final_cost;
}

// The residuals (raw units) of axis a's gyro (channel 0) or tilt (1) at x.
std::vector<double> Residuals(const BenchData& b, const BenchParams& x, int a, int channel) {
  const int n = RowCount(b);
  std::vector<double> r(static_cast<std::size_t>(2 * n));
  AxisCost{&b, a}(x.g.data(), x.a[static_cast<std::size_t>(a)].data(), r.data());
  std::vector<double> out;
  const auto ua = static_cast<std::size_t>(a);
  const double s = channel == 0 ? b.sigma_gyro[ua] : b.sigma_tilt[ua];
  for (std::size_t i = static_cast<std::size_t>(channel); i < r.size(); i += 2)
    out.push_back(r[i] * s);
  return out;
}

// The covariance of the parameters (kBCov, global then per axis): the cluster sandwich
// H^-1 (sum_c s_c s_c^T + P) H^-1, H = J^T J with the priors' information P, each hold of the
// sequence (the rows between two changes of the command, both axes) a cluster with its score
// s_c = J_c^T r_c, scaled by G / (G - 1): the residuals within a hold are correlated (the read
// jitter on a moving servo, the frame's phase, the unmodelled resolution and backlash), which
// the plain inverse of J^T J does not see. False when H is singular.
bool Covariance(const BenchData& b, const BenchPriors& pr, BenchParams& x, Eigen::MatrixXd& cov) {
  ceres::Problem problem;
  BuildProblem(b, pr, x, problem);
  const int n = RowCount(b);
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {x.g.data(), x.a[0].data(), x.a[1].data()};
  std::vector<double> r;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(eo, nullptr, &r, nullptr, &crs)) return false;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[static_cast<std::size_t>(i)];
         k < crs.rows[static_cast<std::size_t>(i) + 1]; ++k)
      J(i, crs.cols[static_cast<std::size_t>(k)]) = crs.values[static_cast<std::size_t>(k)];
  const Eigen::Map<const Eigen::VectorXd> res(r.data(), static_cast<Eigen::Index>(r.size()));
  // The hold of each data row (the rows in segment order, as AxisCost writes them).
  std::vector<int> hold;
  int h = -1;
  for (const Segment& s : b.segments) {
    ++h;
    for (int k = s.first; k <= s.last; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      if (k > s.first && (b.d.axis[0].command[uk] != b.d.axis[0].command[uk - 1] ||
                          b.d.axis[1].command[uk] != b.d.axis[1].command[uk - 1]))
        ++h;
      hold.push_back(h);
    }
  }
  const int holds = h + 1;
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(holds, kBCov);
  const Eigen::Index data_rows = 2 * static_cast<Eigen::Index>(kAxes) * n;
  for (Eigen::Index i = 0; i < data_rows; ++i) {
    const Eigen::Index within = i % (2 * n);
    scores.row(hold[static_cast<std::size_t>(within / 2)]) += res[i] * J.row(i);
  }
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::MatrixXd Jp = J.bottomRows(J.rows() - data_rows);
  Eigen::MatrixXd meat = scores.transpose() * scores;
  if (holds > 1) meat *= static_cast<double>(holds) / (holds - 1);
  meat += Jp.transpose() * Jp;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(H);
  if (!lu.isInvertible()) return false;
  const Eigen::MatrixXd Hi = lu.inverse();
  cov = Hi * meat * Hi;
  return cov.allFinite();
}

double Rms(const std::vector<double>& r) {
  double sq = 0.0;
  for (double e : r) sq += e * e;
  return r.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(r.size()));
}

std::string Figure(double x) { return fmt::format("{:.3g}", x); }

[[noreturn]] void Fail(const LoggedFlight& log, const std::string& what) {
  throw std::runtime_error(log.source + ": " + what);
}

}  // namespace

IdentifyResult IdentifyBench(const Airframe& airframe, const LoggedFlight& log,
                             const IdentifyOptions& opt) {
  const auto clock0 = std::chrono::steady_clock::now();
  std::string missing;
  if (!log.gyro_radps) missing += " gyro_x_radps..gyro_z_radps";
  if (!log.accel_mps2) missing += " accel_x_mps2..accel_z_mps2";
  if (!log.gimbal_cmd_rad) missing += " gimbal_x_rad, gimbal_y_rad";
  if (!missing.empty()) Fail(log, "the bench log lacks the columns identify needs:" + missing);
  IdentifyResult res;
  res.source = log.source;
  BenchData b;
  IdData& d = b.d;
  const std::size_t n = log.time_s.size();
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < n; ++i)
    if (log.bench_row[i] && log.state[i] == "INITIAL") rows.push_back(i);
  if (rows.size() < 3) Fail(log, "the bench log holds no bench rows (between '# bench' lines)");
  // The tick from the rows' spacing (median).
  std::vector<double> dt;
  for (std::size_t j = 1; j < rows.size(); ++j)
    dt.push_back(log.time_s[rows[j]] - log.time_s[rows[j - 1]]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double tick = dt[dt.size() / 2];
  res.control_rate_hz = 1.0 / tick;
  d.substep_s = 0.1 * tick;  // the servo's steps (the rate limit acts on each)
  int start = 0;
  double span = 0.0;
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const std::size_t i = rows[j];
    const bool gap = j > 0 && (rows[j] != rows[j - 1] + 1 ||
                               log.time_s[i] - log.time_s[rows[j - 1]] > kGapTicks * tick);
    if (gap) {
      if (static_cast<int>(j) - 1 > start) b.segments.push_back({start, static_cast<int>(j) - 1});
      span += d.t.back() - d.t[static_cast<std::size_t>(start)];
      start = static_cast<int>(j);
    }
    d.t.push_back(log.time_s[i]);
    const auto& acc = (*log.accel_mps2)[i];
    const std::array<double, kAxes> tilt = {std::atan2(acc[1], std::hypot(acc[0], acc[2])),
                                            std::atan2(-acc[0], acc[2])};
    for (int a = 0; a < kAxes; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      d.axis[ua].command.push_back((*log.gimbal_cmd_rad)[i][ua]);
      d.axis[ua].gyro.push_back((*log.gyro_radps)[i][ua]);
      b.tilt[ua].push_back(tilt[ua]);
    }
  }
  if (static_cast<int>(rows.size()) - 1 > start)
    b.segments.push_back({start, static_cast<int>(rows.size()) - 1});
  span += d.t.back() - d.t[static_cast<std::size_t>(start)];
  res.segments = static_cast<int>(b.segments.size());
  res.t_start_s = d.t.front();
  res.t_end_s = d.t.back();
  if (span < kLeastBenchS)
    Fail(log, "the bench rows last " + Figure(span) + " s, under the " + Figure(kLeastBenchS) +
                  " s identify needs");
  for (const double v : d.t)
    if (!std::isfinite(v)) Fail(log, "a bench row's time is not finite");

  // Activity, noise.
  std::vector<int> idx(d.t.size());
  for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = static_cast<int>(k);
  double activity = 0.0;
  std::array<double, kAxes> command_rms{};
  double step_max = 0.0;  // the largest command change from one row to the next, rad
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    const std::vector<double>& c = d.axis[ua].command;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (!std::isfinite(c[k]) || !std::isfinite(d.axis[ua].gyro[k]) ||
          !std::isfinite(b.tilt[ua][k]))
        Fail(log, "a bench row (time " + Figure(d.t[k]) + " s) holds a value that is not finite");
    }
    double mean = 0.0;
    for (double v : c) mean += v;
    mean /= static_cast<double>(c.size());
    double sq = 0.0;
    for (double v : c) sq += (v - mean) * (v - mean);
    command_rms[ua] = std::sqrt(sq / static_cast<double>(c.size()));
    activity = std::max(activity, command_rms[ua]);
    for (std::size_t k = 1; k < c.size(); ++k) {
      step_max = std::max(step_max, std::abs(c[k] - c[k - 1]));
      res.command_rate_max_dps = std::max(
          res.command_rate_max_dps, std::abs(c[k] - c[k - 1]) / (d.t[k] - d.t[k - 1]) * kRadToDeg);
    }
    b.sigma_gyro[ua] = std::max({HighFrequencySigma(d.t, d.axis[ua].gyro, idx),
                                 ResolutionSigma(d.axis[ua].gyro, idx), kGyroFloor});
    b.sigma_tilt[ua] = std::max(
        {HighFrequencySigma(d.t, b.tilt[ua], idx), ResolutionSigma(b.tilt[ua], idx), kTiltFloor});
  }
  if (!(activity >= kLeastActivityRad)) {
    Fail(log, "no movement to identify from: the bench's gimbal command varies by " +
                  Figure(activity * kRadToDeg) + " deg RMS (" +
                  Figure(kLeastActivityRad * kRadToDeg) +
                  " deg at least; run the console's 'step' with the log recording)");
  }
  const std::array<double, kAxes> noise_gyro = b.sigma_gyro, noise_tilt = b.sigma_tilt;

  // The loop's part of the delay, as for a flight (prepare.cpp).
  res.loop_delay_s = 0.5 * tick + 0.5 / airframe.gimbal.update_hz;
  res.loop_delay_sigma_s = 1.0 / (airframe.gimbal.update_hz * std::sqrt(12.0));
  res.zero_floor_deg = airframe.gimbal.resolution_deg / std::sqrt(12.0);

  // BenchPriors and the start: the airframe's servo; the ring's tilt and the gyro's bias from the
  // first rows (the gimbal at rest at the sequence's start).
  BenchPriors pr;
  const double tau0 =
      airframe.gimbal.time_constant_s > 0.0 ? airframe.gimbal.time_constant_s : 0.02;
  pr.centre.g = {std::log(tau0), std::log(airframe.gimbal.rate_limit_dps * kDegToRad), 0.0,
                 airframe.gimbal.deadband_deg * kDegToRad};
  pr.width.g = {opt.prior_tau_rel, opt.prior_rate_rel, 0.0, opt.prior_play_deg * kDegToRad};
  const std::size_t rest = std::min<std::size_t>(20, d.t.size());
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    pr.centre.a[ua] = {0.0, 1.0, 0.0};
    pr.width.a[ua] = {opt.prior_zero_deg * kDegToRad, kPriorGain, kPriorGyroBias};
  }
  BenchParams x;
  x.g = pr.centre.g;
  x.a = pr.centre.a;
  // The start of the play, the gains and the zeros from the holds' settled tilts: per axis,
  // tilt = k c - (k p / 2) s + z with s the sign of the step into the hold (the play element's
  // side), least squares over the holds' last halves. The play element's derivative vanishes
  // inside its band, so a start far from it stays there.
  {
    std::array<Eigen::Matrix3d, kAxes> ata{};
    std::array<Eigen::Vector3d, kAxes> atb{};
    for (int a = 0; a < kAxes; ++a) {
      ata[static_cast<std::size_t>(a)].setZero();
      atb[static_cast<std::size_t>(a)].setZero();
    }
    for (const Segment& s : b.segments) {
      for (int a = 0; a < kAxes; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        const std::vector<double>& c = d.axis[ua].command;
        int k0 = s.first;
        double side = 0.0;
        for (int k = s.first + 1; k <= s.last + 1; ++k) {
          const auto uk = static_cast<std::size_t>(k);
          if (k <= s.last && c[uk] == c[uk - 1]) continue;
          // Hold [k0, k - 1]: its last half, when it lasted a few time constants.
          if (d.t[uk - 1] - d.t[static_cast<std::size_t>(k0)] >= 10.0 * tau0 && side != 0.0) {
            const int from = (k0 + k - 1) / 2;
            for (int j = from; j < k; ++j) {
              const Eigen::Vector3d row(c[static_cast<std::size_t>(k0)], -side, 1.0);
              ata[ua] += row * row.transpose();
              atb[ua] += row * b.tilt[ua][static_cast<std::size_t>(j)];
            }
          }
          if (k <= s.last) side = c[uk] > c[uk - 1] ? 1.0 : -1.0;
          k0 = k;
        }
      }
    }
    double play_sum = 0.0;
    int play_n = 0;
    for (int a = 0; a < kAxes; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const Eigen::FullPivLU<Eigen::Matrix3d> lu(ata[ua]);
      if (!lu.isInvertible()) continue;
      const Eigen::Vector3d sol = lu.solve(atb[ua]);
      if (!(sol[0] > 0.5 && sol[0] < 1.5)) continue;
      x.a[ua][kBGain] = sol[0];
      x.a[ua][kBZero] = sol[2];
      play_sum += std::max(0.0, 2.0 * sol[1] / sol[0]);
      ++play_n;
    }
    if (play_n > 0) x.g[kBPlay] = play_sum / play_n;
  }
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    double tilt0 = 0.0, gyro0 = 0.0;
    for (std::size_t k = 0; k < rest; ++k) {
      tilt0 += b.tilt[ua][k] - d.axis[ua].command[k];
      gyro0 += d.axis[ua].gyro[k];
    }
    if (x.a[ua][kBZero] == 0.0) x.a[ua][kBZero] = tilt0 / static_cast<double>(rest);
    x.a[ua][kBBias] = gyro0 / static_cast<double>(rest);
  }

  // The delay scanned on the grid (the rest fitted at each point), then everything free; each
  // channel's weight set to its residuals' RMS (the gyro's is mostly the read jitter on a moving
  // servo: its age's spread times the rate); the final solve. The weights are not raised for
  // the residuals' correlation: the sandwich's clusters carry it into the sigmas.
  const double max_delay = opt.max_delay_s + 0.02;
  BenchParams best = x;
  double best_cost = std::numeric_limits<double>::infinity();
  for (double delay = 0.0; delay <= opt.max_delay_s + 1e-9; delay += 2.0 * opt.delay_grid_s) {
    BenchParams trial = x;
    trial.g[kBDelay] = delay;
    const double c = Solve(b, pr, trial, false, max_delay, &res.iterations, nullptr);
    if (c < best_cost) {
      best_cost = c;
      best = trial;
    }
  }
  x = best;
  Solve(b, pr, x, true, max_delay, &res.iterations, nullptr);
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    b.sigma_gyro[ua] = std::max(noise_gyro[ua], Rms(Residuals(b, x, a, 0)));
    b.sigma_tilt[ua] = std::max(noise_tilt[ua], Rms(Residuals(b, x, a, 1)));
  }
  Solve(b, pr, x, true, max_delay, &res.iterations, &res.converged);

  Eigen::MatrixXd cov;
  res.covariance_ok = Covariance(b, pr, x, cov);
  if (!res.covariance_ok) {
    res.notes.push_back("covariance rank deficient: no parameter is identifiable as posed");
    cov = Eigen::MatrixXd::Zero(kBCov, kBCov);
  }
  const auto sd = [&cov](int i) { return std::sqrt(std::max(0.0, cov(i, i))); };
  const auto axis_index = [](int a, int i) { return kBGlobalCount + a * kBAxisCount + i; };
  const bool ok = res.covariance_ok;

  const double tau = std::exp(x.g[kBLnTau]);
  const double rate = std::exp(x.g[kBLnRate]);
  const double delay = x.g[kBDelay];
  const auto add = [&res](std::string name, std::string unit, double value, double sigma,
                          double prior, double prior_sigma, bool fitted, bool identifiable,
                          bool nuisance) {
    IdentifiedParameter p;
    p.name = std::move(name);
    p.unit = std::move(unit);
    p.value = value;
    p.sigma = sigma;
    p.prior = prior;
    p.prior_sigma = prior_sigma;
    p.fitted = fitted;
    p.identifiable = identifiable;
    p.nuisance = nuisance;
    res.parameters.push_back(std::move(p));
  };
  // The rate limit shows only where a step asked the servo for more than its rate.
  const bool rate_reached = step_max / tau > 1.5 * rate;
  add("servo_time_constant_s", "s", tau, tau * sd(kBLnTau), tau0, tau0 * opt.prior_tau_rel, true,
      ok && sd(kBLnTau) < 0.5 * opt.prior_tau_rel, false);
  add("servo_rate_dps", "deg/s", rate * kRadToDeg, rate * kRadToDeg * sd(kBLnRate),
      airframe.gimbal.rate_limit_dps, airframe.gimbal.rate_limit_dps * opt.prior_rate_rel, true,
      ok && rate_reached && sd(kBLnRate) < 0.5 * opt.prior_rate_rel, false);
  const bool delay_ok = ok && sd(kBDelay) < tick && delay < max_delay - 1e-6;
  add("delay_total_s", "s", delay, sd(kBDelay), 0.0, 0.0, true, delay_ok, false);
  add("imu_latency_s", "s", delay - res.loop_delay_s,
      std::hypot(sd(kBDelay), res.loop_delay_sigma_s), 0.0, 0.0, true, delay_ok, false);
  add("loop_delay_s", "s", res.loop_delay_s, res.loop_delay_sigma_s, 0.0, 0.0, false, true, false);
  add("servo_play_deg", "deg", x.g[kBPlay] * kRadToDeg, sd(kBPlay) * kRadToDeg,
      airframe.gimbal.deadband_deg, opt.prior_play_deg, true,
      ok && sd(kBPlay) * kRadToDeg < 0.5 * opt.prior_play_deg, false);
  const char* names[kAxes] = {"x", "y"};
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    // The ring's tilt at zero command: the gimbal's zero, and with it the IMU's mounting on the
    // ring, the accelerometer's bias and the bench's own tilt, which the log cannot tell apart.
    add(fmt::format("gimbal_zero_{}_deg", names[a]), "deg", x.a[ua][kBZero] * kRadToDeg,
        std::hypot(sd(axis_index(a, kBZero)) * kRadToDeg, res.zero_floor_deg), 0.0,
        opt.prior_zero_deg, true, false, false);
  }
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    add(fmt::format("linkage_gain_{}", names[a]), "", x.a[ua][kBGain], sd(axis_index(a, kBGain)),
        1.0, kPriorGain, true, ok && sd(axis_index(a, kBGain)) < 0.5 * kPriorGain, false);
  }
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    add(fmt::format("gyro_bias_{}_radps", names[a]), "rad/s", x.a[ua][kBBias],
        sd(axis_index(a, kBBias)), 0.0, kPriorGyroBias, true,
        ok && sd(axis_index(a, kBBias)) < 0.5 * kPriorGyroBias, true);
  }
  // The correlation of the fitted parameters.
  res.correlation_names = {
      "ln_servo_time_constant", "ln_servo_rate", "delay_total", "servo_play",     "zero_x",
      "linkage_gain_x",         "gyro_bias_x",   "zero_y",      "linkage_gain_y", "gyro_bias_y"};
  res.correlation.assign(kBCov, std::vector<double>(kBCov, 0.0));
  for (int i = 0; i < kBCov; ++i)
    for (int j = 0; j < kBCov; ++j)
      if (sd(i) > 0.0 && sd(j) > 0.0)
        res.correlation[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
            cov(i, j) / (sd(i) * sd(j));

  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    const std::vector<double> r = Residuals(b, x, a, 0);
    double sq = 0.0;
    for (double e : r) sq += e * e;
    IdentifyAxis ax;
    ax.name = names[a];
    ax.samples = static_cast<int>(r.size());
    ax.noise_sigma = noise_gyro[ua];
    ax.sigma = b.sigma_gyro[ua];
    ax.rms = std::sqrt(sq / static_cast<double>(r.size()));
    ax.lag_one_correlation = LagOneCorrelation(r);
    ax.command_rms_deg = command_rms[ua] * kRadToDeg;
    res.axes.push_back(ax);
  }
  if (!(tau > 1.01e-3 && tau < 0.99))
    Fail(log, "the identification ran away (servo time constant " + Figure(tau) +
                  " s): the model does not describe this bench log");
  res.notes.push_back(
      "bench log: the servo alone (the IMU on the gimbal's ring); the effectiveness and the "
      "flight's aerodynamics are not part of it");
  res.notes.push_back(
      "gimbal_zero_*_deg is the ring's tilt at zero command as the accelerometer sees it: the "
      "gimbal's zero plus the IMU's mounting on the ring, the accelerometer's bias and the "
      "bench's tilt, not told apart without a level reference (not identifiable)");
  if (!rate_reached)
    res.notes.push_back("the rate limit was not reached: the largest step (" +
                        Figure(step_max * kRadToDeg) + " deg) asks for under 1.5 times it");
  res.notes.insert(res.notes.end(), log.notes.begin(), log.notes.end());
  res.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
  return res;
}

}  // namespace tvc::tuner::identify_detail
