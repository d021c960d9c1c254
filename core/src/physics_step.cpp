#include "tvc/core/physics_step.hpp"

#include <cmath>

namespace tvc {

bool IsValidPhysicsStep(double step_s) {
  if (!std::isfinite(step_s) || !(step_s > 0.0) || step_s > 0.01) return false;
  const double ratio = 0.01 / step_s;
  return ratio <= 1000.0 && std::abs(ratio - std::round(ratio)) <= 1e-9 * ratio;
}

int PhysicsStepsPerTick(double step_s, double tick_s) {
  const int n = static_cast<int>(std::lround(tick_s / step_s));
  return n >= 1 && std::abs(n * step_s - tick_s) <= 1e-9 ? n : 0;
}

}  // namespace tvc
