#include "tvc/fw/flight_computer.hpp"

#include <cmath>

namespace tvc::fw {
namespace {

bool AllFinite(const float* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

Vec3 ToVec3(const float* v) { return {v[0], v[1], v[2]}; }

}  // namespace

FlightComputer::FlightComputer(const Config& config, FlightStore* store)
    : config_(config),
      store_(store),
      state_machine_(config),
      estimator_(config),
      controller_(config),
      nominal_dt_s_(config.control_rate_hz > 0.0f && std::isfinite(config.control_rate_hz)
                        ? 1.0f / config.control_rate_hz
                        : 0.01f) {
  const float rate_hz = 1.0f / nominal_dt_s_;
  rate_x_.Design(rate_hz, config.cutoff_hz);
  rate_y_.Design(rate_hz, config.cutoff_hz);
  error_x_.Design(rate_hz, config.cutoff_hz);
  error_y_.Design(rate_hz, config.cutoff_hz);
  altitude_filter_.Design(rate_hz, config.altitude_cutoff_hz);
  pad_altitude_m_ = config.site_elevation_m;
  altitude_asl_m_ = config.site_elevation_m;
  uint32_t words[kPersistWords] = {};
  if (store_ != nullptr && store_->Load(words) && UnpackFlight(words, &resume_)) {
    armed_ = resume_.armed;
    // On the pad: a fresh start. A disarmed board never resumes a flight (a stale record on
    // the bench, a board flown without pyros).
    resume_pending_ = resume_.armed && resume_.state != FlightState::kInitial;
  }
}

void FlightComputer::SaveFlight(uint32_t now_us) {
  if (store_ == nullptr) return;
  PersistedFlight p;
  state_machine_.Save(&p, now_us);
  p.armed = armed_;
  p.pad_altitude_m = pad_altitude_m_;
  uint32_t words[kPersistWords];
  PackFlight(p, words);
  store_->Save(words);
}

void FlightComputer::ProcessImu(const ImuSample& imu) {
  imu_valid_ = imu.valid && AllFinite(imu.accel_mps2, 3) && AllFinite(imu.lin_accel_mps2, 3) &&
               AllFinite(imu.gyro_radps, 3);
  if (imu_valid_) {
    f_B_ = ToVec3(imu.accel_mps2);
    lin_accel_B_ = ToVec3(imu.lin_accel_mps2);
    const Vec3 gyro = ToVec3(imu.gyro_radps);
    // Gyro bias: the mean reading while the rocket sits on the pad (first the plain mean of
    // gyro_bias_samples readings, then a moving average over as many, following slow drift),
    // frozen from the launch run-up on. Integrated over a burn, an uncorrected bias of a few
    // tenths of a deg/s is degrees of attitude error the controller would steer into.
    if (state() == FlightState::kInitial && !state_machine_.launch_pending() &&
        config_.gyro_bias_samples > 0) {
      if (gyro_bias_count_ < config_.gyro_bias_samples) ++gyro_bias_count_;
      const float k = 1.0f / static_cast<float>(gyro_bias_count_);
      gyro_bias_B_ = gyro_bias_B_ + k * (gyro - gyro_bias_B_);
    }
    w_B_ = gyro - gyro_bias_B_;
    imu_ever_valid_ = true;
  }
  const Quat q{imu.quat_wxyz[0], imu.quat_wxyz[1], imu.quat_wxyz[2], imu.quat_wxyz[3]};
  const float n = Norm(q);
  if (imu.valid && std::isfinite(n) && n > 0.5f && n < 1.5f) {  // a unit quaternion, roughly
    q_fused_WB_ = Normalized(q);
    have_fused_ = true;
  }
}

void FlightComputer::ProcessBaro(const BaroSample& baro, uint32_t now_us) {
  if (baro.valid && baro.fresh && std::isfinite(baro.altitude_m)) {
    baro_window_[baro_next_] = baro.altitude_m;
    baro_next_ = (baro_next_ + 1) % kMedianWindow;
    if (baro_count_ < kMedianWindow) ++baro_count_;
    float sorted[kMedianWindow];
    for (int i = 0; i < baro_count_; ++i) {  // insertion sort of at most five
      int j = i;
      const float v = baro_window_[i];
      for (; j > 0 && sorted[j - 1] > v; --j) sorted[j] = sorted[j - 1];
      sorted[j] = v;
    }
    baro_median_m_ = sorted[baro_count_ / 2];
    if (!have_baro_) {
      altitude_filter_.Reset(baro_median_m_);
      if (!resumed_) pad_altitude_m_ = baro_median_m_;  // resumed: the saved pad altitude
    }
    have_baro_ = true;
    last_baro_us_ = now_us;
    if (state() == FlightState::kInitial && config_.pad_average_count > 0) {
      // Mean of the first readings, then a moving average over as many: follows slow drift.
      if (pad_count_ < config_.pad_average_count) ++pad_count_;
      pad_altitude_m_ += (baro_median_m_ - pad_altitude_m_) / static_cast<float>(pad_count_);
    }
  }
  if (have_baro_) {
    altitude_asl_m_ = altitude_filter_.Update(baro_median_m_);
    altitude_agl_m_ = altitude_asl_m_ - pad_altitude_m_;
    altitude_valid_ = static_cast<float>(now_us - last_baro_us_) * 1e-6f < config_.baro_timeout_s;
  }
}

Outputs FlightComputer::Update(const Inputs& in, LogSink* log) {
  float dt = nominal_dt_s_;
  if (started_) {
    const float measured = static_cast<float>(in.time_us - last_time_us_) * 1e-6f;
    if (measured > 0.0f && measured < 5.0f * nominal_dt_s_) dt = measured;
  }
  last_time_us_ = in.time_us;
  if (resume_pending_) {
    state_machine_.Resume(resume_, in.time_us);
    pad_altitude_m_ = resume_.pad_altitude_m;
    resumed_ = true;
    resume_pending_ = false;
  }

  ProcessImu(in.imu);
  ProcessBaro(in.baro, in.time_us);

  // Attitude: the fusion's on the pad; from the start of the launch run-up, the gyro's.
  const FlightState before = state();
  const bool flying = before != FlightState::kInitial || state_machine_.launch_pending();
  if (resumed_ && !attitude_seeded_ && have_fused_) {
    q_WB_ = q_fused_WB_;  // the gyro attitude was lost: start again from the fusion's
    attitude_seeded_ = true;
  }
  if (flying && config_.use_gyro_attitude) {
    q_WB_ = Normalized(q_WB_ * FromRotationVector(dt * w_B_));
  } else if (have_fused_) {
    q_WB_ = q_fused_WB_;
  }

  // The motor may burn from the launch run-up until burnout; the time since launch times the
  // nominal thrust curve the estimator uses while the accelerometer is clipped.
  const bool powered = before == FlightState::kAscent || state_machine_.launch_pending();
  if (imu_ever_valid_) {
    estimator_.Update(q_WB_, f_B_, altitude_asl_m_, dt, powered,
                      state_machine_.TimeSinceLaunch(in.time_us));
  }

  StateMachineInputs sm;
  sm.time_us = in.time_us;
  sm.imu_valid = imu_valid_;
  sm.lin_accel_mps2 = Norm(lin_accel_B_);
  sm.accel_mps2 = Norm(f_B_);
  sm.rate_radps = Norm(w_B_);
  sm.thrust_n = estimator_.thrust_n();
  sm.altitude_valid = altitude_valid_;
  sm.altitude_agl_m = altitude_agl_m_;
  const FlightState now = state_machine_.Update(sm);
  if (now == FlightState::kInitial && !state_machine_.launch_pending()) estimator_.Reset();

  const Vec3 error_B = TiltError(q_WB_);
  if (!started_) {
    rate_x_.Reset(w_B_.x);
    rate_y_.Reset(w_B_.y);
    error_x_.Reset(error_B.x);
    error_y_.Reset(error_B.y);
  }
  rate_filtered_B_ = {rate_x_.Update(w_B_.x), rate_y_.Update(w_B_.y), 0.0f};
  error_filtered_B_ = {error_x_.Update(error_B.x), error_y_.Update(error_B.y), 0.0f};
  started_ = true;

  Outputs out{};
  out.state = now;
  if (now == FlightState::kAscent && config_.control_enabled && !resumed_) {
    const GimbalCommand cmd = controller_.Update(
        error_filtered_B_, rate_filtered_B_, estimator_.inertia_transverse_kgm2(),
        estimator_.thrust_n(), estimator_.moment_arm_m(), dt);
    out.gimbal_x_rad = cmd.x_rad;
    out.gimbal_y_rad = cmd.y_rad;
  } else {
    controller_.Reset();  // centred, and the integral starts from zero at launch
  }
  out.pyro_drogue = state_machine_.pyro_drogue();
  out.pyro_main = state_machine_.pyro_main();

  if (log != nullptr) {
    WriteLog(in, out, log);
    if (now != before) log->Flush();
  }
  SaveFlight(in.time_us);
  return out;
}

void FlightComputer::WriteLog(const Inputs& in, const Outputs& out, LogSink* log) {
  if (!header_written_) {
    log->Write(kLogVersionLine, sizeof(kLogVersionLine) - 1);
    log->Write(kLogColumns, sizeof(kLogColumns) - 1);
    if (config_.provenance[0] != '\0') {
      char line[kProvenanceCapacity + 16];
      TextBuffer b(line, sizeof(line));
      b.Append("# gains: ");
      b.Append(config_.provenance);
      b.Append('\n');
      log->Write(line, b.size());
    }
    header_written_ = true;
  }
  if (resumed_ && !resume_logged_) {
    char line[96];
    TextBuffer b(line, sizeof(line));
    b.Append("# resumed after a reset: ");
    b.Append(StateName(resume_.state));
    b.Append(", ");
    b.AppendFixed(static_cast<float>(resume_.since_launch_ms) * 1e-3f, 3);
    b.Append(" s after launch\n");
    log->Write(line, b.size());
    resume_logged_ = true;
  }
  LogRow row{};
  row.time_us = in.time_us;
  row.state = out.state;
  row.imu = &in.imu;
  row.baro_altitude_m = in.baro.altitude_m;  // raw, as the sensor gave it
  row.altitude_agl_m = altitude_agl_m_;
  row.vertical_speed_mps = estimator_.v_W().z;
  row.thrust_n = estimator_.thrust_n();
  row.mass_kg = estimator_.mass_kg();
  row.vel_W[0] = estimator_.v_W().x;
  row.vel_W[1] = estimator_.v_W().y;
  row.vel_W[2] = estimator_.v_W().z;
  row.gimbal_x_rad = out.gimbal_x_rad;
  row.gimbal_y_rad = out.gimbal_y_rad;
  row.pyro_drogue = out.pyro_drogue;
  row.pyro_main = out.pyro_main;
  log->Write(row_, FormatLogRow(row, row_, sizeof(row_)));
}

}  // namespace tvc::fw
