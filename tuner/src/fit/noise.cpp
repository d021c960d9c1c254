// The fit's noise statistics; see noise.hpp.
#include "noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "solve.hpp"

namespace tvc::tuner::fit_detail {

std::array<double, kChannelCount> ChannelSigmas(const Problem& pb,
                                                const std::array<double, kChannelCount>& noise,
                                                double huber_k) {
  std::array<double, kChannelCount> sigma = noise;
  const std::vector<double> r = RawResiduals(pb);
  std::array<std::vector<double>, kChannelCount> per;
  for (std::size_t j = 0; j < r.size(); ++j)
    per[static_cast<std::size_t>(pb.data.obs[j].channel)].push_back(r[j]);
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    if (!per[c].empty()) sigma[c] = AutocorrelatedSigma(std::move(per[c]), noise[c], huber_k);
  }
  return sigma;
}

}  // namespace tvc::tuner::fit_detail
