#include "tvc/core/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tvc/core/math.hpp"

namespace tvc {
namespace {

constexpr uint64_t kBiasTag = 1;
constexpr uint64_t kNoiseTag = 2;
constexpr uint64_t kJitterTag = 3;
constexpr uint64_t kVibrationTag = 4;
constexpr double kTickEps = 1e-9;

// Exact rotation for a constant rate over the step: exp(0.5 * theta) as a unit quaternion. Below
// kSmallAngle the half-angle sine and cosine are their Taylor polynomials to x^4 (remainder
// x^6 / 720 < 1e-17 at x = 0.005), which saves a square root, a sine and a cosine per sample.
constexpr double kSmallAngle = 0.01;
Eigen::Quaterniond RotationQuaternion(const Eigen::Vector3d& theta) {
  const double angle2 = theta.squaredNorm();
  if (angle2 < kSmallAngle * kSmallAngle) {
    const double x2 = 0.25 * angle2;  // (angle / 2)^2
    const double c = 1.0 - x2 * (1.0 / 2.0 - x2 * (1.0 / 24.0));
    const double s = 0.5 * (1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0)));  // sin(x) / angle
    return Eigen::Quaterniond(c, s * theta.x(), s * theta.y(), s * theta.z());
  }
  const double angle = std::sqrt(angle2);
  const double s = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * theta.x(), s * theta.y(), s * theta.z());
}

// Round to the nearest integer (ties to even) by the 1.5 * 2^52 addition, exact in IEEE double
// arithmetic for |y| < 2^51 and much cheaper than std::round; larger values are integers already.
double RoundNearest(double y) {
  constexpr double kMagic = 6755399441055744.0;
  return std::abs(y) < 1e15 ? (y + kMagic) - kMagic : y;
}

// Unit quaternion by one division and four multiplications (Eigen's normalized() divides each
// coefficient).
Eigen::Quaterniond Normalised(const Eigen::Quaterniond& q) {
  const double inv = 1.0 / q.norm();
  return Eigen::Quaterniond(inv * q.w(), inv * q.x(), inv * q.y(), inv * q.z());
}

double Quantise(double x, double lsb, double inv_lsb) { return lsb * RoundNearest(x * inv_lsb); }

Eigen::Vector3d Quantise(const Eigen::Vector3d& v, double lsb, double inv_lsb) {
  return {Quantise(v.x(), lsb, inv_lsb), Quantise(v.y(), lsb, inv_lsb),
          Quantise(v.z(), lsb, inv_lsb)};
}

Eigen::Vector3d Clip(const Eigen::Vector3d& v, double limit) {
  return v.cwiseMax(-limit).cwiseMin(limit);
}

}  // namespace

double ImuSpec::accel_noise_rms() const {
  return accel_noise_density_ug * 1e-6 * kG0 * std::sqrt(accel_bandwidth_hz);
}

double ImuSpec::gyro_noise_rms() const {
  return gyro_noise_density_dps * kDegToRad * std::sqrt(gyro_bandwidth_hz);
}

ImuModel::ImuModel(const SensorScenario& settings, const Eigen::Vector3d& mounting_rotvec_rad,
                   Rng rng, const ImuSpec& spec, const ImuTiming& timing,
                   const ImuVibration& vibration)
    : spec_(spec),
      settings_(settings),
      noise_rng_(rng.Fork(kNoiseTag)),
      jitter_rng_(rng.Fork(kJitterTag)),
      vib_(vibration),
      vib_rng_(rng.Fork(kVibrationTag)) {
  if (!(timing.latency_s >= 0.0) || !(timing.latency_jitter_s >= 0.0) ||
      !(timing.latency_s + timing.latency_jitter_s <= kMaxLatencyS)) {
    throw std::runtime_error("imu: latency " + std::to_string(timing.latency_s) + " s + jitter " +
                             std::to_string(timing.latency_jitter_s) + " s outside [0, " +
                             std::to_string(kMaxLatencyS) + "] s");
  }
  if (!(settings.fusion_tilt_gain >= 0.0) || !std::isfinite(settings.fusion_tilt_gain)) {
    throw std::runtime_error("sensors.fusion_tilt_gain = " +
                             std::to_string(settings.fusion_tilt_gain) + ": must be >= 0");
  }
  if (!mounting_rotvec_rad.allFinite()) {
    throw std::runtime_error("imu: mounting error is not finite");
  }
  const ImuVibration& v = vibration;
  if (!(v.scale >= 0.0) || !std::isfinite(v.scale) || !(v.frequency_hz > 0.0) ||
      !std::isfinite(v.frequency_hz) || !(v.accel_tone_mps2 >= 0.0) ||
      !(v.accel_broadband_mps2 >= 0.0) || !(v.gyro_tone_dps >= 0.0) ||
      !(v.gyro_broadband_dps >= 0.0) ||
      !std::isfinite(v.accel_tone_mps2 + v.accel_broadband_mps2 + v.gyro_tone_dps +
                     v.gyro_broadband_dps) ||
      !(v.reference_thrust_n > 0.0) || !std::isfinite(v.reference_thrust_n)) {
    throw std::runtime_error(
        "imu: vibration figures must be finite and >= 0 (frequency and reference thrust > 0)");
  }
  q_BS_ = RotationQuaternion(mounting_rotvec_rad);
  R_SB_ = q_BS_.toRotationMatrix().transpose();
  Rng bias_rng = rng.Fork(kBiasTag);
  // Drawn whether or not the bias is on, so the switch does not change anything else.
  Eigen::Vector3d ba;
  Eigen::Vector3d bg;
  for (int i = 0; i < 3; ++i) ba[i] = bias_rng.Normal() * spec.accel_bias_sigma_mg * 1e-3 * kG0;
  for (int i = 0; i < 3; ++i) bg[i] = bias_rng.Normal() * spec.gyro_bias_sigma_dps * kDegToRad;
  if (settings.imu_bias) {
    accel_bias_ = ba;
    gyro_bias_ = bg;
  }
  accel_sigma_ = settings.imu_noise ? spec.accel_noise_rms() : 0.0;
  gyro_sigma_ = settings.imu_noise ? spec.gyro_noise_rms() : 0.0;
  accel_limit_ = spec.accel_range_g * kG0;
  gyro_limit_ = spec.gyro_range_dps * kDegToRad;
  fusion_gain_ = settings.fusion_tilt_gain * spec.fusion_rate_per_s;
  latency_ = settings.imu_latency ? timing.latency_s : 0.0;
  jitter_ = settings.imu_latency ? timing.latency_jitter_s : 0.0;
  if (!(spec.accel_lsb_mps2 > 0.0) || !(spec.gyro_lsb_dps > 0.0) || !(spec.quaternion_lsb > 0.0)) {
    throw std::runtime_error("imu: resolutions must be > 0");
  }
  inv_lsb_accel_ = 1.0 / spec.accel_lsb_mps2;
  inv_lsb_gyro_ = 1.0 / (spec.gyro_lsb_dps * kDegToRad);
  inv_lsb_q_ = 1.0 / spec.quaternion_lsb;

  // Vibration: the tone through the chip's low-pass (first order at its bandwidth), per unit of
  // scale * thrust / reference; the phases per axis are drawn once.
  const double f = v.frequency_hz;
  const double ga =
      1.0 / std::sqrt(1.0 + (f / spec.accel_bandwidth_hz) * (f / spec.accel_bandwidth_hz));
  const double gg =
      1.0 / std::sqrt(1.0 + (f / spec.gyro_bandwidth_hz) * (f / spec.gyro_bandwidth_hz));
  vib_accel_tone_ = v.accel_tone_mps2 * ga;
  vib_gyro_tone_ = v.gyro_tone_dps * kDegToRad * gg;
  vib_accel_broad_ = v.accel_broadband_mps2;
  vib_gyro_broad_ = v.gyro_broadband_dps * kDegToRad;
  vib_omega_ = 2.0 * kPi * f;
  Rng phase_rng = vib_rng_.Fork(1);
  for (int i = 0; i < 6; ++i) {
    const double phi = phase_rng.Uniform(0.0, 2.0 * kPi);
    vib_cos_[i] = std::cos(phi);
    vib_sin_[i] = std::sin(phi);
  }
}

ImuTruth ImuModel::Seen(double t) const {
  constexpr double kEps = 1e-9;
  const ImuTruth& newest = history_[head_];
  if (t >= newest.t - kEps) return newest;
  for (int k = 0; k + 1 < count_; ++k) {
    const ImuTruth& b = history_[(head_ - k + kHistory) % kHistory];
    const ImuTruth& a = history_[(head_ - k - 1 + kHistory) % kHistory];
    if (t < a.t - kEps) continue;
    if (t <= a.t + kEps || !(b.t > a.t)) return a;
    const double w = (t - a.t) / (b.t - a.t);
    ImuTruth out;
    out.t = t;
    out.specific_force_B = a.specific_force_B + w * (b.specific_force_B - a.specific_force_B);
    out.w_B = a.w_B + w * (b.w_B - a.w_B);
    // Normalised linear interpolation: over one 10 ms sample the rotation is small, and nlerp
    // differs from slerp by O(angle^3) (1e-7 rad at 1 rad/s), far below the quaternion's LSB.
    const double sign = a.q_WB.coeffs().dot(b.q_WB.coeffs()) < 0.0 ? -1.0 : 1.0;
    out.q_WB =
        Normalised(Eigen::Quaterniond((1.0 - w) * a.q_WB.coeffs() + (sign * w) * b.q_WB.coeffs()));
    out.thrust_n = a.thrust_n + w * (b.thrust_n - a.thrust_n);
    return out;
  }
  return history_[(head_ - (count_ - 1) + kHistory) % kHistory];  // the oldest kept
}

void ImuModel::AddVibration(const ImuTruth& seen, Eigen::Vector3d& accel, Eigen::Vector3d& gyro) {
  if (!(vib_.scale > 0.0) || !(seen.thrust_n > 0.0)) return;
  const double m = vib_.scale * seen.thrust_n / vib_.reference_thrust_n;
  // sin(wt + phi) = sin(wt) cos(phi) + cos(wt) sin(phi): one sine and cosine per sample.
  const double wt = vib_omega_ * seen.t;
  const double sw = std::sin(wt);
  const double cw = std::cos(wt);
  for (int i = 0; i < 3; ++i) {
    const double tone_a = sw * vib_cos_[i] + cw * vib_sin_[i];
    const double tone_g = sw * vib_cos_[3 + i] + cw * vib_sin_[3 + i];
    accel[i] += m * (vib_accel_tone_ * tone_a + vib_accel_broad_ * vib_rng_.Normal());
    gyro[i] += m * (vib_gyro_tone_ * tone_g + vib_gyro_broad_ * vib_rng_.Normal());
  }
}

ImuReading ImuModel::Sample(const ImuTruth& truth, double t_read) {
  head_ = (head_ + 1) % kHistory;
  history_[head_] = truth;
  count_ = std::min(count_ + 1, kHistory);
  double age = latency_;
  if (jitter_ > 0.0) age += jitter_rng_.Uniform(0.0, jitter_);
  const ImuTruth seen = Seen(t_read - age);

  ImuReading out;
  out.t = t_read;
  out.valid = std::isfinite(seen.t) && seen.specific_force_B.allFinite() && seen.w_B.allFinite() &&
              seen.q_WB.coeffs().allFinite() && std::isfinite(seen.thrust_n);
  if (!out.valid) return out;

  Eigen::Vector3d accel = R_SB_ * seen.specific_force_B + accel_bias_;
  Eigen::Vector3d gyro = R_SB_ * seen.w_B + gyro_bias_;
  if (accel_sigma_ > 0.0) {
    for (int i = 0; i < 3; ++i) accel[i] += accel_sigma_ * noise_rng_.Normal();
  }
  if (gyro_sigma_ > 0.0) {
    for (int i = 0; i < 3; ++i) gyro[i] += gyro_sigma_ * noise_rng_.Normal();
  }
  AddVibration(seen, accel, gyro);
  accel = Clip(accel, accel_limit_);
  gyro = Clip(gyro, gyro_limit_);

  if (!fusion_started_) {
    q_fused_ = (seen.q_WB.normalized() * q_BS_).normalized();
    fusion_started_ = true;
    t_fused_ = seen.t;
  } else {
    const double dt = seen.t - t_fused_;
    if (dt > 0.0) {
      Eigen::Vector3d w = gyro;
      const double a_norm = accel.norm();
      if (fusion_gain_ > 0.0 && a_norm > 1e-6) {
        const Eigen::Vector3d up_est = q_fused_.conjugate() * Eigen::Vector3d::UnitZ();
        w += (fusion_gain_ / a_norm) * accel.cross(up_est);
      }
      q_fused_ = Normalised(q_fused_ * RotationQuaternion(w * dt));
      t_fused_ = seen.t;
    }
    // dt <= 0: the read found the output it had already seen (jitter); the fusion stands still.
  }

  const Eigen::Vector3d gravity_S = kG0 * (q_fused_.conjugate() * Eigen::Vector3d::UnitZ());
  Eigen::Vector3d lin = accel - gravity_S;
  Eigen::Quaterniond q = q_fused_;
  if (settings_.imu_quantisation) {
    const double la = spec_.accel_lsb_mps2;
    const double lg = spec_.gyro_lsb_dps * kDegToRad;
    const double lq = spec_.quaternion_lsb;
    accel = Quantise(accel, la, inv_lsb_accel_);
    lin = Quantise(lin, la, inv_lsb_accel_);
    gyro = Quantise(gyro, lg, inv_lsb_gyro_);
    q = Eigen::Quaterniond(Quantise(q.w(), lq, inv_lsb_q_), Quantise(q.x(), lq, inv_lsb_q_),
                           Quantise(q.y(), lq, inv_lsb_q_), Quantise(q.z(), lq, inv_lsb_q_));
  }
  out.accel_B = accel;
  out.lin_accel_B = lin;
  out.gyro_B = gyro;
  out.q_fused_WB = q;
  return out;
}

Barometer::Barometer(const SensorScenario& settings, double site_elevation_m, Rng rng)
    : settings_(settings), site_elevation_m_(site_elevation_m), rng_(rng) {
  // Bounded so that the tick counter floor(t * rate) stays far inside int64 for any flight.
  if (!(settings.baro_rate_hz > 0.0 && settings.baro_rate_hz <= 1e6)) {
    throw std::runtime_error("sensors.baro_rate_hz = " + std::to_string(settings.baro_rate_hz) +
                             ": must lie in (0, 1e6] Hz");
  }
  if (!(settings.baro_noise_m >= 0.0) || !std::isfinite(settings.baro_noise_m)) {
    throw std::runtime_error("sensors.baro_noise_m = " + std::to_string(settings.baro_noise_m) +
                             ": must be >= 0");
  }
  if (!std::isfinite(settings.baro_port_cp)) {
    throw std::runtime_error("sensors.baro_port_cp is not finite");
  }
}

BaroReading Barometer::Sample(double t, double height_agl_m, double airspeed_mps) {
  const auto tick = static_cast<int64_t>(std::floor(t * settings_.baro_rate_hz + kTickEps));
  if (tick <= last_tick_) {
    BaroReading held = last_;
    held.fresh = false;
    return held;
  }
  last_tick_ = tick;
  BaroReading r;
  r.t = t;
  r.fresh = true;
  r.valid = std::isfinite(height_agl_m) && std::isfinite(airspeed_mps);
  double h = site_elevation_m_ + height_agl_m;
  if (settings_.baro_port_cp != 0.0 && std::isfinite(airspeed_mps)) {
    h -= settings_.baro_port_cp * airspeed_mps * airspeed_mps / (2.0 * kG0);
  }
  // The noise is drawn whether or not it is used, so the stream advances the same either way.
  const double n = rng_.Normal();
  if (settings_.baro_noise) h += settings_.baro_noise_m * n;
  r.altitude_m = r.valid ? h : last_.altitude_m;
  last_ = r;
  return r;
}

}  // namespace tvc
