// tvc-tune identify: the pitch/yaw plant of the flown loop from the flight computer's own log.
//
// Output-error identification (docs/commands/identify.md): the model of the loop's plant per
// transverse axis, driven by the logged gimbal commands, is compared with the logged gyro rates
// over the controlled ascent (the ASCENT rows), and Ceres adjusts its parameters:
//
//   u(t)   = c(t - D)                       the command, linear between the rows, D late
//   servo  d' = (u - d) / tau, |d'| <= R   first-order lag with a rate limit (smoothed: tanh)
//   w'     = -s B(t) (d + d0) + K_a(t) (u_w / V(t) - theta(t)) + K_q(t) w
//   gyro   = w + b
//
// with B = T l / I' from the log's thrust and mass and the airframe's mass model, K_a and K_q
// the airframe's Barrowman restoring and damping figures at the log's speed and the standard
// atmosphere's density, theta the attitude about the axis since launch (the logged rates
// integrated), u_w the crosswind at the axis (m/s, a nuisance: what the aerodynamic moment of the
// flight's wind needs). Fitted: tau, R, D, s (shared by both axes), d0, b, u_w per axis, and
// the rate at the start of each kSegment_s segment (multiple shooting: the turbulence's moments
// make a single 7 s simulation drift). D is the whole sensor-to-command delay; its loop part is
// known from the firmware's schedule (half a control tick for the command held over the tick,
// half a servo frame for the servo's refresh), the IMU latency is the rest.
//
// The stages (solve.cpp): a scan of D on a grid with the rest fitted at each point, then every
// parameter with D free (least squares, then the Huber loss), then again with each axis's sigma
// raised to its residual RMS and for the residuals' lag-one autocorrelation. Sigmas come from the
// dense covariance; a parameter whose sigma is not under half its prior width is flagged not
// identifiable from the log.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/tuner/formats/flight_log.hpp"
#include "tvc/tuner/formats/json_writer.hpp"

namespace tvc::tuner {

struct IdentifyOptions {
  double huber_k = 3.0;  // Huber loss threshold, in sigmas
  // Prior widths, one sigma on the logarithm (tau, R, s) or absolute (d0 in deg, u_w in m/s).
  double prior_tau_rel = 1.0;
  double prior_rate_rel = 0.3;
  // The control effectiveness T l / I' is known to about 10 %: the thrust is measured (the axial
  // specific force), the rest is the file's inertia and CG and the linkage's ratio.
  double prior_scale_rel = 0.1;
  double prior_zero_deg = 1.0;
  double prior_wind_mps = 5.0;
  double prior_play_deg = 0.5;
  double prior_incidence_deg = 1.0;
  // Each segment's unmodelled moment: the aerodynamic moment of this incidence at the segment's
  // stiffness, and the gimbal's at prior_moment_deg (the window's mean effectiveness), in
  // quadrature (about 0.12 rad/s^2 at rail exit and 0.6 rad/s^2 at max q on the default rocket).
  double prior_moment_incidence_deg = 0.35;
  double prior_moment_deg = 0.1;
  double segment_s = 0.5;       // multiple-shooting segment
  double max_delay_s = 0.08;    // the scan's upper end
  double delay_grid_s = 0.005;  // the scan's step
};

struct IdentifiedParameter {
  std::string name;
  std::string unit;
  double value = 0.0;
  double sigma = 0.0;
  double prior = 0.0;
  double prior_sigma = 0.0;
  bool fitted = true;
  bool identifiable = false;
  bool nuisance = false;  // there to carry its uncertainty into the others'
};

struct IdentifyAxis {
  std::string name;  // "x" or "y"
  int samples = 0;
  double noise_sigma = 0.0;  // the gyro's high-frequency noise
  double sigma = 0.0;        // the final solve's (residual RMS, autocorrelation)
  double rms = 0.0;          // residual RMS, rad/s
  double lag_one_correlation = 0.0;
  double command_rms_deg = 0.0;  // the command's activity about its mean
};

struct IdentifyResult {
  std::string source;
  double t_start_s = 0.0, t_end_s = 0.0;  // the window (log time)
  double control_rate_hz = 0.0;           // from the rows' spacing
  double loop_delay_s = 0.0;              // the firmware's schedule's part of D
  double loop_delay_sigma_s = 0.0;        // its uncertainty: the servo frame's phase
  // The gimbal zero's floor: the servo's resolution (the command is rounded to it, so a zero
  // below it is not observable), resolution / sqrt(12), deg.
  double zero_floor_deg = 0.0;
  std::vector<IdentifiedParameter> parameters;
  std::vector<IdentifyAxis> axes;
  std::vector<std::string> correlation_names;
  std::vector<std::vector<double>> correlation;
  int segments = 0;
  int clipped_rows = 0;  // gyro rows left out (both axes)
  // The fastest the commands moved from one row to the next: a servo rate limit above it was
  // never asked for, so not identifiable.
  double command_rate_max_dps = 0.0;
  int iterations = 0;
  bool converged = false;
  bool covariance_ok = false;
  double solve_time_s = 0.0;
  std::vector<std::string> notes;

  // Throws std::out_of_range for an unknown name.
  const IdentifiedParameter& Get(const std::string& name) const;
};

// Throws std::runtime_error naming the log (a log without the control channels, without an
// ASCENT window long enough, without control activity; a fit that ran away).
IdentifyResult IdentifyFlight(const Airframe& airframe, const LoggedFlight& log,
                              const IdentifyOptions& options = {});

// The report: the command, the log, the window, `parameters` (name, unit, value, sigma, prior,
// prior_sigma, identifiable, nuisance), the axes' residuals, the correlation, the notes.
Json IdentifyReportJson(const IdentifyResult& r, const std::string& log_path,
                        const std::string& airframe_path);

// The scenario text `base_text` (a scenario TOML) with its hardware draws centred on the
// identified values: gimbal.time_constant and gimbal.rate_limit (relative to the airframe's
// figures; the rate limit only when identifiable), imu.latency_s (the mean read age less half
// the scenario's jitter), gimbal.zero_offset_deg, each a uniform draw of the identified value's
// mean and sigma (+-sqrt(3) sigma). Comments and the other keys stay as they were.
std::string IdentifiedScenarioToml(const IdentifyResult& r, const Airframe& airframe,
                                   const Scenario& base, const std::string& base_text,
                                   const std::string& log_path);

}  // namespace tvc::tuner
