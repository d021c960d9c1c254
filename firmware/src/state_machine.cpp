#include "tvc/fw/state_machine.hpp"

#include <cmath>

#include "tvc/fw/estimator.hpp"

namespace tvc::fw {
namespace {

// Seconds from a to b on the wrapping microsecond clock.
float Elapsed(uint32_t from_us, uint32_t to_us) {
  return static_cast<float>(to_us - from_us) * 1e-6f;
}

}  // namespace

const char* StateName(FlightState state) {
  switch (state) {
    case FlightState::kInitial:
      return "INITIAL";
    case FlightState::kAscent:
      return "ASCENT";
    case FlightState::kCruise:
      return "CRUISE";
    case FlightState::kDrogue:
      return "DROGUE";
    case FlightState::kMain:
      return "MAIN";
    case FlightState::kGround:
      return "GROUND";
  }
  return "UNKNOWN";
}

bool StateMachine::HoldTimer::Update(bool condition, uint32_t now_us, float hold_s) {
  if (!condition) {
    active = false;
    return false;
  }
  if (!active) {
    active = true;
    since_us = now_us;
  }
  return Elapsed(since_us, now_us) >= hold_s;
}

StateMachine::StateMachine(const Config& config) : config_(config) {
  // The nominal burn is timed from ignition, the launch from its detection.
  const float t = config.burnout_min_fraction * NominalBurnTime(config) - LaunchDetectDelay(config);
  min_burnout_s_ = std::isfinite(t) && t > 0.0f ? t : 0.0f;
  const float end = NominalBurnTime(config) - LaunchDetectDelay(config);
  nominal_burnout_s_ = std::isfinite(end) && end > 0.0f ? end : config.max_burn_s;
}

float StateMachine::TimeSinceLaunch(uint32_t now_us) const {
  if (state_ != FlightState::kInitial) return Elapsed(launch_us_, now_us);
  return launch_.active ? Elapsed(launch_.since_us, now_us) : -1.0f;
}

void StateMachine::Save(PersistedFlight* p, uint32_t now_us) const {
  p->state = state_;
  p->drogue_fired = drogue_fired_;
  p->main_fired = main_fired_;
  const bool flying = state_ != FlightState::kInitial;
  p->since_launch_ms = flying ? (now_us - launch_us_) / 1000u : 0u;
  const auto cs = [this](uint32_t t_us) {
    const uint32_t v = (t_us - launch_us_) / 10000u;
    return v < kNoTime ? v : kNoTime - 1u;
  };
  const bool burnt = flying && state_ != FlightState::kAscent;
  p->burnout_cs = burnt ? cs(burnout_us_) : kNoTime;
  p->drogue_cs = drogue_fired_ ? cs(drogue_us_) : kNoTime;
}

void StateMachine::Resume(const PersistedFlight& p, uint32_t now_us) {
  *this = StateMachine(config_);
  if (p.state == FlightState::kInitial) return;
  state_ = p.state;
  launch_us_ = now_us - p.since_launch_ms * 1000u;
  if (state_ != FlightState::kAscent)
    burnout_us_ = p.burnout_cs != kNoTime ? launch_us_ + p.burnout_cs * 10000u : now_us;
  drogue_fired_ = p.drogue_fired;
  main_fired_ = p.main_fired;
  const uint32_t pulse_us = static_cast<uint32_t>(config_.pyro_on_s * 1e6f) + 1u;
  if (drogue_fired_)
    drogue_us_ = p.drogue_cs != kNoTime ? launch_us_ + p.drogue_cs * 10000u : now_us - pulse_us;
  if (main_fired_) main_us_ = now_us - pulse_us;  // the main's pulse is not resumed
  resume_hold_ = true;
  resumed_us_ = now_us;
}

void StateMachine::Enter(FlightState next, uint32_t now_us) {
  state_ = next;
  switch (next) {
    case FlightState::kCruise:
      burnout_us_ = now_us;
      break;
    case FlightState::kDrogue:
      drogue_us_ = now_us;
      drogue_fired_ = true;
      break;
    case FlightState::kMain:
      main_us_ = now_us;
      main_fired_ = true;
      break;
    default:
      break;
  }
}

bool StateMachine::FalseLaunch(const StateMachineInputs& in, float since_launch_s) const {
  // The barometer works now and the rocket never got up to the confirming altitude.
  return since_launch_s >= config_.launch_confirm_s && in.altitude_valid &&
         std::isfinite(in.altitude_agl_m) && !(peak_agl_m_ >= config_.launch_confirm_agl_m);
}

void StateMachine::TrackPeaks(const StateMachineInputs& in) {
  if (in.altitude_valid && in.altitude_agl_m > peak_agl_m_) peak_agl_m_ = in.altitude_agl_m;
  if (in.vertical_valid && std::isfinite(in.vertical_agl_m)) {
    if (!vertical_seen_ || in.vertical_agl_m > vertical_peak_m_)
      vertical_peak_m_ = in.vertical_agl_m;
    vertical_seen_ = true;
  }
}

bool StateMachine::Descending(const StateMachineInputs& in, float threshold) {
  const bool below = in.vertical_valid && in.vertical_speed_mps < threshold &&
                     vertical_peak_m_ >= config_.launch_confirm_agl_m;
  return descending_.Update(below, in.time_us, config_.apogee_hold_s);
}

FlightState StateMachine::Update(const StateMachineInputs& in) {
  const uint32_t now = in.time_us;
  const Config& c = config_;
  if (resume_hold_) {
    // After a resume: the height is known again from the barometer, or the vertical filter has
    // been restarted on it and its speed has settled (FlightComputer::vertical_valid).
    if (!in.altitude_valid && !in.vertical_valid && Elapsed(resumed_us_, now) < 1.0f) return state_;
    resume_hold_ = false;
  }
  if (state_ != FlightState::kInitial) TrackPeaks(in);
  if ((state_ == FlightState::kAscent || state_ == FlightState::kCruise) &&
      FalseLaunch(in, Elapsed(launch_us_, now))) {
    *this = StateMachine(config_);  // back on the pad, as at power-up
    return state_;
  }
  switch (state_) {
    case FlightState::kInitial:
      if (launch_.Update(in.imu_valid && in.lin_accel_mps2 > c.launch_accel_mps2, now,
                         c.launch_hold_s)) {
        launch_us_ = launch_.since_us;
        Enter(FlightState::kAscent, now);
      }
      break;
    case FlightState::kAscent: {
      const float since = Elapsed(launch_us_, now);
      const bool low = burnout_.Update(in.thrust_n < c.burnout_thrust_n, now, c.burnout_hold_s);
      const bool failed = cato_.Update(in.thrust_n < c.cato_thrust_n, now, c.cato_hold_s);
      const bool blind = !in.imu_trusted && since >= nominal_burnout_s_;
      if (Descending(in, -c.descent_under_power_mps)) {
        Enter(FlightState::kDrogue, now);
      } else if ((low && since >= min_burnout_s_) || failed || blind || since >= c.max_burn_s) {
        descending_ = {};
        Enter(FlightState::kCruise, now);
      }
      break;
    }
    case FlightState::kCruise: {
      if (Descending(in, 0.0f) || Elapsed(launch_us_, now) >= c.apogee_backup_s)
        Enter(FlightState::kDrogue, now);
      break;
    }
    case FlightState::kDrogue: {
      // The highest height: the vertical filter's when it ran, else the barometer's.
      const float peak = vertical_seen_ ? vertical_peak_m_ : peak_agl_m_;
      const bool low_apogee = peak < c.main_altitude_m;
      const bool below = in.vertical_valid
                             ? in.vertical_agl_m - 2.0f * in.vertical_sigma_m < c.main_altitude_m
                             : in.altitude_valid && in.altitude_agl_m < c.main_altitude_m;
      if (low_apogee ? Elapsed(drogue_us_, now) >= c.main_delay_s : below)
        Enter(FlightState::kMain, now);
      break;
    }
    case FlightState::kMain: {
      const bool low = ground_low_.Update(
          in.altitude_valid && in.altitude_agl_m < c.ground_altitude_m, now, c.ground_hold_s);
      const float g = c.gravity_mps2;
      bool still_now = in.imu_valid && std::fabs(in.accel_mps2 - g) < c.still_accel_mps2 &&
                       in.rate_radps < c.still_rate_radps;
      if (still_now && in.altitude_valid) {
        if (!still_.active) still_altitude_ref_m_ = in.altitude_agl_m;
        still_now = std::fabs(in.altitude_agl_m - still_altitude_ref_m_) < c.still_altitude_m;
      }
      const bool still = still_.Update(still_now, now, c.still_hold_s);
      if (low || still) Enter(FlightState::kGround, now);
      break;
    }
    case FlightState::kGround:
      break;
  }
  const bool on_ground = state_ == FlightState::kGround;
  pyro_drogue_ = drogue_fired_ && !on_ground && Elapsed(drogue_us_, now) < c.pyro_on_s;
  pyro_main_ = main_fired_ && !on_ground && Elapsed(main_us_, now) < c.pyro_on_s;
  return state_;
}

}  // namespace tvc::fw
