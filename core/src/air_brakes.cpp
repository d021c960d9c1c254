#include "tvc/core/air_brakes.hpp"

#include <algorithm>
#include <stdexcept>

namespace tvc {

AirBrakes::AirBrakes(const std::vector<std::array<double, 3>>& cd,
                     const std::vector<std::array<double, 2>>& schedule, double area_ratio,
                     bool override_rocket_drag)
    : area_ratio_(area_ratio), override_(override_rocket_drag) {
  if (cd.empty() || schedule.empty()) return;
  for (const auto& row : cd) {
    levels_.push_back(row[0]);
    machs_.push_back(row[1]);
  }
  for (auto* axis : {&levels_, &machs_}) {
    std::sort(axis->begin(), axis->end());
    axis->erase(std::unique(axis->begin(), axis->end()), axis->end());
  }
  const std::size_t m = machs_.size();
  if (levels_.size() * m != cd.size()) {
    throw std::runtime_error("air brakes: the C_d table is not a full (deployment, Mach) grid");
  }
  cd_.assign(cd.size(), 0.0);
  std::vector<bool> seen(cd.size(), false);
  for (const auto& row : cd) {
    const auto i = static_cast<std::size_t>(
        std::lower_bound(levels_.begin(), levels_.end(), row[0]) - levels_.begin());
    const auto j = static_cast<std::size_t>(std::lower_bound(machs_.begin(), machs_.end(), row[1]) -
                                            machs_.begin());
    if (seen[i * m + j]) {
      throw std::runtime_error("air brakes: the C_d table repeats a (deployment, Mach) point");
    }
    seen[i * m + j] = true;
    cd_[i * m + j] = row[2];
  }
  for (const auto& p : schedule) {
    times_.push_back(p[0]);
    deploy_.push_back(p[1]);
  }
}

}  // namespace tvc
