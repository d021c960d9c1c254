// Tests of the IMU (BNO055 NDOF) and barometer models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core_test_util.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/sensors.hpp"

namespace tvc {
namespace {

constexpr double kDt = 0.01;  // 100 Hz

SensorScenario Perfect() {
  SensorScenario s = test::ClubFieldSensors();
  s.imu_noise = false;
  s.imu_bias = false;
  s.imu_quantisation = false;
  s.imu_latency = false;
  s.baro_noise = false;
  return s;
}

// Truth of a vehicle at rest with attitude q (specific force = -gravity, i.e. +g0 up).
ImuTruth AtRest(double t, const Eigen::Quaterniond& q) {
  ImuTruth x;
  x.t = t;
  x.q_WB = q;
  x.specific_force_B = q.conjugate() * Eigen::Vector3d(0.0, 0.0, kG0);
  return x;
}

// Angle between the body z axes of two attitudes ("up" error), rad.
double TiltBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Vector3d za = a.normalized() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d zb = b.normalized() * Eigen::Vector3d::UnitZ();
  return std::atan2(za.cross(zb).norm(), za.dot(zb));
}

double Tilt(const Eigen::Quaterniond& q) { return TiltBetween(q, Eigen::Quaterniond::Identity()); }

Eigen::Quaterniond AboutX(double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
}

TEST(ImuModel, AtRestFusionStaysOnTruthAndLinearAccelerationIsNearZero) {
  // Noise, quantisation and latency on, bias off. Expected errors: the fused tilt is the gyro
  // noise integrated and pulled back with rate k = 1/s, an Ornstein-Uhlenbeck error of RMS
  // sigma_g sqrt(dt / (2 k)) ~ 1e-4 rad per axis, plus the accelerometer's direction noise
  // (sigma_a / g0) through the gain k dt, about the same, plus the quaternion's 1/16384 rounding:
  // about 0.01 deg in all; 0.1 deg is many times that. lin_accel is then the accelerometer noise
  // (0.0116 m/s^2) and rounding (0.01 / sqrt(12)) plus g0 times the tilt error: RMS about
  // 0.012 m/s^2, bounded here by 2 sigma_a.
  SensorScenario s = test::ClubFieldSensors();
  s.imu_bias = false;
  const ImuSpec spec;
  ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(1, 0));
  const Eigen::Quaterniond q = AboutX(10.0 * kDegToRad);
  double worst = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  for (int i = 0; i < 3000; ++i) {
    const ImuReading r = imu.Sample(AtRest(i * kDt, q));
    ASSERT_TRUE(r.valid);
    worst = std::max(worst, TiltBetween(r.q_fused_WB, q));
    sum_sq += r.lin_accel_B.squaredNorm();
    n += 3;
  }
  EXPECT_LT(worst, 0.1 * kDegToRad);
  EXPECT_LT(std::sqrt(sum_sq / n), 2.0 * spec.accel_noise_rms());
}

TEST(ImuModel, AtRestWithBiasTheTiltErrorFollowsTheBiases) {
  // Steady state of the complementary filter: the gyro bias is balanced by the correction,
  // k * tilt = |b_g horizontal|, and the accelerometer bias tilts "up" by |b_a horizontal| / g0.
  // The error stays within their sum plus the 0.1 deg noise allowance of the test above.
  SensorScenario s = Perfect();
  s.imu_bias = true;
  s.imu_noise = true;
  ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(2, 0));
  const ImuSpec spec;
  const Eigen::Vector3d ba = imu.accel_bias();
  const Eigen::Vector3d bg = imu.gyro_bias();
  ASSERT_GT(ba.norm(), 0.0);
  const double bound = std::hypot(ba.x(), ba.y()) / kG0 +
                       std::hypot(bg.x(), bg.y()) / spec.fusion_rate_per_s + 0.1 * kDegToRad;
  for (int i = 0; i < 3000; ++i) {
    const ImuReading r = imu.Sample(AtRest(i * kDt, Eigen::Quaterniond::Identity()));
    EXPECT_LT(Tilt(r.q_fused_WB), bound) << "sample " << i;
  }
}

TEST(ImuModel, UnderAxialThrustTheFusionDriftsTowardVertical) {
  // Body tilted 10 deg, specific force along the body axis (thrust, 3 g): the accelerometer says
  // "up is along the rocket", so the estimated tilt obeys d(theta)/dt = -k sin(theta), solved by
  // tan(theta/2) = tan(theta0/2) exp(-k t). The filter applies it once per sample (an explicit
  // step), whose decay factor (1 - k dt) per step differs from exp(-k dt) by a relative
  // (k t)(k dt)/2 after time t; the tolerance is twice that.
  for (double gain : {1.0, 2.0}) {
    SensorScenario s = Perfect();
    s.fusion_tilt_gain = gain;
    ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(3, 0));
    const double k = gain * ImuSpec{}.fusion_rate_per_s;
    const double theta0 = 10.0 * kDegToRad;
    ImuTruth x;
    x.q_WB = AboutX(theta0);
    x.specific_force_B = Eigen::Vector3d(0.0, 0.0, 3.0 * kG0);
    for (int i = 0; i <= 200; ++i) {
      x.t = i * kDt;
      const ImuReading r = imu.Sample(x);
      if (i == 100 || i == 200) {
        const double t = x.t;
        const double expected = 2.0 * std::atan(std::tan(0.5 * theta0) * std::exp(-k * t));
        EXPECT_NEAR(Tilt(r.q_fused_WB), expected, expected * (k * t) * (k * kDt))
            << "gain " << gain << " t " << t;
      }
    }
  }
}

TEST(ImuModel, ZeroGainIsAPureGyroIntegral) {
  // Constant rate about body x for 1 s: the fused attitude turns by exactly rate * t (the
  // per-sample rotation is exact for a constant rate), whatever the accelerometer says.
  SensorScenario s = Perfect();
  s.fusion_tilt_gain = 0.0;
  ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(4, 0));
  const double rate = 20.0 * kDegToRad;
  ImuReading r;
  for (int i = 0; i <= 100; ++i) {
    ImuTruth x = AtRest(i * kDt, AboutX(rate * i * kDt));
    x.w_B = Eigen::Vector3d(rate, 0.0, 0.0);
    r = imu.Sample(x);
  }
  EXPECT_NEAR(r.q_fused_WB.angularDistance(AboutX(rate * 1.0)), 0.0, 1e-12);
}

TEST(ImuModel, NoiseRmsMatchesTheDensityFigures) {
  // Noise only. RMS = density * sqrt(bandwidth): accel 150 ug/sqrt(Hz) * sqrt(62.5 Hz) =
  // 0.0116 m/s^2, gyro 0.014 deg/s/sqrt(Hz) * sqrt(32 Hz) = 0.079 deg/s. An RMS from N samples has
  // a relative standard error 1 / sqrt(2 N); N = 3 * 20000 gives 0.3 %, and 2 % is about 7 of them.
  SensorScenario s = Perfect();
  s.imu_noise = true;
  s.fusion_tilt_gain = 0.0;
  const ImuSpec spec;
  ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(5, 0));
  double sa = 0.0;
  double sg = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const ImuTruth x = AtRest(i * kDt, Eigen::Quaterniond::Identity());
    const ImuReading r = imu.Sample(x);
    sa += (r.accel_B - x.specific_force_B).squaredNorm();
    sg += (r.gyro_B - x.w_B).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sa / (3.0 * n)) / spec.accel_noise_rms(), 1.0, 0.02);
  EXPECT_NEAR(std::sqrt(sg / (3.0 * n)) / spec.gyro_noise_rms(), 1.0, 0.02);
  EXPECT_NEAR(spec.accel_noise_rms(), 150e-6 * kG0 * std::sqrt(62.5), 1e-15);
}

TEST(ImuModel, AccelerometerClipsAtFourG) {
  SensorScenario s = Perfect();
  ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(6, 0));
  ImuTruth x;
  x.specific_force_B = Eigen::Vector3d(-50.0, 10.0, 60.0);
  const ImuReading r = imu.Sample(x);
  EXPECT_DOUBLE_EQ(r.accel_B.z(), 4.0 * kG0);
  EXPECT_DOUBLE_EQ(r.accel_B.x(), -4.0 * kG0);
  EXPECT_DOUBLE_EQ(r.accel_B.y(), 10.0);
}

TEST(ImuModel, OutputsAreQuantised) {
  SensorScenario s = test::ClubFieldSensors();
  s.imu_bias = false;
  const ImuSpec spec;
  ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(7, 0));
  auto on_grid = [](double x, double lsb) {
    return std::abs(x / lsb - std::round(x / lsb)) < 1e-6;
  };
  for (int i = 0; i < 200; ++i) {
    ImuTruth x = AtRest(i * kDt, AboutX(0.3 * std::sin(0.05 * i)));
    x.w_B = Eigen::Vector3d(0.1, -0.2, 0.05);
    const ImuReading r = imu.Sample(x);
    for (int j = 0; j < 3; ++j) {
      EXPECT_TRUE(on_grid(r.accel_B[j], spec.accel_lsb_mps2));
      EXPECT_TRUE(on_grid(r.lin_accel_B[j], spec.accel_lsb_mps2));
      EXPECT_TRUE(on_grid(r.gyro_B[j], spec.gyro_lsb_dps * kDegToRad));
    }
    for (double c : {r.q_fused_WB.w(), r.q_fused_WB.x(), r.q_fused_WB.y(), r.q_fused_WB.z()}) {
      EXPECT_TRUE(on_grid(c, spec.quaternion_lsb));
    }
  }
  // Without noise a value sits on the nearest step.
  SensorScenario quiet = Perfect();
  quiet.imu_quantisation = true;
  ImuModel q(quiet, Eigen::Vector3d::Zero(), Rng(7, 0));
  ImuTruth x;
  x.specific_force_B = Eigen::Vector3d(0.123, -0.127, kG0);
  x.w_B = Eigen::Vector3d(0.1 * kDegToRad, 0.0, 0.0);
  const ImuReading r = q.Sample(x);
  EXPECT_NEAR(r.accel_B.x(), 0.12, 1e-12);
  EXPECT_NEAR(r.accel_B.y(), -0.13, 1e-12);
  EXPECT_NEAR(r.accel_B.z(), 9.81, 1e-12);
  EXPECT_NEAR(r.gyro_B.x(), 0.125 * kDegToRad, 1e-15);  // 0.1 deg/s -> 2/16 deg/s
}

// A reading at t sees the truth at t - latency, linearly interpolated between the samples handed
// in: a unit step of the rate between samples 9 and 10 is a ramp over that interval, shifted by
// the latency.
double DelayedStep(double t_read, double latency, int step_at) {
  const double t = t_read - latency;
  const double t0 = (step_at - 1) * kDt;
  return std::clamp((t - t0) / kDt, 0.0, 1.0);
}

TEST(ImuModel, LatencyShiftsAStepByTheStatedDelay) {
  for (double latency : {0.0, 0.010, 0.025, 0.04, 0.0933}) {
    SensorScenario s = Perfect();
    s.imu_latency = true;
    ImuTiming timing;
    timing.latency_s = latency;
    ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(8, 0), ImuSpec{}, timing);
    const int step_at = 10;
    for (int i = 0; i < 40; ++i) {
      ImuTruth x = AtRest(i * kDt, Eigen::Quaterniond::Identity());
      if (i >= step_at) x.w_B = Eigen::Vector3d(0.0, 0.0, 1.0);
      const ImuReading r = imu.Sample(x);
      // Interpolation weights are ratios of times: exact to a few ulps.
      EXPECT_NEAR(r.gyro_B.z(), DelayedStep(x.t, latency, step_at), 1e-9)
          << "latency " << latency << " sample " << i;
      EXPECT_DOUBLE_EQ(r.t, x.t);
    }
  }
  // The default timing is one 10 ms fusion period: one sample at 100 Hz, exactly; off: none.
  for (bool on : {false, true}) {
    SensorScenario s = Perfect();
    s.imu_latency = on;
    ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(8, 0));
    for (int i = 0; i < 20; ++i) {
      ImuTruth x = AtRest(i * kDt, Eigen::Quaterniond::Identity());
      if (i >= 10) x.w_B = Eigen::Vector3d(0.0, 0.0, 1.0);
      EXPECT_DOUBLE_EQ(imu.Sample(x).gyro_B.z(), i >= 10 + (on ? 1 : 0) ? 1.0 : 0.0) << i;
    }
  }
}

TEST(ImuModel, ReadJitterAgesEachReadUniformly) {
  // A rate ramp w = k t makes each reading tell its age: age = t - w / k. The ages must fill
  // [latency, latency + jitter] with the uniform's mean and standard deviation; with N reads the
  // sample mean has standard error J / sqrt(12 N) and the sample deviation a relative error of
  // about 1 / sqrt(2 N) (1.6 % at N = 2000), so 5 sigma bounds hold.
  SensorScenario s = Perfect();
  s.imu_latency = true;
  ImuTiming timing;
  timing.latency_s = 0.012;
  timing.latency_jitter_s = 0.008;
  ImuModel imu(s, Eigen::Vector3d::Zero(), Rng(9, 0), ImuSpec{}, timing);
  constexpr double kRamp = 0.5;  // rad/s per s
  constexpr int kN = 2000;
  double sum = 0.0;
  double sum2 = 0.0;
  int n = 0;
  for (int i = 0; i < kN + 5; ++i) {
    ImuTruth x = AtRest(i * kDt, Eigen::Quaterniond::Identity());
    x.w_B = Eigen::Vector3d(0.0, 0.0, kRamp * x.t);
    const ImuReading r = imu.Sample(x);
    if (i < 5) continue;  // enough history behind the read
    const double age = x.t - r.gyro_B.z() / kRamp;
    EXPECT_GE(age, timing.latency_s - 1e-9);
    EXPECT_LE(age, timing.latency_s + timing.latency_jitter_s + 1e-9);
    sum += age;
    sum2 += age * age;
    ++n;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  const double j = timing.latency_jitter_s;
  EXPECT_NEAR(mean, timing.latency_s + j / 2.0, 5.0 * j / std::sqrt(12.0 * n));
  EXPECT_NEAR(sd, j / std::sqrt(12.0), 5.0 * (j / std::sqrt(12.0)) / std::sqrt(2.0 * n));
}

// Readings of an IMU at rest with the motor at `thrust_n`, vibration on, every other imperfection
// off: gyro x and accel x per sample.
struct VibrationRun {
  std::vector<double> gyro_x;
  std::vector<double> accel_x;
};
VibrationRun Vibrate(const ImuVibration& v, double thrust_n, int n) {
  ImuModel imu(Perfect(), Eigen::Vector3d::Zero(), Rng(12, 0), ImuSpec{}, ImuTiming{}, v);
  VibrationRun run;
  for (int i = 0; i < n; ++i) {
    ImuTruth x = AtRest(i * kDt, Eigen::Quaterniond::Identity());
    x.thrust_n = thrust_n;
    const ImuReading r = imu.Sample(x);
    run.gyro_x.push_back(r.gyro_B.x());
    run.accel_x.push_back(r.accel_B.x());
  }
  return run;
}

double Rms(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

// Frequency (Hz) of the largest DFT bin of x sampled at 1 / kDt, DC excluded.
double PeakFrequency(const std::vector<double>& x) {
  const size_t n = x.size();
  double best = -1.0;
  size_t best_k = 0;
  for (size_t k = 1; k <= n / 2; ++k) {
    double re = 0.0;
    double im = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * static_cast<double>(k * i) / static_cast<double>(n);
      re += x[i] * std::cos(a);
      im -= x[i] * std::sin(a);
    }
    if (re * re + im * im > best) {
      best = re * re + im * im;
      best_k = k;
    }
  }
  return static_cast<double>(best_k) / (static_cast<double>(n) * kDt);
}

TEST(ImuModel, VibrationToneRmsAndSpectralPeakFollowTheSettings) {
  ImuVibration v;
  v.scale = 1.0;
  v.frequency_hz = 20.0;
  v.accel_tone_mps2 = 2.0;
  v.gyro_tone_dps = 3.0;
  v.reference_thrust_n = 100.0;
  const ImuSpec spec;
  // 1000 samples are 200 whole periods of 20 Hz: the mean of sin^2 over them is exactly 1/2, so
  // the RMS is A g / sqrt(2) with the chip filter's gain g = 1 / sqrt(1 + (f / bandwidth)^2).
  const auto gain = [](double f, double bw) { return 1.0 / std::sqrt(1.0 + (f / bw) * (f / bw)); };
  VibrationRun run = Vibrate(v, 100.0, 1000);
  EXPECT_NEAR(Rms(run.gyro_x),
              3.0 * kDegToRad * gain(20.0, spec.gyro_bandwidth_hz) / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(Rms(run.accel_x), 2.0 * gain(20.0, spec.accel_bandwidth_hz) / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(PeakFrequency(run.gyro_x), 20.0, 1e-9);
  EXPECT_NEAR(PeakFrequency(run.accel_x), 20.0, 1e-9);
  // Proportional to thrust; nothing without it.
  EXPECT_NEAR(Rms(Vibrate(v, 50.0, 1000).gyro_x), 0.5 * Rms(run.gyro_x), 1e-12);
  EXPECT_EQ(Rms(Vibrate(v, 0.0, 1000).gyro_x), 0.0);
  // A tone above the 50 Hz Nyquist rate aliases: 130 Hz shows at |130 - 100| = 30 Hz, with the
  // chip filter's gain at 130 Hz (1000 samples: 390 periods of the sampled 30 Hz alias, whole).
  v.frequency_hz = 130.0;
  run = Vibrate(v, 100.0, 1000);
  EXPECT_NEAR(PeakFrequency(run.gyro_x), 30.0, 1e-9);
  EXPECT_NEAR(Rms(run.gyro_x),
              3.0 * kDegToRad * gain(130.0, spec.gyro_bandwidth_hz) / std::sqrt(2.0), 1e-9);
}

TEST(ImuModel, VibrationBroadbandRmsFollowsTheSetting) {
  // White: the sample RMS of N normal draws has a relative standard error of 1 / sqrt(2 N), 1.1 %
  // at N = 4000; 5 sigma.
  ImuVibration v;
  v.scale = 2.0;
  v.gyro_broadband_dps = 0.5;
  v.accel_broadband_mps2 = 1.5;
  v.reference_thrust_n = 80.0;
  const int n = 4000;
  const VibrationRun run = Vibrate(v, 40.0, n);  // scale 2 at half the reference: factor 1
  const double rel = 5.0 / std::sqrt(2.0 * n);
  EXPECT_NEAR(Rms(run.gyro_x), 0.5 * kDegToRad, rel * 0.5 * kDegToRad);
  EXPECT_NEAR(Rms(run.accel_x), 1.5, rel * 1.5);
}

TEST(ImuModel, MountingErrorRotatesTheReadings) {
  // A 1 deg mounting rotation about body y: the sensor sees body vectors through R_BS^T, and the
  // fused attitude starts at q_WB * q_BS.
  SensorScenario s = Perfect();
  const Eigen::Vector3d r_mount(0.0, 1.0 * kDegToRad, 0.0);
  ImuModel imu(s, r_mount, Rng(9, 0));
  const ImuTruth x = AtRest(0.0, Eigen::Quaterniond::Identity());
  const ImuReading r = imu.Sample(x);
  EXPECT_NEAR(r.accel_B.x(), -kG0 * std::sin(1.0 * kDegToRad), 1e-12);
  EXPECT_NEAR(r.accel_B.z(), kG0 * std::cos(1.0 * kDegToRad), 1e-12);
  EXPECT_NEAR(Tilt(r.q_fused_WB), 1.0 * kDegToRad, 1e-12);
}

TEST(ImuModel, BiasSwitchLeavesTheNoiseUnchanged) {
  SensorScenario with = Perfect();
  with.imu_noise = true;
  with.imu_bias = true;
  SensorScenario without = with;
  without.imu_bias = false;
  ImuModel a(with, Eigen::Vector3d::Zero(), Rng(10, 0));
  ImuModel b(without, Eigen::Vector3d::Zero(), Rng(10, 0));
  for (int i = 0; i < 50; ++i) {
    const ImuTruth x = AtRest(i * kDt, Eigen::Quaterniond::Identity());
    const ImuReading ra = a.Sample(x);
    const ImuReading rb = b.Sample(x);
    EXPECT_NEAR((ra.gyro_B - a.gyro_bias() - rb.gyro_B).norm(), 0.0, 1e-15);  // rounding only
    EXPECT_NEAR((ra.accel_B - a.accel_bias() - rb.accel_B).norm(), 0.0, 1e-13);
  }
}

TEST(ImuModel, NonFiniteTruthGivesAnInvalidReading) {
  ImuModel imu(test::ClubFieldSensors(), Eigen::Vector3d::Zero(), Rng(11, 0));
  ImuTruth x = AtRest(0.0, Eigen::Quaterniond::Identity());
  EXPECT_TRUE(imu.Sample(x).valid);
  x.t = kDt;
  x.specific_force_B.x() = std::nan("");
  SensorScenario no_latency = test::ClubFieldSensors();
  no_latency.imu_latency = false;
  ImuModel now(no_latency, Eigen::Vector3d::Zero(), Rng(11, 0));
  EXPECT_FALSE(now.Sample(x).valid);
  SensorScenario bad = test::ClubFieldSensors();
  bad.fusion_tilt_gain = -1.0;
  EXPECT_THROW(ImuModel(bad, Eigen::Vector3d::Zero(), Rng(1, 0)), std::runtime_error);
}

TEST(Barometer, RateNoiseAndSiteElevation) {
  // Read at 100 Hz, converting at 50 Hz: every other call is fresh. Over 20000 conversions the
  // sample mean has standard error 0.25 m / sqrt(20000) = 1.8 mm and the RMS a relative 0.5 %;
  // the tolerances are 5 of those.
  SensorScenario s = test::ClubFieldSensors();
  Barometer baro(s, 300.0, Rng(12, 0));
  const int n = 40000;
  int fresh = 0;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const BaroReading r = baro.Sample(i * kDt, 100.0, 0.0);
    EXPECT_EQ(r.fresh, i % 2 == 0) << "call " << i;
    if (!r.fresh) continue;
    ++fresh;
    const double e = r.altitude_m - 400.0;
    sum += e;
    sum_sq += e * e;
  }
  ASSERT_EQ(fresh, n / 2);
  EXPECT_NEAR(sum / fresh, 0.0, 5.0 * s.baro_noise_m / std::sqrt(fresh));
  EXPECT_NEAR(std::sqrt(sum_sq / fresh) / s.baro_noise_m, 1.0, 5.0 / std::sqrt(2.0 * fresh));
}

TEST(Barometer, HoldsBetweenConversionsAndModelsThePortError) {
  SensorScenario s = Perfect();
  s.baro_port_cp = -0.02;
  Barometer baro(s, 0.0, Rng(13, 0));
  const BaroReading a = baro.Sample(0.0, 50.0, 100.0);
  EXPECT_TRUE(a.fresh);
  // dh = -Cp V^2 / (2 g0) = 0.02 * 10000 / 19.6133 = 10.2 m high.
  EXPECT_NEAR(a.altitude_m, 50.0 + 0.02 * 100.0 * 100.0 / (2.0 * kG0), 1e-12);
  const BaroReading b = baro.Sample(0.01, 60.0, 0.0);
  EXPECT_FALSE(b.fresh);
  EXPECT_DOUBLE_EQ(b.altitude_m, a.altitude_m);
  EXPECT_DOUBLE_EQ(baro.Sample(0.02, 60.0, 0.0).altitude_m, 60.0);
  SensorScenario bad = test::ClubFieldSensors();
  bad.baro_rate_hz = 0.0;
  EXPECT_THROW(Barometer(bad, 0.0, Rng(1, 0)), std::runtime_error);
}

}  // namespace
}  // namespace tvc
