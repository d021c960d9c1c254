#include "tvc/core/gimbal_actuator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "tvc/core/math.hpp"

namespace tvc {
namespace {

// Tolerance for "at the limit", and for event times that land a rounding error before their
// nominal value (k / update_hz computed two ways).
constexpr double kAngleEps = 1e-12;
constexpr double kTimeEps = 1e-9;

void Require(bool ok, const char* key, double value, const char* what) {
  if (!ok) {
    throw std::runtime_error(std::string("gimbal.") + key + " = " + std::to_string(value) + ": " +
                             what);
  }
}

// A play element of half width `half`: `out` follows `in` only once `in` leaves [out -+ half].
void Play(double in, double half, double& out) {
  if (in > out + half) {
    out = in - half;
  } else if (in < out - half) {
    out = in + half;
  }
}

}  // namespace

GimbalActuator::GimbalActuator(const GimbalParams& p, std::array<double, 2> zero_offset_rad,
                               const GimbalVariation& v) {
  Require(std::isfinite(p.max_angle_deg) && p.max_angle_deg > 0.0, "max_angle_deg", p.max_angle_deg,
          "must be > 0");
  Require(std::isfinite(p.rate_limit_dps) && p.rate_limit_dps > 0.0, "rate_limit_dps",
          p.rate_limit_dps, "must be > 0");
  Require(std::isfinite(p.time_constant_s) && p.time_constant_s >= 0.0, "time_constant_s",
          p.time_constant_s, "must be >= 0");
  Require(std::isfinite(p.deadband_deg) && p.deadband_deg >= 0.0, "deadband_deg", p.deadband_deg,
          "must be >= 0");
  Require(std::isfinite(p.resolution_deg) && p.resolution_deg >= 0.0, "resolution_deg",
          p.resolution_deg, "must be >= 0");
  Require(std::isfinite(p.update_hz) && p.update_hz > 0.0, "update_hz", p.update_hz, "must be > 0");
  Require(std::isfinite(v.rate_limit_scale) && v.rate_limit_scale > 0.0, "rate_limit (variation)",
          v.rate_limit_scale, "scale must be > 0");
  Require(std::isfinite(v.time_constant_scale) && v.time_constant_scale >= 0.0,
          "time_constant (variation)", v.time_constant_scale, "scale must be >= 0");
  Require(std::isfinite(v.extra_deadband_deg), "deadband_deg (variation)", v.extra_deadband_deg,
          "must be finite");
  Require(std::isfinite(v.backlash_deg) && v.backlash_deg >= 0.0, "backlash_deg", v.backlash_deg,
          "must be >= 0");
  Require(std::isfinite(v.update_hz) && v.update_hz >= 0.0, "update_hz (variation)", v.update_hz,
          "must be >= 0 (0: the airframe's)");
  Require(std::isfinite(v.update_phase) && v.update_phase >= 0.0 && v.update_phase < 1.0,
          "update phase", v.update_phase, "must lie in [0, 1)");
  for (double g : v.linkage_gain) {
    Require(std::isfinite(g) && g > 0.0, "linkage_gain", g, "must be > 0");
  }
  max_angle_ = p.max_angle_deg * kDegToRad;
  rate_limit_ = p.rate_limit_dps * v.rate_limit_scale * kDegToRad;
  time_constant_ = p.time_constant_s * v.time_constant_scale;
  half_play_ = 0.5 * std::max(p.deadband_deg + v.extra_deadband_deg, 0.0) * kDegToRad;
  half_backlash_ = 0.5 * v.backlash_deg * kDegToRad;
  resolution_ = p.resolution_deg * kDegToRad;
  update_hz_ = v.update_hz > 0.0 ? v.update_hz : p.update_hz;
  phase_ = v.update_phase;
  for (int i = 0; i < 2; ++i) {
    Axis& a = axis_[i];
    a.offset = std::isfinite(zero_offset_rad[i]) ? zero_offset_rad[i] : 0.0;
    a.gain = v.linkage_gain[i];
    a.angle = std::clamp(a.offset, -max_angle_, max_angle_);  // at rest at its own neutral
    mean_[i] = a.angle;
  }
}

void GimbalActuator::Command(double gx_rad, double gy_rad, double t_arrive) {
  if (std::isfinite(gx_rad)) axis_[0].pending = gx_rad;
  if (std::isfinite(gy_rad)) axis_[1].pending = gy_rad;
  has_pending_ = true;
  pending_t_ = t_arrive;
}

void GimbalActuator::Latch(Axis& a) const {
  double c = a.arrived;
  if (resolution_ > 0.0) c = resolution_ * std::round(c / resolution_);
  a.held_at_limit = std::abs(c) >= max_angle_ - kAngleEps;
  a.held = std::clamp(c, -max_angle_, max_angle_);
  Play(a.held, half_play_, a.set);
}

void GimbalActuator::Move(Axis& a, double h, double alpha) const {
  const double max_step = rate_limit_ * h;
  a.horn += std::clamp((a.set - a.horn) * alpha, -max_step, max_step);
  Play(a.horn, half_backlash_, a.link);
  a.angle = std::clamp(a.gain * a.link + a.offset, -max_angle_, max_angle_);
}

double GimbalActuator::Alpha(double h) {
  if (h != cached_h_) {
    // Exact first-order lag over h: x += (target - x) (1 - exp(-h / tau)).
    cached_alpha_ = time_constant_ > 0.0 ? -std::expm1(-h / time_constant_) : 1.0;
    cached_h_ = h;
  }
  return cached_alpha_;
}

void GimbalActuator::Advance(double h) {
  if (!(h > 0.0)) return;
  const double alpha = Alpha(h);
  for (int i = 0; i < 2; ++i) {
    const double before = axis_[i].angle;
    Move(axis_[i], h, alpha);
    mean_[i] += 0.5 * (before + axis_[i].angle) * h;
  }
}

void GimbalActuator::Step(double dt, double t) {
  const double end = t + std::max(dt, 0.0);
  double now = t;
  mean_ = {0.0, 0.0};
  // The events at `now`: the command's arrival first, then any frame start not yet taken.
  auto events_at = [this](double at) {
    if (has_pending_ && pending_t_ <= at + kTimeEps) {
      axis_[0].arrived = axis_[0].pending;
      axis_[1].arrived = axis_[1].pending;
      has_pending_ = false;
    }
    const auto frame = static_cast<int64_t>(std::floor(at * update_hz_ - phase_ + kTimeEps));
    if (frame > last_frame_) {
      last_frame_ = frame;
      Latch(axis_[0]);
      Latch(axis_[1]);
    }
  };
  events_at(now);
  while (true) {
    const double next_frame = (static_cast<double>(last_frame_ + 1) + phase_) / update_hz_;
    double next = next_frame;
    if (has_pending_) next = std::min(next, pending_t_);
    if (next >= end - kTimeEps) break;
    Advance(next - now);
    now = next;
    events_at(now);
  }
  Advance(end - now);
  if (dt > 0.0) {
    mean_[0] /= dt;
    mean_[1] /= dt;
  } else {
    mean_ = angles_rad();
  }
}

bool GimbalActuator::saturated() const {
  for (const Axis& a : axis_) {
    if (a.held_at_limit || std::abs(a.angle) >= max_angle_ - kAngleEps) return true;
  }
  return false;
}

}  // namespace tvc
