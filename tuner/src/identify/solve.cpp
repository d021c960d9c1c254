// The identification's stages; see solve.hpp.
#include "solve.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <utility>

#include "model.hpp"
#include "tvc/tuner/base/residual_stats.hpp"

namespace tvc::tuner::identify_detail {

namespace {

// The delay scan's solves: a few iterations from the same start at each delay locate the basin
// (warm starts along the grid, or more iterations, let the play and the rate limit wander into
// poorer optima that the later solves do not leave).
constexpr int kScanIterations = 10;
constexpr int kIntermediateIterations = 40;

struct SegmentCost {
  const IdData* d;
  int axis;
  Segment seg;
  double sigma;
  const std::vector<double>* weight;
  template <class T>
  bool operator()(const T* ln_tau, const T* ln_rate, const T* delay, const T* ln_scale,
                  const T* play, const T* wind_x, const T* wind_y, const T* backlash, const T* zero,
                  const T* bias, const T* incidence, const T* w0, const T* m0, T* r) const {
    const T g[kGlobalCount] = {*ln_tau, *ln_rate, *delay,  *ln_scale,
                               *play,   *wind_x,  *wind_y, *backlash};
    const T p[kPerAxisCount] = {*zero, *bias, *incidence};
    SegmentResiduals(*d, axis, seg, g, p, *w0, *m0, sigma, *weight, r);
    return true;
  }
};

struct PriorCost {
  double centre, width;
  template <class T>
  bool operator()(const T* x, T* r) const {
    r[0] = (x[0] - centre) / width;
    return true;
  }
};

// The residual blocks BuildProblem added: each data block with its segment, then the priors.
struct Blocks {
  std::vector<ceres::ResidualBlockId> data;
  std::vector<int> segment;
  std::vector<ceres::ResidualBlockId> prior;
};

// Adds the segments and the priors to `problem`; the delay held when !pb.delay_free.
Blocks BuildProblem(Problem& pb, ceres::Problem& problem) {
  Blocks blocks;
  Parameters& x = pb.x;
  const IdData& d = pb.data;
  for (std::size_t j = 0; j < d.segments.size(); ++j) {
    const Segment& s = d.segments[j];
    if (static_cast<int>(j) == pb.skip_segment) continue;
    for (int a = 0; a < kAxes; ++a) {
      auto* cost = new ceres::AutoDiffCostFunction<SegmentCost, ceres::DYNAMIC, 1, 1, 1, 1, 1, 1, 1,
                                                   1, 1, 1, 1, 1, 1>(
          new SegmentCost{&d, a, s, pb.sigma[static_cast<std::size_t>(a)],
                          &pb.weight[static_cast<std::size_t>(a)]},
          s.last - s.first + 1);
      auto& ax = x.axis[static_cast<std::size_t>(a)];
      blocks.segment.push_back(static_cast<int>(j));
      blocks.data.push_back(problem.AddResidualBlock(
          cost, nullptr, &x.global[kLnTau], &x.global[kLnRate], &x.global[kDelay],
          &x.global[kLnScale], &x.global[kPlay], &x.global[kWindX], &x.global[kWindY],
          &x.global[kBacklash], &ax[kZero], &ax[kBias], &ax[kIncidence],
          &x.start_rate[j][static_cast<std::size_t>(a)],
          &x.moment[j][static_cast<std::size_t>(a)]));
      double* m0 = &x.moment[j][static_cast<std::size_t>(a)];
      if (!pb.prior.segment_moment_w.empty()) {
        blocks.prior.push_back(
            problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 1, 1>(
                                         new PriorCost{0.0, pb.prior.segment_moment_w[j]}),
                                     nullptr, m0));
      } else {
        problem.SetParameterBlockConstant(m0);
      }
    }
  }
  const Priors& pr = pb.prior;
  for (int i = 0; i < kGlobalCount; ++i) {
    if (pr.global_w[static_cast<std::size_t>(i)] <= 0.0) continue;
    blocks.prior.push_back(
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 1, 1>(
                                     new PriorCost{pr.centre.global[static_cast<std::size_t>(i)],
                                                   pr.global_w[static_cast<std::size_t>(i)]}),
                                 nullptr, &x.global[static_cast<std::size_t>(i)]));
  }
  for (std::size_t a = 0; a < kAxes; ++a) {
    for (std::size_t i = 0; i < kPerAxisCount; ++i) {
      if (pr.axis_w[a][i] <= 0.0) continue;
      blocks.prior.push_back(
          problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 1, 1>(
                                       new PriorCost{pr.centre.axis[a][i], pr.axis_w[a][i]}),
                                   nullptr, &x.axis[a][i]));
    }
  }
  // The delay is a time: never negative (the loop's part alone is positive), never beyond the
  // scan's range.
  problem.SetParameterLowerBound(&x.global[kDelay], 0, 0.0);
  problem.SetParameterLowerBound(&x.global[kPlay], 0, 0.0);
  problem.SetParameterLowerBound(&x.global[kBacklash], 0, 0.0);
  if (!pb.delay_free) problem.SetParameterBlockConstant(&x.global[kDelay]);
  // The servo's time constant between 1 ms and 1 s.
  problem.SetParameterLowerBound(&x.global[kLnTau], 0, std::log(1e-3));
  problem.SetParameterUpperBound(&x.global[kLnTau], 0, std::log(1.0));
  return blocks;
}

struct Outcome {
  double cost = 0.0;
  int iterations = 0;
  bool converged = false;
};

Outcome Solve(Problem& pb, int max_iterations) {
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  BuildProblem(pb, problem);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.function_tolerance = 1e-6;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  return {summary.final_cost, static_cast<int>(summary.iterations.size()),
          summary.termination_type == ceres::CONVERGENCE};
}

// The Huber loss by reweighting: each row's weight min(1, k sigma / |r|) at the current solution.
void HuberWeights(Problem& pb, double k) {
  for (int a = 0; a < kAxes; ++a) {
    const std::vector<double> r = RawResiduals(pb, a);
    std::vector<double>& w = pb.weight[static_cast<std::size_t>(a)];
    std::size_t j = 0;
    for (const Segment& s : pb.data.segments) {
      for (int row = s.first; row <= s.last; ++row, ++j) {
        const double e = std::abs(r[j]) / pb.sigma[static_cast<std::size_t>(a)];
        w[static_cast<std::size_t>(row)] =
            pb.row_weight[static_cast<std::size_t>(a)][static_cast<std::size_t>(row)] *
            (e > k ? k / e : 1.0);
      }
    }
  }
}

}  // namespace

std::vector<double> RawResiduals(const Problem& pb, int a) {
  const IdData& d = pb.data;
  const std::vector<double> ones(d.t.size(), 1.0);
  std::vector<double> out;
  for (std::size_t j = 0; j < d.segments.size(); ++j) {
    const Segment& s = d.segments[j];
    std::vector<double> r(static_cast<std::size_t>(s.last - s.first + 1));
    SegmentResiduals(d, a, s, pb.x.global.data(), pb.x.axis[static_cast<std::size_t>(a)].data(),
                     pb.x.start_rate[j][static_cast<std::size_t>(a)],
                     pb.x.moment[j][static_cast<std::size_t>(a)], 1.0, ones, r.data());
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

Solved SolveStages(Prepared& p, const IdentifyOptions& opt) {
  Problem& pb = p.pb;
  Solved solved;
  pb.weight = pb.row_weight;
  // 1. The delay scan: the rest fitted at each delay, each from the prepared start.
  pb.delay_free = false;
  const Parameters start = pb.x;
  double best_cost = std::numeric_limits<double>::infinity();
  Parameters best = start;
  for (double delay = 0.0; delay <= opt.max_delay_s + 1e-12; delay += 2.0 * opt.delay_grid_s) {
    pb.x = start;
    pb.x.global[kDelay] = delay;
    const Outcome o = Solve(pb, kScanIterations);
    solved.iterations += o.iterations;
    solved.scan_delay_s.push_back(delay);
    solved.scan_cost.push_back(o.cost);
    if (o.cost < best_cost) {
      best_cost = o.cost;
      best = pb.x;
    }
  }
  pb.x = best;
  // 2. Every parameter with the delay free: least squares, then the Huber loss (reweighted).
  // The intermediate solves are capped (the weights move again after each); the final one is not.
  pb.delay_free = true;
  Outcome o = Solve(pb, kIntermediateIterations);
  solved.iterations += o.iterations;
  for (int pass = 0; pass < 2; ++pass) {
    HuberWeights(pb, opt.huber_k);
    o = Solve(pb, kIntermediateIterations);
    solved.iterations += o.iterations;
  }
  // 3. Each axis's sigma from its residuals (RMS, autocorrelation), and the final solve.
  for (int a = 0; a < kAxes; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    pb.sigma[ua] = AutocorrelatedSigma(RawResiduals(pb, a), p.noise[ua], opt.huber_k);
  }
  HuberWeights(pb, opt.huber_k);
  o = Solve(pb, 100);
  solved.iterations += o.iterations;
  solved.converged = o.converged;

  // 4. The profile over the delay, both ways from the optimum.
  const Parameters opt_x = pb.x;
  const double d_best = opt_x.global[kDelay];
  Profile& pr = solved.profile;
  std::vector<std::pair<double, std::pair<double, Parameters>>> points;
  points.push_back({d_best, {o.cost, opt_x}});
  pb.delay_free = false;
  for (const double dir : {-1.0, 1.0}) {
    pb.x = opt_x;
    for (int k = 1;; ++k) {
      const double delay = d_best + dir * k * opt.delay_grid_s;
      if (delay < 0.0 || delay > opt.max_delay_s + 0.02) break;
      pb.x.global[kDelay] = delay;
      const Outcome po = Solve(pb, 15);
      solved.iterations += po.iterations;
      points.push_back({delay, {po.cost, pb.x}});
      if (po.cost - o.cost > kProfileRise) break;
    }
  }
  pb.x = opt_x;
  pb.delay_free = true;
  std::sort(points.begin(), points.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < points.size(); ++i) {
    pr.delay.push_back(points[i].first);
    pr.cost.push_back(points[i].second.first);
    pr.x.push_back(points[i].second.second);
    if (points[i].first == d_best) pr.best = i;
  }
  return solved;
}

bool ParameterCovariances(Problem& pb, Eigen::MatrixXd& naive, Eigen::MatrixXd& robust) {
  ceres::Problem problem;
  pb.delay_free = true;
  const Blocks blocks = BuildProblem(pb, problem);
  std::vector<double*> params;
  for (double& g : pb.x.global) params.push_back(&g);
  for (auto& ax : pb.x.axis)
    for (double& v : ax) params.push_back(&v);
  const int main = static_cast<int>(params.size());
  for (auto& r : pb.x.start_rate)
    for (double& v : r) params.push_back(&v);
  if (!pb.prior.segment_moment_w.empty())
    for (auto& r : pb.x.moment)
      for (double& v : r) params.push_back(&v);
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = params;
  eo.residual_blocks = blocks.data;
  eo.residual_blocks.insert(eo.residual_blocks.end(), blocks.prior.begin(), blocks.prior.end());
  eo.apply_loss_function = false;
  eo.num_threads = 1;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(eo, nullptr, &residuals, nullptr, &crs)) return false;
  const int n = static_cast<int>(params.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, n);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[static_cast<std::size_t>(r)];
         k < crs.rows[static_cast<std::size_t>(r) + 1]; ++k)
      J(r, crs.cols[static_cast<std::size_t>(k)]) = crs.values[static_cast<std::size_t>(k)];
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv[n - 1] > 1e-14 * sv[0])) return false;
  const Eigen::MatrixXd Hinv =
      svd.matrixV() * sv.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  // The meat: each segment's score (both axes: they share the flight's moments) as one cluster,
  // the priors as the information they state.
  const int clusters = static_cast<int>(pb.data.segments.size());
  std::vector<Eigen::VectorXd> score(static_cast<std::size_t>(clusters), Eigen::VectorXd::Zero(n));
  int row = 0;
  for (std::size_t b = 0; b < blocks.data.size(); ++b) {
    const Segment& seg = pb.data.segments[static_cast<std::size_t>(blocks.segment[b])];
    const int rows = seg.last - seg.first + 1;
    Eigen::VectorXd& sc = score[static_cast<std::size_t>(blocks.segment[b])];
    for (int i = 0; i < rows; ++i, ++row)
      sc += J.row(row).transpose() * residuals[static_cast<std::size_t>(row)];
  }
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(n, n);
  for (const Eigen::VectorXd& sc : score) meat += sc * sc.transpose();
  if (clusters > 1) meat *= static_cast<double>(clusters) / (clusters - 1);
  const Eigen::MatrixXd Jp = J.bottomRows(crs.num_rows - row);
  meat += Jp.transpose() * Jp;
  naive = Hinv.topLeftCorner(main, main);
  robust = (Hinv * meat * Hinv).topLeftCorner(main, main);
  return true;
}

}  // namespace tvc::tuner::identify_detail
