// Which drawn uncertainty drives a Monte Carlo figure: first-order variance shares from the
// flights of one run (no extra flights, no model of the loop).
//
// The first-order index of input X for figure Y is S = Var(E[Y | X]) / Var(Y): the share of Y's
// variance that X alone explains (Sobol'). It is estimated by binned conditional means: the
// flights sorted by X fall into B bins of equal count (B = sqrt(n) / 2, 2 to 50), the variance of
// the bins' means of Y estimates Var(E[Y | X]). The bins' means carry sampling noise of their own
// (about (B - 1) / (n - 1) of the variance even for an X that does nothing), which the estimate
// removes as the analysis of variance does:
//   S = (SS_between - (B - 1) SS_within / (n - B)) / SS_total,
// so an input without effect scores about 0 (it may come out slightly negative). Its uncertainty
// is the standard deviation of S over bootstrap resamples of the flights. The indices of
// independent inputs add up to at most 1; what is left is interaction (inputs that matter only
// together, e.g. the wind's speed and direction for the drift) and the flight's random processes,
// which are no scalar of the draw (sensor noise, turbulence, loop jitter: streams of their own).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tvc/core/disturbances.hpp"

namespace tvc::tuner {

// One scalar drawn per flight (disturbances.hpp), as a figure a team recognises.
struct DrawnInput {
  const char* name;
  const char* unit;
  double (*value)(const Disturbances& d);
};
// Every scalar of a flight's draw that a scenario may spread.
const std::vector<DrawnInput>& DrawnInputs();

struct InputIndex {
  size_t input = 0;    // into DrawnInputs()
  double index = 0.0;  // first-order index S
  double sigma = 0.0;  // its bootstrap standard deviation
};

struct SensitivityOptions {
  int resamples = 200;  // bootstrap resamples for sigma
  uint64_t seed = 1;    // of the resampling (the result is a function of it and the data)
  int threads = 0;      // OpenMP threads over the inputs; <= 0: OpenMP's default
};

// One figure's ranking: over the flights where the figure exists (finite; landed, for the
// landing distance).
struct FigureSensitivity {
  std::string key, label, unit;
  size_t flights = 0;
  double mean = 0.0, sd = 0.0;
  std::vector<InputIndex> ranked;
};

// The bins for n flights (see above).
int SensitivityBins(size_t n);
// S of y against x (same length, at least 2 bins' worth of flights).
double FirstOrderIndex(const std::vector<double>& x, const std::vector<double>& y);
// The index of every input with a spread (inputs[i] is input i's value per flight, beside y;
// inputs that take one value only are left out), largest first.
std::vector<InputIndex> RankInputs(const std::vector<std::vector<double>>& inputs,
                                   const std::vector<double>& y, const SensitivityOptions& options);

}  // namespace tvc::tuner
