// Lockstep flights (sim --pil, sim --hil): one SIL flight on which the host's flight software and
// a target's (the cross-built image on QEMU, a board on a serial line) run side by side: each
// tick both take the same inputs (one sensor frame of one simulated flight), the host's outputs
// drive the plant, and every output the plant sees (gimbal commands, pyro lines, flight state)
// and the state inside they rest on (the attitude and velocity estimates, the PID integral, sent
// back in the PIL frame) are compared tick by tick. Two independent closed loops would compare
// something else: last-bit differences fed back through the plant grow in any loop that rings (a
// header that rings against the gimbal's stops ends a quarter of a degree apart), and the
// verdict would depend on the gains.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/fw/pil_frame.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/cli/world.hpp"

namespace tvc::tuner {

// The tolerance, from float rounding: the two instances see the same inputs every tick, so they
// differ only where one operation rounds differently on the two processors: GCC contracts a * b
// + c into one fused multiply-add (vfma, one rounding) on the Cortex-M7's FPv5 and not on x86-64
// without FMA, and newlib's sinf/cosf/asinf/atan2f are not glibc's (each within an ulp or two
// of the exact result). A figure computed through a chain of about thirty such operations that
// does not amplify (normalisation, the Butterworth biquads' unit gain, the PID's sum) then
// differs by some tens of ulps at most: each compared figure must agree within kLockstepUlps
// units in the last place of the largest value that figure takes in the flight (the gimbal
// command: of the gimbal's limit; the attitude: of a unit quaternion; the PID integral: of its
// clamp).
inline constexpr double kLockstepUlps = 64.0;
double FloatUlp(double magnitude);  // float's unit in the last place at this magnitude

// The largest difference of one figure over the flight, and when.
struct WorstDifference {
  double worst = 0.0;
  double t_s = 0.0;
  void Add(double d, double t);  // a NaN counts as the worst
};

// The host's and the target's outputs and internal state, tick by tick.
struct Agreement {
  WorstDifference command, attitude, velocity, integral;
  double velocity_max = 0.0, integral_max = 0.0;  // the largest magnitudes, for their ulps
  long ticks = 0;
  long discrete_differences = 0;  // ticks whose pyro lines or flight state differ
  double first_discrete_t_s = -1.0;
  void Add(uint32_t time_us, const fw::Outputs& h, const fw::Outputs& t,
           const fw::FlightComputer& host, const fw::PilInternals& k);
};

// The tolerances of one flight and whether every figure is within its tolerance.
struct Verdict {
  double command_tol = 0.0, attitude_tol = 0.0, velocity_tol = 0.0, integral_tol = 0.0;
  bool same_events = false;
  bool agrees = false;
};
Verdict Judge(const Agreement& a, const fw::Config& config);

// A target's step: one tick's inputs in, its outputs out, `internals` filled.
using TargetStep = std::function<fw::Outputs(const fw::Inputs&, fw::PilInternals* internals)>;

struct LockstepFlight {
  World world;
  fw::Config config;
  SilOptions options;
  Disturbances draw;
  FlightRecord sil;  // after Fly
  Agreement agree;   // after Fly
};
// The world, header, options and draw named by `args` (the flight is recorded with its truth).
LockstepFlight PrepareLockstep(const SimArgs& args);
// Flies the flight with the host's flight software driving the plant and `target` beside it.
void FlyLockstep(LockstepFlight& flight, const TargetStep& target);

// The target's own loop timing for the Monte Carlo (sim --pil/--hil --write-scenario): a copy of
// the flown scenario file (with its --scenario-set values) whose faults.loop_overrun_fraction is
// the share of the measured ticks, `tick_seconds`, that took longer than the control tick, with a
// comment at the top saying what was measured and by whom (`measured_by`).
std::string ScenarioWithMeasuredTiming(const LockstepFlight& flight, const SimArgs& args,
                                       const std::vector<double>& tick_seconds,
                                       const std::string& measured_by);

// The lines every lockstep command prints after its own: the ticks and whether the pyro lines
// and state were identical, the flight's events, each figure's largest difference against its
// tolerance.
void PrintAgreement(const LockstepFlight& flight, const Verdict& verdict);

}  // namespace tvc::tuner
