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
  // At rest on the pad; the height is unknown until the barometer's first readings.
  vertical_.Reset(0.0f, 0.0f, 10.0f, 0.1f);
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
  p.baro_sigma_m = baro_sigma_m();
  uint32_t words[kPersistWords];
  PackFlight(p, words);
  store_->Save(words);
}

float FlightComputer::baro_sigma_m() const {
  const float floor = config_.baro_sigma_floor_m;
  const float var = baro_var_m2_ > floor * floor ? baro_var_m2_ : floor * floor;
  return std::sqrt(var);
}

bool FlightComputer::vertical_valid() const {
  return vertical_known_ && ((!imu_lost_ && imu_ever_valid_) || altitude_valid_);
}

void FlightComputer::ProcessImu(const ImuSample& imu) {
  bool usable = imu.valid && AllFinite(imu.accel_mps2, 3) && AllFinite(imu.lin_accel_mps2, 3) &&
                AllFinite(imu.gyro_radps, 3);
  const Quat q{imu.quat_wxyz[0], imu.quat_wxyz[1], imu.quat_wxyz[2], imu.quat_wxyz[3]};
  const float n = Norm(q);
  // In its fusion modes the chip's quaternion is a unit one to within its 2^-14 resolution; a
  // chip that has reset (or is not fusing) reads zeros.
  if (!(std::fabs(n - 1.0f) < 0.1f)) usable = false;
  if (usable && config_.gyro_range_radps > 0.0f) {
    for (int i = 0; i < 3; ++i)
      if (std::fabs(imu.gyro_radps[i]) >= config_.gyro_range_radps) usable = false;
  }
  if (usable && config_.accel_clip_mps2 > 0.0f) {
    // Only the axial axis clips in flight (the boost); a transverse one at full scale is a
    // sensor stuck at its rail.
    if (std::fabs(imu.accel_mps2[0]) >= config_.accel_clip_mps2 ||
        std::fabs(imu.accel_mps2[1]) >= config_.accel_clip_mps2)
      usable = false;
  }
  if (usable) {
    const float raw[6] = {imu.accel_mps2[0], imu.accel_mps2[1], imu.accel_mps2[2],
                          imu.gyro_radps[0], imu.gyro_radps[1], imu.gyro_radps[2]};
    bool same = true;
    for (int i = 0; i < 6; ++i) {
      same = same && raw[i] == last_imu_[i];
      last_imu_[i] = raw[i];
    }
    imu_same_count_ = same ? imu_same_count_ + 1 : 0;
    if (flying_ && config_.imu_freeze_count > 0 && imu_same_count_ >= config_.imu_freeze_count)
      usable = false;
  }
  imu_valid_ = usable;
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
    q_fused_WB_ = Normalized(q);
    have_fused_ = true;
  }
}

void FlightComputer::ProcessBaro(const BaroSample& baro, uint32_t now_us) {
  baro_fresh_ = baro.valid && baro.fresh && std::isfinite(baro.altitude_m);
  if (baro_fresh_) {
    baro_raw_m_ = baro.altitude_m;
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
    if (have_baro_) {
      const float interval = static_cast<float>(now_us - last_baro_us_) * 1e-6f;
      baro_interval_s_ = interval > 0.0f && interval < 2.0f ? interval : baro_interval_s_;
    }
    have_baro_ = true;
    last_baro_us_ = now_us;
    if (state() == FlightState::kInitial && config_.pad_average_count > 0) {
      // Mean of the first readings, then a moving average over as many: follows slow drift.
      if (pad_count_ < config_.pad_average_count) ++pad_count_;
      pad_altitude_m_ += (baro_median_m_ - pad_altitude_m_) / static_cast<float>(pad_count_);
      // The noise: the raw readings' mean square about the pad altitude, each term clipped at
      // nine times the estimate so far (a spike moves it by little).
      if (baro_var_count_ < config_.pad_average_count) ++baro_var_count_;
      const float d = baro.altitude_m - pad_altitude_m_;
      float d2 = d * d;
      if (baro_var_count_ > 5 && d2 > 9.0f * baro_var_m2_) d2 = 9.0f * baro_var_m2_;
      baro_var_m2_ += (d2 - baro_var_m2_) / static_cast<float>(baro_var_count_);
    }
    // Stuck: the very same reading again and again off the pad.
    const bool airborne = state() != FlightState::kInitial && state() != FlightState::kGround;
    baro_same_count_ = airborne && baro.altitude_m == last_baro_raw_m_ ? baro_same_count_ + 1 : 0;
    last_baro_raw_m_ = baro.altitude_m;
    // Spikes between the stuck readings break the run of identical raw ones, not the median's.
    baro_median_same_count_ =
        airborne && baro_median_m_ == last_baro_median_m_ ? baro_median_same_count_ + 1 : 0;
    last_baro_median_m_ = baro_median_m_;
    const uint32_t n = config_.baro_stuck_count;
    if (!airborne || n == 0) {
      baro_stuck_latched_ = false;
    } else if (!baro_stuck_latched_) {
      if (baro_same_count_ >= n || baro_median_same_count_ >= n) {
        baro_stuck_latched_ = true;
        baro_stuck_value_m_ = baro_same_count_ >= n ? baro.altitude_m : baro_median_m_;
        baro_unstuck_run_ = 0;
      }
    } else {
      baro_unstuck_run_ = baro.altitude_m == baro_stuck_value_m_ ? 0 : baro_unstuck_run_ + 1;
      if (baro_unstuck_run_ >= n) {
        baro_stuck_latched_ = false;
        baro_same_count_ = 0;
        baro_median_same_count_ = 0;
      }
    }
  }
  if (have_baro_) {
    altitude_asl_m_ = altitude_filter_.Update(baro_median_m_);
    altitude_agl_m_ = altitude_asl_m_ - pad_altitude_m_;
    const bool recent = static_cast<float>(now_us - last_baro_us_) * 1e-6f < config_.baro_timeout_s;
    const bool stuck = BaroStuck();
    const bool rejected =
        config_.baro_reject_count > 0 && baro_reject_run_ >= config_.baro_reject_count;
    altitude_valid_ = recent && !stuck && !rejected;
  }
}

void FlightComputer::UpdateVertical(FlightState state, bool flying, float dt, uint32_t now_us) {
  const Config& c = config_;
  const float r = baro_sigma_m() * baro_sigma_m();
  if (state == FlightState::kGround) return;
  const float g = c.gravity_mps2;
  const float since_launch = state_machine_.TimeSinceLaunch(now_us);
  const bool imu = !imu_lost_ && imu_ever_valid_;
  float a = 0.0f, sigma = c.vertical_descent_sigma_mps2;
  if (state == FlightState::kDrogue || state == FlightState::kMain) {
    // Under a parachute at about its terminal speed the specific force (the drag) points up.
    if (imu_valid_)
      a = Norm(f_B_) - g;
    else
      sigma = c.vertical_coast_sigma_mps2;
  } else if (imu) {
    // Under power the thrust of a clipped accelerometer comes from the nominal curve, whose
    // shape the real motor does not follow: as uncertain as a coast without the IMU.
    a = estimator_.a_W().z;
    const bool burning = state == FlightState::kAscent || state_machine_.launch_pending();
    sigma = burning ? c.vertical_burn_sigma_mps2 * 0.25f : c.vertical_accel_sigma_mps2;
  } else if (!flying) {
    a = 0.0f;  // at rest on the pad
  } else {
    // No IMU: after the nominal burn, gravity and the drag of the vertical speed; before it,
    // an unknown thrust.
    const float v = vertical_.speed_mps();
    const float rho = Estimator::AirDensity(altitude_asl_m_);
    const float mass = c.rocket_mass_kg + c.casing_mass_kg;
    const float drag =
        mass > 0.0f ? 0.5f * rho * v * std::fabs(v) * c.cd * c.reference_area_m2 / mass : 0.0f;
    const float burn_end = NominalBurnTime(c) - LaunchDetectDelay(c) + 0.5f;
    if (state == FlightState::kAscent && !(since_launch >= burn_end)) {
      a = 0.0f;
      sigma = c.vertical_burn_sigma_mps2;
    } else {
      a = -g - (std::isfinite(drag) ? drag : 0.0f);
      sigma = c.vertical_coast_sigma_mps2;
    }
  }
  vertical_.Predict(a, sigma, dt);
  if (!baro_fresh_) return;
  if (BaroStuck()) {
    baro_reject_run_ = 0;  // the stuck readings gated before the detector caught them
    return;
  }
  const float z = baro_raw_m_ - pad_altitude_m_;
  if (vertical_restart_) {
    // Resumed after a reset: start again on the barometer (the median of the readings since),
    // the speed unknown; vertical_valid() waits for it to settle.
    vertical_.Reset(baro_median_m_ - pad_altitude_m_, 0.0f, 3.0f * baro_sigma_m(),
                    kRestartSpeedSigma_mps);
    vertical_restart_ = false;
    baro_reject_run_ = 0;
    return;
  }
  if (vertical_.Update(z, r, c.baro_gate_sigma)) {
    baro_reject_run_ = 0;
    return;
  }
  if (baro_reject_run_ == 0) {
    reject_start_median_m_ = baro_median_m_;
    reject_start_us_ = now_us;
  }
  ++baro_reject_run_;
  // A repeated reading (or median) may be the start of a stuck barometer, which its detector
  // catches after as many readings as this run: the reset waits for a reading that moves.
  const bool repeating = baro_same_count_ > 0 || baro_median_same_count_ > 0;
  if (c.baro_reject_count > 0 && baro_reject_run_ >= c.baro_reject_count && !repeating) {
    // The barometer wins a lasting disagreement (a stuck one is caught above, spikes do not
    // come ten in a row; the model drifts: a clipped boost flown on another motor's nominal
    // thrust, a parachute): start again on the barometer alone, the speed included. Keeping
    // the model's speed kept the model's error (an H999N flown with the I59's curve: 10 m/s
    // against 190 at burnout, every reading gated again, a false apogee 0.7 s after launch).
    // The speed: the slope of the median over the run; the height: the median, which lags
    // the newest reading by half its window.
    const float span_s = static_cast<float>(now_us - reject_start_us_) * 1e-6f;
    const float speed = BaroRunSpeed(baro_median_m_ - reject_start_median_m_, span_s, a);
    const float lag_s = 0.5f * static_cast<float>(baro_count_ - 1) * baro_interval_s_;
    const float h = baro_median_m_ - pad_altitude_m_ + speed * lag_s;
    vertical_.Reset(std::isfinite(h) ? h : baro_median_m_ - pad_altitude_m_, speed,
                    3.0f * baro_sigma_m(), kRejectResetSpeedSigma_mps);
    baro_reject_run_ = 0;
  }
}

bool FlightComputer::BaroStuck() const { return baro_stuck_latched_; }

float FlightComputer::BaroRunSpeed(float rise_m, float span_s, float a_mps2) const {
  // The median's slope over span_s is the speed at the middle of the run; brought to now with
  // the model's acceleration (right but for a clipped boost, whose speed the next reset fixes).
  if (!(span_s > 0.0f) || !std::isfinite(rise_m)) return vertical_.speed_mps();
  const float v = rise_m / span_s + (std::isfinite(a_mps2) ? a_mps2 : 0.0f) * 0.5f * span_s;
  return std::isfinite(v) ? v : vertical_.speed_mps();
}

Outputs FlightComputer::Update(const Inputs& in, LogSink* log) {
  float dt = nominal_dt_s_;
  if (started_) {
    const float measured = static_cast<float>(in.time_us - last_time_us_) * 1e-6f;
    if (measured > 0.0f && measured <= kMaxDt_s) dt = measured;
  }
  last_time_us_ = in.time_us;
  if (resume_pending_) {
    state_machine_.Resume(resume_, in.time_us);
    pad_altitude_m_ = resume_.pad_altitude_m;
    // The barometer's noise as measured on the pad before the reset (the pad is gone).
    const float floor = config_.baro_sigma_floor_m;
    const float sigma = resume_.baro_sigma_m > floor ? resume_.baro_sigma_m : floor;
    baro_var_m2_ = sigma * sigma;
    baro_var_count_ = config_.pad_average_count;
    // The vertical filter's height and speed were lost: unknown (no apogee or main from it)
    // until it has restarted on the barometer and its speed has settled.
    vertical_known_ = false;
    vertical_restart_ = true;
    resumed_ = true;
    resume_pending_ = false;
  }

  const FlightState before = state();
  const bool flying = before != FlightState::kInitial || state_machine_.launch_pending();
  flying_ = flying && before != FlightState::kDrogue && before != FlightState::kMain &&
            before != FlightState::kGround;
  ProcessImu(in.imu);
  ProcessBaro(in.baro, in.time_us);
  // The IMU is lost for the flight when it stays unusable in powered or coasting flight: the
  // attitude held through the gap is stale, and steering on it would do harm.
  if (imu_valid_ || !flying_) {
    imu_bad_ = false;
  } else if (!imu_bad_) {
    imu_bad_ = true;
    imu_bad_since_us_ = in.time_us;
  } else if (static_cast<float>(in.time_us - imu_bad_since_us_) * 1e-6f >= config_.imu_loss_s) {
    imu_lost_ = true;
  }
  if (resumed_ && !attitude_seeded_ && have_fused_) {
    q_WB_ = q_fused_WB_;  // the gyro attitude was lost: start again from the fusion's
    attitude_seeded_ = true;
  }

  // Attitude: the fusion's on the pad; from the start of the launch run-up, the gyro's.
  if (flying && config_.use_gyro_attitude) {
    if (!imu_lost_) q_WB_ = Normalized(q_WB_ * FromRotationVector(dt * w_B_));
  } else if (have_fused_) {
    q_WB_ = q_fused_WB_;
  }

  // The motor may burn from the launch run-up until burnout; the time since launch times the
  // nominal thrust curve the estimator uses while the accelerometer is clipped.
  const bool powered = before == FlightState::kAscent || state_machine_.launch_pending();
  if (imu_ever_valid_ && !imu_lost_) {
    estimator_.Update(q_WB_, f_B_, altitude_asl_m_, dt, powered,
                      state_machine_.TimeSinceLaunch(in.time_us));
  }
  UpdateVertical(before, flying, dt, in.time_us);
  if (!vertical_known_ && !vertical_restart_ && vertical_.sigma_speed_mps() < kKnownSpeedSigma_mps)
    vertical_known_ = true;

  StateMachineInputs sm;
  sm.time_us = in.time_us;
  sm.imu_valid = imu_valid_;
  sm.lin_accel_mps2 = Norm(lin_accel_B_);
  sm.accel_mps2 = Norm(f_B_);
  sm.rate_radps = Norm(w_B_);
  sm.thrust_n = imu_lost_ ? NAN : estimator_.thrust_n();
  sm.altitude_valid = altitude_valid_;
  sm.altitude_agl_m = altitude_agl_m_;
  sm.imu_trusted = !imu_lost_;
  sm.vertical_valid = vertical_valid();
  sm.vertical_agl_m = vertical_.height_m();
  sm.vertical_sigma_m = vertical_.sigma_height_m();
  sm.vertical_speed_mps = vertical_.speed_mps();
  const FlightState now = state_machine_.Update(sm);
  if (now == FlightState::kInitial && !state_machine_.launch_pending()) {
    estimator_.Reset();
    imu_lost_ = false;  // back on the pad (a false launch): the watch starts again
    imu_bad_ = false;
  }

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
  if (now == FlightState::kAscent && config_.control_enabled && !resumed_ && !imu_lost_) {
    const GimbalCommand cmd = controller_.Update(
        error_filtered_B_, rate_filtered_B_, estimator_.inertia_transverse_kgm2(),
        estimator_.thrust_n(), estimator_.moment_arm_m(), dt);
    // A rolling rocket turns the command on before the nozzle answers: turned back against it.
    const GimbalCommand turned =
        TurnAgainstRoll(cmd, w_B_.z, RollLead(config_), config_.max_gimbal_rad);
    out.gimbal_x_rad = turned.x_rad;
    out.gimbal_y_rad = turned.y_rad;
  } else {
    controller_.Reset();  // centred, and the integral starts from zero at launch
  }
  out.pyro_drogue = state_machine_.pyro_drogue();
  out.pyro_main = state_machine_.pyro_main();

  if (log != nullptr) {
    if (!log_failed_ || static_cast<int32_t>(in.time_us - log_retry_us_) >= 0) {
      WriteLog(in, out, log);
      if (now != before) log->Flush();
      log_failed_ = !log->ok();
      if (log_failed_) log_retry_us_ = in.time_us + 1000000u;
    }
  }
  SaveFlight(in.time_us);
  return out;
}

void FlightComputer::WriteLog(const Inputs& in, const Outputs& out, LogSink* log) {
  if (!header_written_) {
    log->Write(kLogVersionLine, sizeof(kLogVersionLine) - 1);
    log->Write(kLogColumns, sizeof(kLogColumns) - 1);
    if (config_.provenance[0] != '\0') {
      char line[kProvenanceCapacity + kHeaderHashCapacity + 24];
      TextBuffer b(line, sizeof(line));
      b.Append("# gains: ");
      b.Append(config_.provenance);
      if (config_.header_hash[0] != '\0') {
        b.Append("; header=");
        b.Append(config_.header_hash);
      }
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
