// The physics step's rule, one definition for the simulator, the SIL and the command line.
//
// The 6-DoF model steps in fixed steps that divide the 0.01 s control tick: a valid step is
// finite, lies in (0, 0.01] s, and 0.01 s over it is a whole number from 1 to 1000 (within 1e-9
// of it, relative). A flight computer running at another control rate needs a whole number of
// steps in its own tick as well (PhysicsStepsPerTick).
#pragma once

namespace tvc {

bool IsValidPhysicsStep(double step_s);

// The whole number of physics steps of step_s in a control tick of tick_s (within 1e-9 s), or 0
// when they do not divide it.
int PhysicsStepsPerTick(double step_s, double tick_s);

}  // namespace tvc
