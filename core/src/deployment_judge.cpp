#include "deployment_judge.hpp"

namespace tvc {

const char* DeploymentName(Deployment d) {
  switch (d) {
    case Deployment::kNotJudged:
      return "not_judged";
    case Deployment::kOnTime:
      return "on_time";
    case Deployment::kEarly:
      return "early";
    case Deployment::kLate:
      return "late";
    case Deployment::kMissed:
      return "missed";
  }
  return "unknown";
}

DeploymentJudge::DeploymentJudge(double drogue_early_s, double drogue_late_s,
                                 double main_altitude_m)
    : drogue_early_s_(drogue_early_s),
      drogue_late_s_(drogue_late_s),
      main_altitude_m_(main_altitude_m) {}

DeploymentJudge::Fired DeploymentJudge::See(bool pyro_drogue, bool pyro_main, double t,
                                            double height_m, bool on_pad) {
  Fired fired;
  if (pyro_drogue && !last_drogue_) {
    fired.drogue = true;
    if (drogue_fire_t_ < 0.0) drogue_fire_t_ = t;
    if (on_pad) pyro_on_pad_ = true;
  }
  if (pyro_main && !last_main_) {
    fired.main = true;
    if (main_fire_t_ < 0.0) {
      main_fire_t_ = t;
      main_fire_height_m_ = height_m;
    }
    if (on_pad) pyro_on_pad_ = true;
  }
  last_drogue_ = pyro_drogue;
  last_main_ = pyro_main;
  return fired;
}

Deployment DeploymentJudge::GradeDrogue(const FlightEvents& ev, double flown_s, bool landed) const {
  if (ev.apogee_time < 0.0) {
    if (drogue_fire_t_ >= 0.0) return Deployment::kEarly;  // fired while still going up
    return landed ? Deployment::kMissed : Deployment::kNotJudged;
  }
  if (drogue_fire_t_ >= 0.0) {
    if (drogue_fire_t_ < ev.apogee_time - drogue_early_s_) return Deployment::kEarly;
    if (drogue_fire_t_ > ev.apogee_time + drogue_late_s_) return Deployment::kLate;
    return Deployment::kOnTime;
  }
  if (landed) return Deployment::kMissed;
  // Not fired in its window; whether at all was not flown.
  if (flown_s > ev.apogee_time + drogue_late_s_) return Deployment::kLate;
  return Deployment::kNotJudged;
}

Deployment DeploymentJudge::GradeMain(const FlightEvents& ev, bool landed) const {
  if (main_fire_t_ < 0.0) return landed ? Deployment::kMissed : Deployment::kNotJudged;
  if (drogue_fire_t_ < 0.0 || main_fire_t_ < drogue_fire_t_) return Deployment::kEarly;
  if (main_fire_height_m_ < 0.5 * main_altitude_m_ && ev.apogee_m > main_altitude_m_)
    return Deployment::kLate;
  return Deployment::kOnTime;
}

void DeploymentJudge::Grade(const FlightEvents& ev, double flown_s, StopAt stop,
                            FlightMetrics& m) const {
  m.drogue = GradeDrogue(ev, flown_s, m.landed);
  m.main = GradeMain(ev, m.landed);
  m.pyro_on_pad = pyro_on_pad_;
  const bool drogue_fault = m.drogue == Deployment::kEarly || m.drogue == Deployment::kLate ||
                            m.drogue == Deployment::kMissed;
  const bool no_main = stop == StopAt::kLanding && m.landed && main_fire_t_ < 0.0;
  m.pyro_fault = pyro_on_pad_ || drogue_fault || m.main == Deployment::kEarly || no_main;
}

}  // namespace tvc
