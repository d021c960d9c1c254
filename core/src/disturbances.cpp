#include "tvc/core/disturbances.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "tvc/core/math.hpp"

namespace tvc {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

// Sub-stream tags of the disturbance draw, one per quantity. Part of the reproducibility
// contract: never renumber, only add.
enum class Tag : uint64_t {
  kThrustScale = 1,
  kIgnitionDelay,
  kMisalignment,
  kMisalignmentAzimuth,
  kOffset,
  kOffsetAzimuth,
  kMass,
  kInertia,
  kCd,
  kCg,
  kRailTilt,
  kRailDirection,
  kGimbalZeroX,
  kGimbalZeroY,
  kImuMountX,
  kImuMountY,
  kImuMountZ,
  kWindSpeed,
  kWindDirection,
  kTurbulenceScale,
  kBurnTime,
  kShapeWarp,
  kGimbalRate,
  kGimbalTimeConstant,
  kGimbalDeadband,
  kGimbalBacklash,
  kGimbalUpdateHz,
  kGimbalPhase,
  kLinkageGainX,
  kLinkageGainY,
  kPivot,
  kImuLatency,
  kVibrationScale,
  kVibrationFrequency,
  kRollFinMisalignment,
  kRollMotorTorque,
  kRollGimbal,
  kRollImu,
  kRollRate,
};

class Drawer {
 public:
  Drawer(const Scenario& s, Rng base) : scenario_(s), base_(base) {}

  double Draw(const Spread& spread, Tag tag, const char* key) const {
    Check(spread, key);
    Rng rng = base_.Fork(static_cast<uint64_t>(tag));
    switch (spread.kind) {
      case Spread::Kind::kNone:
        return 0.0;
      case Spread::Kind::kUniform:
        return rng.Uniform(spread.lo, spread.hi);
      case Spread::Kind::kNormal:
        return spread.sigma * rng.Normal();
    }
    return 0.0;
  }

  // Draw number `index` of a quantity drawn many times (one per fin): sub-stream index of its tag.
  double DrawAt(const Spread& spread, Tag tag, uint64_t index, const char* key) const {
    return Drawer(scenario_, base_.Fork(static_cast<uint64_t>(tag)))
        .Draw(spread, static_cast<Tag>(index), key);
  }

  double Unit(Tag tag) const { return base_.Fork(static_cast<uint64_t>(tag)).Uniform(); }

  double Azimuth(Tag tag) const {
    return base_.Fork(static_cast<uint64_t>(tag)).Uniform(0, kTwoPi);
  }

 private:
  void Check(const Spread& spread, const char* key) const {
    const std::string where =
        (scenario_.source.empty() ? std::string("scenario") : scenario_.source) + ": " + key + ": ";
    if (spread.kind == Spread::Kind::kUniform) {
      if (!std::isfinite(spread.lo) || !std::isfinite(spread.hi)) {
        throw std::runtime_error(where + "bounds must be finite");
      }
      if (spread.hi < spread.lo) throw std::runtime_error(where + "max is below min");
    } else if (spread.kind == Spread::Kind::kNormal) {
      if (!std::isfinite(spread.sigma) || spread.sigma < 0.0) {
        throw std::runtime_error(where + "sigma must be finite and >= 0");
      }
    }
  }

  const Scenario& scenario_;
  Rng base_;
};

double Scale(double relative) { return std::max(1.0 + relative, kMinScale); }

double WrapAngle(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

}  // namespace

Disturbances SampleDisturbances(const Scenario& s, uint64_t seed, uint64_t flight_index) {
  const Rng flight(seed, flight_index);
  Disturbances d;
  d.sensors = s.sensors;
  d.turbulence_key = flight.ForkKey(static_cast<uint64_t>(RngStream::kTurbulence));
  d.imu_key = flight.ForkKey(static_cast<uint64_t>(RngStream::kImu));
  d.baro_key = flight.ForkKey(static_cast<uint64_t>(RngStream::kBaro));
  d.loop_key = flight.ForkKey(static_cast<uint64_t>(RngStream::kLoopTiming));
  d.wind.reference_height_m = s.wind.reference_height_m;
  d.wind.shear_exponent = s.wind.shear_exponent;
  const VibrationScenario& vs = s.vibration;
  d.vibration.accel_tone_mps2 = vs.accel_tone_mps2;
  d.vibration.accel_broadband_mps2 = vs.accel_broadband_mps2;
  d.vibration.gyro_tone_dps = vs.gyro_tone_dps;
  d.vibration.gyro_broadband_dps = vs.gyro_broadband_dps;
  d.ejection_delay_s = s.recovery.ejection_delay_s;
  d.atmosphere = s.atmosphere.profile;
  d.faults = SampleFaults(s.faults, seed, flight_index);
  if (s.nominal) return d;

  const Drawer draw(s, flight.Fork(RngStream::kDisturbances));
  VehicleVariation& v = d.vehicle;
  v.thrust_scale = Scale(draw.Draw(s.thrust.scale, Tag::kThrustScale, "thrust.scale"));
  v.ignition_delay_s = std::max(
      draw.Draw(s.thrust.ignition_delay_s, Tag::kIgnitionDelay, "thrust.ignition_delay_s"), 0.0);
  v.misalignment_rad = std::abs(draw.Draw(s.thrust.misalignment_deg, Tag::kMisalignment,
                                          "thrust.misalignment_deg")) *
                       kDegToRad;
  v.misalignment_azimuth_rad = draw.Azimuth(Tag::kMisalignmentAzimuth);
  v.thrust_offset_m = std::abs(draw.Draw(s.thrust.offset_m, Tag::kOffset, "thrust.offset_m"));
  v.thrust_offset_azimuth_rad = draw.Azimuth(Tag::kOffsetAzimuth);
  v.mass_scale = Scale(draw.Draw(s.airframe.mass, Tag::kMass, "airframe.mass"));
  v.inertia_scale = Scale(draw.Draw(s.airframe.inertia, Tag::kInertia, "airframe.inertia"));
  v.cd_scale = Scale(draw.Draw(s.airframe.cd, Tag::kCd, "airframe.cd"));
  v.cg_shift_m = draw.Draw(s.airframe.cg_m, Tag::kCg, "airframe.cg_m");
  v.rail_tilt_rad =
      std::abs(draw.Draw(s.rail.tilt_deg, Tag::kRailTilt, "rail.tilt_deg")) * kDegToRad;
  v.rail_tilt_azimuth_rad = WrapAngle(
      draw.Draw(s.rail.tilt_direction_deg, Tag::kRailDirection, "rail.tilt_direction_deg") *
      kDegToRad);

  d.gimbal_zero_offset_rad = {
      draw.Draw(s.gimbal.zero_offset_deg, Tag::kGimbalZeroX, "gimbal.zero_offset_deg") * kDegToRad,
      draw.Draw(s.gimbal.zero_offset_deg, Tag::kGimbalZeroY, "gimbal.zero_offset_deg") * kDegToRad};
  d.imu_mounting_rotvec_rad = Eigen::Vector3d(
      draw.Draw(s.imu.mounting_error_deg, Tag::kImuMountX, "imu.mounting_error_deg") * kDegToRad,
      draw.Draw(s.imu.mounting_error_deg, Tag::kImuMountY, "imu.mounting_error_deg") * kDegToRad,
      draw.Draw(s.imu.mounting_error_deg, Tag::kImuMountZ, "imu.mounting_error_deg") * kDegToRad);

  d.wind.speed_mps = std::max(draw.Draw(s.wind.speed_mps, Tag::kWindSpeed, "wind.speed_mps"), 0.0);
  d.wind.from_direction_rad = WrapAngle(
      draw.Draw(s.wind.direction_deg, Tag::kWindDirection, "wind.direction_deg") * kDegToRad);
  d.wind.turbulence = s.wind.turbulence;
  d.wind.turbulence_scale = std::max(
      draw.Draw(s.wind.turbulence_scale, Tag::kTurbulenceScale, "wind.turbulence_scale"), 0.0);

  v.burn_time_scale = Scale(draw.Draw(s.thrust.burn_time, Tag::kBurnTime, "thrust.burn_time"));
  v.shape_warp = std::clamp(draw.Draw(s.thrust.shape_warp, Tag::kShapeWarp, "thrust.shape_warp"),
                            -kMaxShapeWarp, kMaxShapeWarp);

  const GimbalScenario& gs = s.gimbal;
  GimbalVariation& g = d.gimbal;
  g.rate_limit_scale = Scale(draw.Draw(gs.rate_limit, Tag::kGimbalRate, "gimbal.rate_limit"));
  g.time_constant_scale =
      Scale(draw.Draw(gs.time_constant, Tag::kGimbalTimeConstant, "gimbal.time_constant"));
  g.extra_deadband_deg = draw.Draw(gs.deadband_deg, Tag::kGimbalDeadband, "gimbal.deadband_deg");
  g.backlash_deg =
      std::abs(draw.Draw(gs.backlash_deg, Tag::kGimbalBacklash, "gimbal.backlash_deg"));
  if (gs.update_hz.kind != Spread::Kind::kNone) {
    g.update_hz = std::max(draw.Draw(gs.update_hz, Tag::kGimbalUpdateHz, "gimbal.update_hz"), 1.0);
  }
  g.update_phase = draw.Unit(Tag::kGimbalPhase);
  g.linkage_gain = {Scale(draw.Draw(gs.linkage_gain, Tag::kLinkageGainX, "gimbal.linkage_gain")),
                    Scale(draw.Draw(gs.linkage_gain, Tag::kLinkageGainY, "gimbal.linkage_gain"))};
  v.pivot_shift_m = draw.Draw(gs.pivot_m, Tag::kPivot, "gimbal.pivot_m");

  if (s.imu.latency_s.kind != Spread::Kind::kNone) {
    d.imu_timing.latency_s =
        std::max(draw.Draw(s.imu.latency_s, Tag::kImuLatency, "imu.latency_s"), 0.0);
  }
  d.imu_timing.latency_jitter_s = s.imu.latency_jitter_s;
  // A normal draw's tail is held to what the IMU model keeps.
  d.imu_timing.latency_s = std::min(d.imu_timing.latency_s,
                                    std::max(ImuModel::kMaxLatencyS - s.imu.latency_jitter_s, 0.0));
  d.loop_jitter_s = s.flight_computer.loop_jitter_s;

  d.vibration.scale = std::max(draw.Draw(vs.scale, Tag::kVibrationScale, "vibration.scale"), 0.0);
  if (vs.frequency_hz.kind != Spread::Kind::kNone) {
    d.vibration.frequency_hz = std::max(
        draw.Draw(vs.frequency_hz, Tag::kVibrationFrequency, "vibration.frequency_hz"), 1.0);
  }

  const RollScenario& rs = s.roll;
  if (rs.fin_misalignment_deg.kind != Spread::Kind::kNone) {
    for (int k = 0; k < kMaxDrawnFins; ++k) {
      v.fin_misalignment_rad.push_back(draw.DrawAt(rs.fin_misalignment_deg,
                                                   Tag::kRollFinMisalignment, k,
                                                   "roll.fin_misalignment_deg") *
                                       kDegToRad);
    }
  }
  v.motor_roll_torque_nm =
      draw.Draw(rs.motor_torque_nm, Tag::kRollMotorTorque, "roll.motor_torque_nm");
  d.motor_roll_noise_nm = rs.motor_torque_noise_nm;
  v.motor_roll_noise = rs.motor_torque_noise_nm > 0.0;
  d.roll_torque_key = flight.ForkKey(static_cast<uint64_t>(RngStream::kRollTorque));
  v.gimbal_roll_rad = draw.Draw(rs.gimbal_deg, Tag::kRollGimbal, "roll.gimbal_deg") * kDegToRad;
  const double imu_roll = draw.Draw(rs.imu_deg, Tag::kRollImu, "roll.imu_deg") * kDegToRad;
  if (imu_roll != 0.0) d.imu_mounting_rotvec_rad.z() += imu_roll;
  if (rs.rate_rps.kind != Spread::Kind::kNone) {
    v.held_roll_rate_radps = draw.Draw(rs.rate_rps, Tag::kRollRate, "roll.rate_rps") * kTwoPi;
  }
  return d;
}

std::string DescribeDisturbances(const Disturbances& d) {
  const VehicleVariation& v = d.vehicle;
  char frame[32] = "airframe's";
  if (d.gimbal.update_hz > 0.0) std::snprintf(frame, sizeof frame, "%.1f Hz", d.gimbal.update_hz);
  char buf[2048];
  std::snprintf(
      buf, sizeof buf,
      "thrust: scale %.4f, ignition delay %.3f s, misalignment %.3f deg at azimuth %.1f deg, "
      "offset %.2f mm at azimuth %.1f deg\n"
      "airframe: mass x%.4f, inertia x%.4f, cd x%.4f, cg shift %+.1f mm\n"
      "rail: tilt %.2f deg toward %.1f deg\n"
      "gimbal zero offset: x %+.3f deg, y %+.3f deg\n"
      "imu mounting error: (%+.3f, %+.3f, %+.3f) deg\n"
      "wind: %.2f m/s at %.1f m from %.1f deg, shear exponent %.3f, turbulence %s (scale %.3f)\n"
      "thrust shape: burn time x%.4f, warp %+.3f\n"
      "servos: rate x%.3f, time constant x%.3f, deadband %+.3f deg, backlash %.3f deg, frame %s "
      "(phase %.2f), linkage gain x %.3f y %.3f, pivot shift %+.1f mm\n"
      "imu timing: latency %.1f ms + [0, %.1f] ms per read; loop jitter [0, %.2f] ms\n"
      "vibration: scale %.3f, tone %.1f Hz\n",
      v.thrust_scale, v.ignition_delay_s, v.misalignment_rad / kDegToRad,
      v.misalignment_azimuth_rad / kDegToRad, v.thrust_offset_m * 1e3,
      v.thrust_offset_azimuth_rad / kDegToRad, v.mass_scale, v.inertia_scale, v.cd_scale,
      v.cg_shift_m * 1e3, v.rail_tilt_rad / kDegToRad, v.rail_tilt_azimuth_rad / kDegToRad,
      d.gimbal_zero_offset_rad[0] / kDegToRad, d.gimbal_zero_offset_rad[1] / kDegToRad,
      d.imu_mounting_rotvec_rad.x() / kDegToRad, d.imu_mounting_rotvec_rad.y() / kDegToRad,
      d.imu_mounting_rotvec_rad.z() / kDegToRad, d.wind.speed_mps, d.wind.reference_height_m,
      d.wind.from_direction_rad / kDegToRad, d.wind.shear_exponent,
      d.wind.turbulence ? "on" : "off", d.wind.turbulence_scale, v.burn_time_scale, v.shape_warp,
      d.gimbal.rate_limit_scale, d.gimbal.time_constant_scale, d.gimbal.extra_deadband_deg,
      d.gimbal.backlash_deg, frame, d.gimbal.update_phase, d.gimbal.linkage_gain[0],
      d.gimbal.linkage_gain[1], v.pivot_shift_m * 1e3, d.imu_timing.latency_s * 1e3,
      d.imu_timing.latency_jitter_s * 1e3, d.loop_jitter_s * 1e3, d.vibration.scale,
      d.vibration.frequency_hz);
  std::string out = buf;
  double fins = 0.0;
  for (double m : v.fin_misalignment_rad) fins = std::max(fins, std::abs(m));
  if (fins > 0.0 || v.motor_roll_torque_nm != 0.0 || d.motor_roll_noise_nm > 0.0 ||
      v.gimbal_roll_rad != 0.0 || v.held_roll_rate_radps) {
    char roll[256];
    std::snprintf(roll, sizeof roll,
                  "roll: fin misalignment up to %.3f deg, motor torque %+.4f N m + %.4f N m RMS "
                  "noise, gimbal turned %+.2f deg, held rate %s\n",
                  fins / kDegToRad, v.motor_roll_torque_nm, d.motor_roll_noise_nm,
                  v.gimbal_roll_rad / kDegToRad,
                  v.held_roll_rate_radps
                      ? (std::to_string(*v.held_roll_rate_radps / kTwoPi) + " rev/s").c_str()
                      : "none");
    out += roll;
  }
  return out;
}

}  // namespace tvc
