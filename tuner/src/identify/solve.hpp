// The identification's stages (identify.hpp): the delay scan, the solves, the sigmas from the
// residuals, the covariance.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "prepare.hpp"

namespace tvc::tuner::identify_detail {

// The gyro's residuals (logged - model, rad/s) of axis a at pb.x, row by row over the segments.
std::vector<double> RawResiduals(const Problem& pb, int a);

// The profile of the cost over the delay at the final sigmas and weights: the rest fitted at
// each delay, outward from the optimum until the cost has risen by kProfileRise (or the range
// ends). Sorted by delay; `best` the optimum's index.
struct Profile {
  std::vector<double> delay, cost;
  std::vector<Parameters> x;
  std::size_t best = 0;
};
inline constexpr double kProfileRise = 2.0;  // in cost (half the chi-square): past 2 sigma

struct Solved {
  int iterations = 0;
  bool converged = false;
  std::vector<double> scan_delay_s, scan_cost;  // the first scan (initial sigmas)
  Profile profile;
};

Solved SolveStages(Prepared& p, const IdentifyOptions& opt);

// The covariance of the global and per-axis parameters (kGlobalCount + kAxes kPerAxisCount, in
// that order), the segments' rates marginalised; false when rank deficient.
// The covariance of the global and per-axis parameters (kGlobalCount + kAxes kPerAxisCount, in
// that order; the segments' rates marginalised) at pb.x, every parameter free: `naive` the
// inverse of J^T J, `robust` the cluster sandwich H^-1 (sum_c s_c s_c^T) H^-1 with each segment
// a cluster (its score s_c = J_c^T r_c, both axes), which holds when the residuals are
// correlated within a segment (turbulence, the unmodelled servo), scaled by G / (G - 1) for G
// segments; the priors count as the information they state. False when J^T J is singular.
bool ParameterCovariances(Problem& pb, Eigen::MatrixXd& naive, Eigen::MatrixXd& robust);

}  // namespace tvc::tuner::identify_detail
