// The fit's solve (fit.hpp, "Stages"): the trajectory and the priors as a Ceres problem, solved
// in three stages, and the covariance at the solution. Ceres itself stays in solve.cpp.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "prepare.hpp"
#include "problem.hpp"
#include "tvc/tuner/fit/fit.hpp"

namespace tvc::tuner::fit_detail {

struct SolveOutcome {
  int iterations = 0;
  bool converged = false;
  std::string message;
};

// The solve in three stages (see fit.hpp): the ignition alone on the early flight, then every
// fitted parameter, then again with each channel's sigma raised to its residual RMS. Returns the
// last solve's outcome with the iterations of all of them, and the sigmas of the last.
struct Solved {
  SolveOutcome outcome;
  int iterations = 0;
  std::array<double, kChannelCount> sigma{};
  double t_ign_prior = 0.0;
};

Solved SolveStages(PreparedFit& prepared, const FitOptions& options);

// Unweighted residuals (model - logged) per observation at the current parameters.
std::vector<double> RawResiduals(const Problem& pb);

// Covariance of the parameters in `fitted` at pb.x (dense SVD); zero where not computed, with a
// note when it is rank deficient.
Eigen::MatrixXd FittedCovariance(Problem& pb, const std::vector<int>& fitted, FitResult& res);

}  // namespace tvc::tuner::fit_detail
