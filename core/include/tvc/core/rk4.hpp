// Classical fourth-order Runge-Kutta, and the step split at the forcing's kinks that the 6-DoF
// model (rocket_sim.cpp) and the fit's point mass (tuner/src/fit/flight_model.hpp) both take.
//
// A kink is a time where the forcing's slope jumps (force_laws.hpp: the thrust curve's points,
// the liftoff, the end of the propellant). RK4 across one is only second order; a step split
// there sees a smooth forcing in each piece and keeps the fourth.
#pragma once

#include <cstddef>
#include <vector>

namespace tvc {

// One classical fourth-order Runge-Kutta step of dx/dt = f(t, x) from t over h, its last stage
// at t_end: t + h, or the step's end as the caller has it exactly (a kink, a point of its time
// grid), which t + h can miss by an ulp.
template <class State, class F>
State Rk4Step(F&& f, double t, const State& x, double h, double t_end) {
  const State k1 = f(t, x);
  const State k2 = f(t + 0.5 * h, State(x + (0.5 * h) * k1));
  const State k3 = f(t + 0.5 * h, State(x + (0.5 * h) * k2));
  const State k4 = f(t_end, State(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

template <class State, class F>
State Rk4Step(F&& f, double t, const State& x, double h) {
  return Rk4Step(f, t, x, h, t + h);
}

// Where Rk4AcrossKinks evaluates a piece's last stage: at the piece's end as given (the kink, or
// the step's end t1; the 6-DoF model), or at the piece's start plus its length (the fit). The two
// times differ at most in their last bit.
enum class Rk4LastStage { kAtPieceEnd, kAtStartPlusLength };

// One RK4 step of dx/dt = f(t, x) from t0 to t1 in pieces split at the kinks inside it:
// [t0, k_1], [k_1, k_2], ..., [k_n, t1] for the kinks (sorted) in (t0 + tolerance, t1 - tolerance),
// a kink within `tolerance` of an end counting as on it. after_piece(x) is applied to the state
// after every piece: a constraint it obeys between pieces (the fit's pad and rail stops), or
// nothing. next_kink is the caller's cursor into `kinks`, kept between calls so that an
// integration moving forward searches nothing (start it at 0; any value is corrected).
template <class State, class F, class AfterPiece>
State Rk4AcrossKinks(F&& f, double t0, double t1, State x, const std::vector<double>& kinks,
                     std::size_t& next_kink, double tolerance, Rk4LastStage last_stage,
                     AfterPiece&& after_piece) {
  std::size_t& k = next_kink;
  if (k > kinks.size()) k = kinks.size();
  while (k > 0 && kinks[k - 1] > t0 + tolerance) --k;
  while (k < kinks.size() && kinks[k] <= t0 + tolerance) ++k;
  for (double a = t0;;) {
    const bool at_kink = k < kinks.size() && kinks[k] < t1 - tolerance;
    const double b = at_kink ? kinks[k++] : t1;
    const double h = b - a;
    x = Rk4Step(f, a, x, h, last_stage == Rk4LastStage::kAtPieceEnd ? b : a + h);
    after_piece(x);
    if (!at_kink) return x;
    a = b;
  }
}

}  // namespace tvc
