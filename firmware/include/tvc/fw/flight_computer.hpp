// The flight computer: one Update per control tick (100 Hz) with the newest sensor samples,
// returning the gimbal and pyro outputs and (optionally) writing one log row. It owns the state
// machine, the ascent estimator, the attitude propagator, the filters and the controller; the
// Teensy glue and the SIL harness own the clock, the drivers and the sink.
//
// Per tick: sanitise the samples (an invalid or non-finite IMU sample keeps the last good one);
// barometer readings pass a median of the last five (spike rejection) and a Butterworth low-pass
// (Config::altitude_cutoff_hz), the pad altitude is their average while in INITIAL; attitude is
// the fused quaternion on the pad and, with use_gyro_attitude, propagated from the gyro from the
// start of the launch run-up (q <- q (x) exp(w dt / 2), seed eq. 3.11); the estimator integrates
// over the run-up and is reset on the pad otherwise, powered (thrust estimated, propellant
// burnt, the nominal curve used while the accelerometer clips) in the run-up and ASCENT only; the
// tilt error and body rates pass the controller's Butterworth (Config::cutoff_hz); the controller
// acts only in ASCENT.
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

 private:
  static constexpr int kMedianWindow = 5;

  void ProcessImu(const ImuSample& imu);
  void ProcessBaro(const BaroSample& baro, uint32_t now_us);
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

  bool header_written_ = false;
  char row_[kLogRowCapacity] = {};
};

}  // namespace tvc::fw
