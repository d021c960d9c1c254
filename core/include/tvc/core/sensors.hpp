// Sensor models: the BNO055 IMU in NDOF fusion mode and a barometric altimeter (docs/DESIGN.md,
// "Sensor and actuator figures").
//
// IMU. Input is the truth at the body origin: specific force f_B = (F_total - F_gravity) / m in
// body axes (on the pad, pointing up: (0, 0, +g0)), body rates w_B and the attitude q_WB (Hamilton,
// v_W = q_WB * v_B). The chip sits in a sensor frame S rotated from B by the flight's small
// mounting error (rotation vector r, q_BS = exp(r / 2)); it reports everything in S, and the
// flight computer takes S for B. Per sample, in this order:
//   latency: a read at time t_read sees the truth of t_read - age, age = latency_s + a uniform
//     [0, latency_jitter_s] drawn per read (ImuTiming), interpolated linearly (normalised for the
//     attitude) between the truths handed in (a ring of kHistory samples; never later than the
//     newest, never earlier than the oldest). The BNO055 publishes no latency; its fusion runs
//     at 100 Hz on its own clock and has no data-ready interrupt, so a polling host reads an
//     output between 0 and one period old on top of the pipeline's delay;
//   vibration (ImuVibration, while the motor burns): per axis a tone A sin(2 pi f t + phi) times
//     the chip filter's gain 1 / sqrt(1 + (f / bandwidth)^2) (first-order model of its low-pass;
//     sampled at the reads, so a tone above the Nyquist rate aliases as on the real chip) plus a
//     white broadband part of RMS B, both scaled by scale * thrust / reference_thrust_n;
//   accel = clip_4g(R_BS^T f_B + b_a + n_a + v_a),  gyro = clip_2000dps(R_BS^T w_B + b_g + n_g +
//     v_g), n white with RMS density * sqrt(bandwidth), b constant per flight, v the vibration;
//   fusion: a complementary (Mahony-type) filter with gain k = fusion_tilt_gain / (1 s): with
//     up_est = q_fused^-1 * e_z and up_meas = accel / |accel|,
//     q_fused <- q_fused (x) exp(0.5 dt (gyro + k up_meas x up_est)),
//     which integrates the noisy, biased gyro and turns the estimated "down" toward the
//     accelerometer's at the rate k (small tilt errors decay as exp(-k t)). Under thrust the
//     specific force lies along the rocket axis, so the fused attitude drifts toward "vertical"
//     with that time constant, as the real chip's does. Heading has no magnetometer here: it is
//     the gyro's integral. The fusion starts at the true sensor attitude (the chip has converged
//     on the pad);
//   lin_accel = accel - g0 up_est (the chip's linear acceleration: its own gravity estimate off);
//   quantisation of the outputs: 0.01 m/s^2, 1/16 deg/s, 1/16384 per quaternion component
//     (the chip's raw quaternion is not renormalised).
// Each imperfection follows its SensorScenario switch; fusion_tilt_gain 0 is a pure gyro integral.
//
// Barometer. Altitude above sea level = site elevation + true height + noise (baro_noise_m RMS),
// fresh at baro_rate_hz; between conversions the last value is held with fresh = false. Optional
// static-port error: the port reads p + Cp q (q = rho V^2 / 2), i.e. an altitude error
// dh = -Cp V^2 / (2 g0), with Cp = SensorScenario::baro_port_cp (0 = off). A port in the suction
// zone of the body (Cp < 0, a few hundredths) reads a few metres high at boost speeds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "tvc/core/params.hpp"
#include "tvc/core/rng.hpp"

namespace tvc {

// Data-sheet figures of the modelled IMU (Bosch BNO055: BMA280 accelerometer, BMG160 gyro).
struct ImuSpec {
  double accel_noise_density_ug = 150.0;  // ug / sqrt(Hz)
  double accel_bandwidth_hz = 62.5;
  double gyro_noise_density_dps = 0.014;  // deg/s / sqrt(Hz)
  double gyro_bandwidth_hz = 32.0;
  // Residual offsets after the chip's own calibration, 1 sigma per axis: the raw parts allow
  // +-80 mg and +-1 deg/s; the fusion's running calibration leaves a few mg and a few tenths.
  double accel_bias_sigma_mg = 3.0;
  double gyro_bias_sigma_dps = 0.2;
  double accel_range_g = 4.0;  // fixed in the fusion modes
  double gyro_range_dps = 2000.0;
  double accel_lsb_mps2 = 0.01;
  double gyro_lsb_dps = 1.0 / 16.0;
  double quaternion_lsb = 1.0 / 16384.0;
  double fusion_rate_per_s = 1.0;  // k at fusion_tilt_gain = 1
  double accel_noise_rms() const;  // m/s^2 per sample
  double gyro_noise_rms() const;   // rad/s per sample
};

struct ImuTruth {
  double t = 0.0;
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  double thrust_n = 0.0;  // the motor's thrust (drives the vibration model)
};

// One flight's IMU timing (sensors.imu_latency on; the scenario's [imu] draws fill it).
struct ImuTiming {
  double latency_s = 0.010;       // one 10 ms fusion period
  double latency_jitter_s = 0.0;  // each read adds a uniform [0, latency_jitter_s]
};

// One flight's motor vibration at the IMU (the scenario's [vibration] table). Amplitudes per axis,
// at thrust reference_thrust_n, before the `scale` factor; scale 0 turns it off.
struct ImuVibration {
  double scale = 0.0;
  double frequency_hz = 60.0;         // of the tone
  double accel_tone_mps2 = 0.0;       // peak of the tone, before the chip's filter
  double accel_broadband_mps2 = 0.0;  // RMS per sample
  double gyro_tone_dps = 0.0;         // peak of the tone, before the chip's filter
  double gyro_broadband_dps = 0.0;    // RMS per sample
  double reference_thrust_n = 1.0;    // the SIL sets the motor's average thrust
};

// What the IMU hands the flight computer (doubles; the SIL converts to the firmware's floats).
struct ImuReading {
  double t = 0.0;  // time of the sample (the read), not of the delayed truth
  Eigen::Vector3d accel_B = Eigen::Vector3d::Zero();      // specific force, m/s^2
  Eigen::Vector3d lin_accel_B = Eigen::Vector3d::Zero();  // accel minus the fusion's gravity
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();       // rad/s
  Eigen::Quaterniond q_fused_WB = Eigen::Quaterniond::Identity();
  bool valid = false;  // false when an input was not finite
};

class ImuModel {
 public:
  // Truths kept for the latency: at a 10 ms control tick, 150 ms.
  static constexpr int kHistory = 16;
  static constexpr double kMaxLatencyS = 0.1;  // latency + jitter

  // `rng` is the flight's IMU stream: bias, noise, read jitter and vibration come from separate
  // sub-streams of it, so turning one off leaves the others' draws unchanged. Throws
  // std::runtime_error for a latency outside [0, kMaxLatencyS], a negative gain or bad vibration
  // figures.
  ImuModel(const SensorScenario& settings, const Eigen::Vector3d& mounting_rotvec_rad, Rng rng,
           const ImuSpec& spec = {}, const ImuTiming& timing = {},
           const ImuVibration& vibration = {});

  // One read at t_read of the truth handed in (its time truth.t <= t_read; call once per control
  // tick with the newest truth). O(1), no allocation.
  ImuReading Sample(const ImuTruth& truth, double t_read);
  ImuReading Sample(const ImuTruth& truth) { return Sample(truth, truth.t); }

  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Quaterniond& q_BS() const { return q_BS_; }
  // The fusion's attitude before quantisation.
  const Eigen::Quaterniond& q_fused() const { return q_fused_; }

 private:
  ImuSpec spec_;
  SensorScenario settings_;
  Rng noise_rng_;
  Eigen::Quaterniond q_BS_;
  Eigen::Matrix3d R_SB_;  // body vectors to sensor axes
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  double accel_sigma_ = 0.0;
  double gyro_sigma_ = 0.0;
  double accel_limit_ = 0.0;
  double gyro_limit_ = 0.0;
  double fusion_gain_ = 0.0;
  double inv_lsb_accel_ = 0.0;
  double inv_lsb_gyro_ = 0.0;
  double inv_lsb_q_ = 0.0;
  ImuTruth Seen(double t) const;
  void AddVibration(const ImuTruth& seen, Eigen::Vector3d& accel, Eigen::Vector3d& gyro);

  double latency_ = 0.0;
  double jitter_ = 0.0;
  Rng jitter_rng_;
  ImuVibration vib_;
  Rng vib_rng_;
  double vib_accel_tone_ = 0.0;  // after the chip filter, per unit thrust ratio
  double vib_gyro_tone_ = 0.0;
  double vib_accel_broad_ = 0.0;
  double vib_gyro_broad_ = 0.0;
  double vib_omega_ = 0.0;
  std::array<double, 6> vib_cos_{};  // of the tone's phase per axis (accel x y z, gyro x y z)
  std::array<double, 6> vib_sin_{};
  std::array<ImuTruth, kHistory> history_{};
  int head_ = -1;  // slot of the newest truth
  int count_ = 0;
  bool fusion_started_ = false;
  double t_fused_ = 0.0;
  Eigen::Quaterniond q_fused_ = Eigen::Quaterniond::Identity();
};

struct BaroReading {
  double t = 0.0;
  double altitude_m = 0.0;  // above sea level
  bool fresh = false;       // a new conversion finished at this call
  bool valid = false;
};

class Barometer {
 public:
  // Throws std::runtime_error for a non-positive rate or a negative noise level.
  Barometer(const SensorScenario& settings, double site_elevation_m, Rng rng);

  // Call as often as the flight computer reads; a new value appears once per 1 / baro_rate_hz.
  BaroReading Sample(double t, double height_agl_m, double airspeed_mps);

 private:
  SensorScenario settings_;
  double site_elevation_m_ = 0.0;
  Rng rng_;
  int64_t last_tick_ = -1;
  BaroReading last_;
};

}  // namespace tvc
