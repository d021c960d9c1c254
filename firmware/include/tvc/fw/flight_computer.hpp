// The flight computer: one Update per control tick (100 Hz) with the newest sensor samples,
// returning the gimbal and pyro outputs and (optionally) writing one log row. It owns the state
// machine, the ascent estimator, the attitude propagator, the filters and the controller; the
// Teensy glue and the SIL harness own the clock, the drivers and the sink.
//
// Per tick: sanitise the samples. An IMU sample is unusable when invalid, not finite, with a
// non-unit quaternion (the chip out of its fusion mode, e.g. after a reset), at full scale (a
// gyro axis at its range, a transverse accelerometer axis at the clip) or, in flight, frozen
// (the same six readings Config::imu_freeze_count times running in powered or coasting flight);
// the last usable one is kept,
// and unusable for Config::imu_loss_s in powered or coasting flight the IMU is lost for the
// flight: the gimbal is centred, the estimator stops, the vertical filter runs on the barometer.
// Barometer readings pass a median of the last five (spike rejection) and a Butterworth low-pass
// (Config::altitude_cutoff_hz) for the logged altitude, the launch confirmation and the landing;
// the pad altitude is their average while in INITIAL, and the pad readings' spread is the
// barometer's noise. In flight each raw reading also updates the vertical filter
// (vertical_filter.hpp) through its gate; the barometer is unhealthy when stale
// (Config::baro_timeout_s), stuck (Config::baro_stuck_count identical readings) or rejected
// Config::baro_reject_count times running. The vertical filter predicts with the estimator's
// a_W,z while the IMU is trusted (ASCENT, CRUISE), with gravity and drag after burnout or a wide
// uncertainty during the burn without it, and with |f| - g (or 0) under the parachutes; its speed
// and height give apogee and the main (state_machine.hpp). Attitude is the fused quaternion on the
// pad and, with use_gyro_attitude, propagated from the gyro from the start of the launch run-up
// (q <- q (x) exp(w dt / 2), eq. 3.11 of docs/DESIGN.md); the estimator integrates over the run-up
// and is reset on the pad otherwise, powered (thrust estimated, propellant burnt, the nominal curve
// used while the accelerometer clips) in the run-up and ASCENT only; the tilt error and body rates
// pass the controller's Butterworth (Config::cutoff_hz); the controller acts only in ASCENT. The
// tick's dt is the clock's (a late or skipped tick integrates over the time that passed) up to
// kMaxDt_s. A log sink that reports a failure gets no rows for a second, then one try.
#pragma once

#include <cstddef>
#include <cstdint>

#include "tvc/fw/config.hpp"
#include "tvc/fw/controller.hpp"
#include "tvc/fw/estimator.hpp"
#include "tvc/fw/filter.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/fw/log_format.hpp"
#include "tvc/fw/math.hpp"
#include "tvc/fw/persist.hpp"
#include "tvc/fw/state_machine.hpp"
#include "tvc/fw/vertical_filter.hpp"

namespace tvc::fw {

class FlightComputer {
 public:
  // store (may be null): where the flight is saved every tick and, at construction, resumed
  // from after a reset (persist.hpp). It must outlive the FlightComputer.
  explicit FlightComputer(const Config& config, FlightStore* store = nullptr);

  // log may be null: then no formatting work is done. The header lines (version, columns, the
  // gains' provenance as a '#' line, and after a reset a '#' line saying what was resumed) go
  // out on the first call with a sink; the sink is flushed on every state change.
  Outputs Update(const Inputs& in, LogSink* log);

  // Arming: the glue drives the pyro gates only while armed (the SIL flies armed); saved with
  // the flight, so a reset keeps it.
  void SetArmed(bool armed) { armed_ = armed; }
  // The console's bench (console.hpp, BenchRecording): before Update, whether a recorded bench
  // sequence drives the gimbal this tick and its angles. While it does (on the pad), the log's
  // rows carry those angles in gimbal_x_rad, gimbal_y_rad, and each sequence starts with the line
  // "# bench" (kLogBenchLine) and ends with "# bench end" (kLogBenchEndLine): the log reader's
  // mark of a bench log and of its recorded rows.
  void SetBenchCommand(bool active, float x_rad, float y_rad) {
    bench_active_ = active;
    bench_x_ = x_rad;
    bench_y_ = y_rad;
  }
  bool armed() const { return armed_; }
  // This flight was resumed after a reset in flight (the gimbal then stays centred).
  bool resumed() const { return resumed_; }

  FlightState state() const { return state_machine_.state(); }
  const Config& config() const { return config_; }
  const Estimator& estimator() const { return estimator_; }
  const StateMachine& state_machine() const { return state_machine_; }
  const AttitudeController& controller() const { return controller_; }
  const Quat& attitude() const { return q_WB_; }  // the q_WB the estimator and controller use
  const Vec3& tilt_error_filtered() const { return error_filtered_B_; }
  float altitude_agl_m() const { return altitude_agl_m_; }
  bool altitude_valid() const { return altitude_valid_; }
  float pad_altitude_m() const { return pad_altitude_m_; }
  const Vec3& gyro_bias() const { return gyro_bias_B_; }
  // Health as the flight computer judges it.
  bool imu_usable() const { return imu_valid_; }  // this tick's sample
  bool imu_lost() const { return imu_lost_; }     // for the rest of the flight
  bool baro_healthy() const { return altitude_valid_; }
  float baro_sigma_m() const;  // the pad-measured noise (floored)
  const VerticalFilter& vertical_filter() const { return vertical_; }
  bool vertical_valid() const;
  bool log_failed() const { return log_failed_; }

  // A clock step longer than this is a glitch, not a late tick: the nominal dt is used.
  static constexpr float kMaxDt_s = 1.0f;
  // After a resume the vertical filter restarts on the barometer with its speed this uncertain,
  // and is valid again once that uncertainty is below kKnownSpeedSigma_mps (a fifth of the
  // speed error the drogue window allows).
  static constexpr float kRestartSpeedSigma_mps = 100.0f;
  // After a run of gated readings: the speed from the barometer's slope, to within this.
  static constexpr float kRejectResetSpeedSigma_mps = 30.0f;
  static constexpr float kKnownSpeedSigma_mps = 3.0f;

 private:
  static constexpr int kMedianWindow = 5;

  void ProcessImu(const ImuSample& imu);
  void ProcessBaro(const BaroSample& baro, uint32_t now_us);
  // Vertical filter: predict over dt for the state before this tick, then this tick's reading.
  void UpdateVertical(FlightState state, bool flying, float dt, uint32_t now_us);
  bool BaroStuck() const;
  float BaroRunSpeed(float rise_m, float span_s, float a_mps2) const;
  void WriteLog(const Inputs& in, const Outputs& out, LogSink* log);

  void SaveFlight(uint32_t now_us);

  Config config_;
  FlightStore* store_;
  bool resume_pending_ = false;
  PersistedFlight resume_;
  bool resumed_ = false;
  bool resume_logged_ = false;
  bool attitude_seeded_ = false;
  bool armed_ = false;
  StateMachine state_machine_;
  Estimator estimator_;
  AttitudeController controller_;
  LowPass2 rate_x_, rate_y_, error_x_, error_y_, altitude_filter_;
  float nominal_dt_s_;

  bool started_ = false;
  uint32_t last_time_us_ = 0;
  bool imu_valid_ = false;
  bool imu_ever_valid_ = false;
  Vec3 f_B_, lin_accel_B_, w_B_;
  Vec3 gyro_bias_B_;
  uint32_t gyro_bias_count_ = 0;
  bool have_fused_ = false;
  Quat q_fused_WB_, q_WB_;
  Vec3 rate_filtered_B_, error_filtered_B_;

  float baro_window_[kMedianWindow] = {};
  int baro_count_ = 0;
  int baro_next_ = 0;
  bool have_baro_ = false;
  uint32_t last_baro_us_ = 0;
  float baro_median_m_ = 0.0f;
  uint32_t pad_count_ = 0;
  float pad_altitude_m_ = 0.0f;
  float altitude_asl_m_ = 0.0f;
  float altitude_agl_m_ = 0.0f;
  bool altitude_valid_ = false;

  // Health bookkeeping (see the banner).
  bool flying_ = false;     // launch run-up, ASCENT or CRUISE (the IMU loss watch)
  float last_imu_[6] = {};  // accel and gyro of the previous usable-looking sample
  uint32_t imu_same_count_ = 0;
  bool imu_bad_ = false;
  uint32_t imu_bad_since_us_ = 0;
  bool imu_lost_ = false;
  bool baro_fresh_ = false;  // a valid, finite reading this tick
  float baro_raw_m_ = 0.0f;
  float last_baro_raw_m_ = 0.0f;
  uint32_t baro_same_count_ = 0;
  // Stuck, seen through spikes: the median of the window unchanged reading after reading.
  float last_baro_median_m_ = 0.0f;
  uint32_t baro_median_same_count_ = 0;
  // Stuck, latched: until baro_stuck_count readings in a row differ from the stuck value
  // (spikes between stuck readings would otherwise clear it in a few readings).
  bool baro_stuck_latched_ = false;
  float baro_stuck_value_m_ = 0.0f;
  uint32_t baro_unstuck_run_ = 0;
  uint32_t baro_reject_run_ = 0;
  // The start of the current run of gated readings: the median then, and when.
  float reject_start_median_m_ = 0.0f;
  uint32_t reject_start_us_ = 0;
  float baro_interval_s_ = 0.0f;  // between the last two fresh readings
  float baro_var_m2_ = 0.0f;
  uint32_t baro_var_count_ = 0;
  VerticalFilter vertical_;
  bool vertical_known_ = true;     // false after a resume until the filter has settled again
  bool vertical_restart_ = false;  // after a resume: restart on the next barometer reading

  bool header_written_ = false;
  bool log_failed_ = false;
  bool bench_active_ = false;
  bool bench_logged_ = false;
  float bench_x_ = 0.0f, bench_y_ = 0.0f;
  uint32_t log_retry_us_ = 0;
  char row_[kLogRowCapacity] = {};
};

}  // namespace tvc::fw
