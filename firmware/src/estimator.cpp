#include "tvc/fw/estimator.hpp"

#include <cmath>

#include "tvc/fw/units.hpp"

namespace tvc::fw {
namespace {

uint32_t CurvePoints(const Config& c) {
  const auto cap = static_cast<uint32_t>(kMaxThrustCurvePoints);
  return c.thrust_curve_count < cap ? c.thrust_curve_count : cap;
}

}  // namespace

float NominalThrust(const Config& c, float t_s, uint32_t& hint) {
  const uint32_t n = CurvePoints(c);
  const float* time = c.thrust_curve_time_s;
  if (n < 2 || !(t_s >= time[0]) || t_s >= time[n - 1]) return 0.0f;
  uint32_t k = hint < n - 1 ? hint : n - 2;
  while (k + 2 < n && t_s >= time[k + 1]) ++k;
  while (k > 0 && t_s < time[k]) --k;
  hint = k;
  const float span = time[k + 1] - time[k];
  const float f0 = c.thrust_curve_n[k];
  const float thrust =
      span > 0.0f ? f0 + (t_s - time[k]) / span * (c.thrust_curve_n[k + 1] - f0) : f0;
  return thrust > 0.0f ? thrust : 0.0f;
}

float NominalBurnTime(const Config& c) {
  const uint32_t n = CurvePoints(c);
  return n >= 2 ? c.thrust_curve_time_s[n - 1] : 0.0f;
}

float LaunchDetectDelay(const Config& c) {
  const uint32_t n = CurvePoints(c);
  const float loaded_kg = c.rocket_mass_kg + c.casing_mass_kg + c.propellant_mass_kg;
  const float threshold = loaded_kg * (c.gravity_mps2 + c.launch_accel_mps2);
  for (uint32_t k = 0; k + 1 < n; ++k) {
    const float f0 = c.thrust_curve_n[k], f1 = c.thrust_curve_n[k + 1];
    if (f1 > threshold && f1 > f0) {
      const float s = f0 >= threshold ? 0.0f : (threshold - f0) / (f1 - f0);
      const float t0 = c.thrust_curve_time_s[k];
      const float t = t0 + s * (c.thrust_curve_time_s[k + 1] - t0);
      return std::isfinite(t) && t > 0.0f ? t : 0.0f;
    }
  }
  return 0.0f;
}

Estimator::Estimator(const Config& config)
    : config_(config), launch_delay_s_(LaunchDetectDelay(config)) {
  Reset();
}

void Estimator::Reset() {
  a_W_ = {};
  v_W_ = {};
  v_B_ = {};
  drag_n_ = 0.0f;
  thrust_n_ = 0.0f;
  propellant_kg_ = config_.propellant_mass_kg;
  curve_hint_ = 0;
  clipped_ = false;
  f_axial_mps2_ = 0.0f;
  UpdateMassProperties();
}

float Estimator::SpeedOfSound(float altitude_asl_m) {
  float h = std::isfinite(altitude_asl_m) ? altitude_asl_m : 0.0f;
  h = h < -500.0f ? -500.0f : (h > 11000.0f ? 11000.0f : h);
  return std::sqrt(1.4f * 287.05287f * (288.15f - 0.0065f * h));
}

float Estimator::DragRatio(const Config& c, float mach) {
  const uint32_t n = c.drag_curve_count;
  if (n < 2 || !std::isfinite(mach)) return n >= 1 ? c.drag_curve_ratio[0] : 1.0f;
  if (mach <= c.drag_curve_mach[0]) return c.drag_curve_ratio[0];
  for (uint32_t i = 1; i < n; ++i) {
    if (mach < c.drag_curve_mach[i]) {
      const float w =
          (mach - c.drag_curve_mach[i - 1]) / (c.drag_curve_mach[i] - c.drag_curve_mach[i - 1]);
      return c.drag_curve_ratio[i - 1] + w * (c.drag_curve_ratio[i] - c.drag_curve_ratio[i - 1]);
    }
  }
  return c.drag_curve_ratio[n - 1];
}

float Estimator::AirDensity(float altitude_asl_m) {
  // ISA: T = T0 - L h, rho = rho0 (T / T0)^(g / (R L) - 1).
  constexpr float kRho0 = 1.225f;
  constexpr float kLapseOverT0 = 0.0065f / 288.15f;
  constexpr float kExponent = units::kG0F / (287.05287f * 0.0065f) - 1.0f;
  float h = std::isfinite(altitude_asl_m) ? altitude_asl_m : 0.0f;
  h = h < -500.0f ? -500.0f : (h > 11000.0f ? 11000.0f : h);
  return kRho0 * std::pow(1.0f - kLapseOverT0 * h, kExponent);
}

void Estimator::Update(const Quat& q_WB, const Vec3& f_B, float altitude_asl_m, float dt_s,
                       bool powered, float time_since_launch_s) {
  if (!IsFinite(q_WB) || !IsFinite(f_B) || !std::isfinite(dt_s) || dt_s <= 0.0f) return;
  Vec3 f = f_B;
  clipped_ = false;
  const bool curve_usable = powered && config_.thrust_curve_count >= 2 &&
                            config_.accel_clip_mps2 > 0.0f && mass_kg_ > 0.0f &&
                            std::isfinite(time_since_launch_s) && time_since_launch_s >= 0.0f;
  if (curve_usable && f_B.z >= config_.accel_clip_mps2 && f_B.z <= config_.accel_clip_max_mps2) {
    // The drag of the previous step: one tick old, a 1e-3 relative change at most.
    const float thrust_nominal =
        NominalThrust(config_, time_since_launch_s + launch_delay_s_, curve_hint_);
    const float predicted = (thrust_nominal - drag_n_) / mass_kg_;
    if (predicted > f.z) f.z = predicted;
    clipped_ = true;
  }
  f_axial_mps2_ = f.z;
  a_W_ = Rotate(q_WB, f) + Vec3{0.0f, 0.0f, -config_.gravity_mps2};
  v_W_ = v_W_ + dt_s * a_W_;
  const float speed2 = Dot(v_W_, v_W_);
  if (!(speed2 <= kMaxSpeed_mps * kMaxSpeed_mps)) {
    v_W_ = std::isfinite(speed2) ? (kMaxSpeed_mps / std::sqrt(speed2)) * v_W_ : Vec3{};
  }
  v_B_ = RotateInverse(q_WB, v_W_);
  const float rho = AirDensity(altitude_asl_m);
  const float v2 = Dot(v_B_, v_B_);
  float cd = config_.cd;
  if (config_.drag_curve_count >= 2) {
    cd *= DragRatio(config_, std::sqrt(v2) / SpeedOfSound(altitude_asl_m));
  }
  drag_n_ = 0.5f * rho * v2 * cd * config_.reference_area_m2;
  if (!std::isfinite(drag_n_)) drag_n_ = 0.0f;
  if (!powered) {
    thrust_n_ = 0.0f;
    return;
  }
  const float thrust = mass_kg_ * f.z + drag_n_;
  thrust_n_ = thrust > 0.0f ? thrust : 0.0f;
  if (config_.exhaust_velocity_mps > 0.0f) {
    propellant_kg_ -= thrust_n_ / config_.exhaust_velocity_mps * dt_s;
    if (propellant_kg_ < 0.0f) propellant_kg_ = 0.0f;
  }
  UpdateMassProperties();
}

void Estimator::UpdateMassProperties() {
  const Config& c = config_;
  const float motor_kg = c.casing_mass_kg + propellant_kg_;
  mass_kg_ = c.rocket_mass_kg + motor_kg;
  cg_m_ = mass_kg_ > 0.0f ? (c.rocket_mass_kg * c.rocket_cg_m + motor_kg * c.motor_cg_m) / mass_kg_
                          : c.rocket_cg_m;
  // Own transverse inertias: casing a thin tube (m (r^2 / 2 + L^2 / 12)), propellant a solid
  // cylinder (m (r^2 / 4 + L^2 / 12)); then both moved to the common CG (parallel axis).
  const float l2_12 = c.motor_length_m * c.motor_length_m / 12.0f;
  const float casing_own =
      c.casing_mass_kg * (0.5f * c.casing_radius_m * c.casing_radius_m + l2_12);
  const float propellant_own =
      propellant_kg_ * (0.25f * c.propellant_radius_m * c.propellant_radius_m + l2_12);
  const float d_rocket = c.rocket_cg_m - cg_m_;
  const float d_motor = c.motor_cg_m - cg_m_;
  inertia_kgm2_ = c.rocket_inertia_transverse_kgm2 + c.rocket_mass_kg * d_rocket * d_rocket +
                  casing_own + propellant_own + motor_kg * d_motor * d_motor;
  moment_arm_m_ = c.pivot_m - cg_m_;
}

}  // namespace tvc::fw
