// The deployment judge of a SIL flight (internal to core/src/sil.cpp): it watches the flight
// computer's pyro outputs and grades the drogue and the main against the truth at the end.
//
// The drogue is on time when it fires no earlier than SilOptions::drogue_early_s before the true
// apogee and no later than drogue_late_s after it; early when it fires before that (or while the
// rocket still climbs); late after it (or, in a flight stopped at apogee, not by the end of the
// window); missed when the rocket lands without it. The main is early when it fires before the
// drogue (or without one), late below half its altitude (when the apogee is above it), missed when
// the rocket lands without it. A pyro on the pad, a drogue not on time, an early main, or no main
// in a flight flown to the ground is a pyro fault.
#pragma once

#include "tvc/core/params.hpp"
#include "tvc/core/rocket_sim.hpp"
#include "tvc/core/sil.hpp"

namespace tvc {

class DeploymentJudge {
 public:
  DeploymentJudge(double drogue_early_s, double drogue_late_s, double main_altitude_m);

  // The pyros that fired at this control tick (their output went on).
  struct Fired {
    bool drogue = false;
    bool main = false;
  };
  // One control tick's pyro outputs at flight time t, the rocket at height_m AGL, on the pad or
  // not.
  Fired See(bool pyro_drogue, bool pyro_main, double t, double height_m, bool on_pad);

  bool drogue_fired() const { return drogue_fire_t_ >= 0.0; }

  // Grades the deployments into m (drogue, main, pyro_on_pad, pyro_fault) at the end of a flight
  // of flown_s with these events, stopped at `stop`; m.landed is already set.
  void Grade(const FlightEvents& ev, double flown_s, StopAt stop, FlightMetrics& m) const;

 private:
  Deployment GradeDrogue(const FlightEvents& ev, double flown_s, bool landed) const;
  Deployment GradeMain(const FlightEvents& ev, bool landed) const;

  double drogue_early_s_;
  double drogue_late_s_;
  double main_altitude_m_;
  bool last_drogue_ = false;
  bool last_main_ = false;
  double drogue_fire_t_ = -1.0;
  double main_fire_t_ = -1.0;
  double main_fire_height_m_ = 0.0;
  bool pyro_on_pad_ = false;
};

}  // namespace tvc
