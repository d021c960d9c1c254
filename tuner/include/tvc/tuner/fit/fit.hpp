// Fits the drag coefficient C_d and the exhaust velocity v_e (optionally a thrust scale and the
// ignition time) of the point-mass model to a logged flight, with their uncertainty.
//
// Model: the core's translational dynamics (translational.hpp: thrust curve, mass history from
// m_p(t) = m_p - s I(t - t_ign) / v_e, ISA density, axial drag; force_laws.hpp, the laws the
// 6-DoF model calls) integrated with RK4 from node to node (steps of at most max_step_s, every step
// split at the forcing's kinks by the 6-DoF model's own Rk4AcrossKinks, rk4.hpp), the nodes being
// every sample's time (a lagging sensor's less its latency), from rest on the pad, the pad holding
// the rocket until the net force points up the rail and the rail keeping the motion along its axis
// for its length. A log whose first altitude sample comes after the guessed ignition starts in
// flight: the model starts at that altitude with a fitted speed along the rail axis (parameter
// v_0, a nuisance; prior from a quadratic through the first 0.3 s of altitude samples). Channels
// may be NaN in a row (not sampled there). The rocket axis is the flight-path direction once the
// air speed exceeds kFlightPathSpeed (the rail's before), or on request the logged attitude (q_WB *
// e_z). Only the powered ascent and the coast up to the logged apogee are used: the model has no
// parachutes.
//
// Parameters, all in one templated trajectory functor differentiated with ceres::Jet
// (DynamicAutoDiffCostFunction, residual count set at run time; nothing is differentiated
// numerically): x = (ln C_d, ln v_e, ln s, t_ign, b_a, h_0, C_p, v_0). The logarithms keep the
// physical parameters positive. Priors from the airframe and motor files enter as soft residuals (x
// - x0) / w with w = 0.30 (C_d, about +-30 %), 0.15 (v_e), 0.05 (s) and 0.2 s (t_ign): stated in
// the report. Two nuisance parameters carry the error of what the fit measures on the pad rather
// than knows: b_a, the accelerometer's offset left after the pad mean is removed, and h_0, the
// altitude of the model's pad in the log's altitude (whose zero is a mean of noisy pad samples);
// each has the standard error of its pad mean as its prior width. Held at zero instead, their
// errors are constants over the whole flight, which the data average down further than the pad did,
// and would bias v_e beyond its sigma. C_p (on request) is the static port's pressure coefficient:
// the modelled altitude is z + h_0 - C_p |v|^2 / (2 g0). With a C_d(Mach) curve in the airframe
// (drag_curve.hpp) the fitted C_d scales the curve.
//
// Residuals r = (model - logged) / sigma, each under a Huber loss rho (scale huber_k, in sigmas).
// A Ceres LossFunction acts on a whole residual block, and the trajectory is one block, so the
// functor applies the loss per sample itself: r' = sign(r) sqrt(rho(r^2)), i.e. r' = r for
// |r| <= k and sign(r) sqrt(2 k |r| - k^2) beyond (sum r'^2 is the Huber cost; r' is C1 in r).
// The channels:
//   altitude AGL at every fresh barometer sample (a row repeating the previous row's value is a
//     held sample and is skipped, so a 50 Hz barometer in a 100 Hz log is not counted twice);
//   axial specific force (T + D . axis) / m where logged, with the pad reading's offset from g0
//     (the accelerometer's bias) removed, skipping rows within 2 % of the sensor's clip limit and
//     rows on the pad;
//   vertical speed only from a generic CSV (a mapped measurement such as GPS); the project's own
//     log and AltOS logs carry an estimator's output there, which is not a measurement.
// Noise levels: each channel's sigma is first estimated from its high-frequency content (the
// residual of each sample against the linear interpolation of its neighbours, whose variance is
// sigma^2 (1 + w1^2 + w2^2); median absolute value for robustness), then after a first solve
// raised to the channel's residual RMS where that is larger (model error counted as noise, so the
// covariance is not overconfident; the residuals clipped at huber_k times their robust scale
// first, so outliers do not dilute the channel), times sqrt((1 + rho) / (1 - rho)) for their
// lag-one correlation rho, and the problem is solved again.
//
// Ignition time: first guessed from the altitude (the time the log first exceeds 5 m, less the
// prior model's time to climb 5 m), then refined by a fit of t_ign alone on the first 1.5 s of
// the flight. Without fit_time_offset it then stays fixed; with it, it is fitted with the rest.
//
// Stages of FitFlight (fit.cpp): Prepare (prepare.cpp: the model, the priors, the window, every
// channel's samples with its noise level (noise.cpp), weighed by the log's ChannelFacts:
// measurement or estimate, latency, clip limit), SolveStages (solve.cpp: which parameters each
// solve frees is a mask named by parameter) and Report (report.cpp: residuals, covariance,
// parameters, apogees), all on the point-mass flight of flight_model.hpp (in tuner/src/fit/).
//
// Uncertainty: ceres::Covariance (dense SVD) at the solution, over the fitted parameters, priors
// included. Rule: a parameter is "not identifiable" when the covariance is rank deficient or its
// posterior sigma exceeds half its prior width (the data less than halve what the prior knew).
// One-sigma values of C_d, v_e, s are the log-sigma times the value (first order).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/tuner/formats/flight_log.hpp"

namespace tvc::tuner {

struct FitOptions {
  // The launch day's atmosphere (a scenario's [atmosphere], atmosphere_profile.hpp): the point
  // mass flies in its density, speed of sound and steady wind; nullptr: ISA, no wind.
  std::shared_ptr<const AtmosphereProfile> atmosphere;
  bool fit_thrust_scale = false;
  // The barometer's static-port error: the altitude reads C_p V^2 / (2 g0) low (a port in a
  // pressure field p + C_p q; core SensorScenario::baro_port_cp), C_p fitted from a prior 0 +-
  // prior_baro_port_cp. For fast flights, where it is the barometer's largest error.
  bool fit_baro_port = false;
  bool fit_time_offset = true;
  bool use_axial_accel = true;  // when the log has it
  // The logged q_WB for the axis. Off by default: a fused attitude (BNO055 NDOF, the own log's)
  // is pulled toward "vertical" by the thrust's specific force, which overstates the climb;
  // the flight-path direction is the better axis for a stable or controlled rocket.
  bool use_attitude = false;
  // TVC logs (own format): the thrust axis is the flight computer's held vertical until its
  // burnout, then the flight path (see prepare.cpp).
  bool tvc_held_axis = true;
  // Latency of the axial accelerometer, s (its samples compared with the model that much earlier,
  // between rows where need be); < 0: automatic, one 10 ms
  // fusion period for the own log, 0 for the others.
  double accel_latency_s = -1.0;
  bool use_vertical_speed = true;  // generic CSV only (see above)
  // Launch rail angle from vertical, deg (the rail leans toward +x, East; a point mass without
  // wind has no preferred azimuth). < 0: the airframe's rail (vertical, or its variation's).
  double rail_tilt_deg = -1.0;
  // Prior widths (one sigma): relative for C_d, v_e, thrust scale (on the logarithm); seconds for
  // the ignition time.
  double prior_cd_rel = 0.30;
  double prior_ve_rel = 0.15;
  double prior_scale_rel = 0.05;
  double prior_ignition_s = 0.2;
  double prior_baro_port_cp = 0.1;
  double huber_k = 3.0;  // Huber loss scale, in sigmas
  // RK4 steps of at most this between nodes (the 6-DoF model's step), each split at the kinks.
  double max_step_s = 0.01;
  int max_iterations = 100;
};

// Air speed above which the flight-path direction is taken as the rocket axis (no attitude log).
inline constexpr double kFlightPathSpeed = 5.0;

struct FitParameter {
  std::string name;          // "cd", "exhaust_velocity_mps", "thrust_scale", "ignition_time_s"
  double prior = 0.0;        // the file's value (ignition: the data's first estimate)
  double prior_sigma = 0.0;  // in the parameter's units
  double value = 0.0;
  double sigma = 0.0;  // posterior one-sigma (0 when not fitted)
  bool fitted = false;
  bool identifiable = true;
  bool nuisance = false;  // fitted only to carry its uncertainty (accel_offset_mps2)
};

struct FitChannel {
  std::string name;  // "altitude", "axial_accel", "vertical_speed"
  int samples = 0;
  double noise_sigma = 0.0;  // from the high-frequency content
  double sigma = 0.0;        // used in the final solve
  double rms = 0.0;          // residual RMS at the solution (units of the channel)
};

// One logged sample against the fitted model.
struct FitSample {
  double t_s = 0.0;          // log time of the row
  const char* channel = "";  // a FitChannel name
  double logged = 0.0;       // as fitted (the accelerometer's pad offset removed)
  double model = 0.0;        // the fitted model there (nuisance offsets included)
  double sigma = 0.0;        // the channel's sigma in the final solve
};

struct FitResult {
  // cd, exhaust_velocity_mps, thrust_scale, ignition_time_s, accel_offset_mps2, pad_altitude_m
  std::vector<FitParameter> parameters;
  // Correlation of the fitted parameters (order of `parameters`, fitted ones only).
  std::vector<std::string> correlation_names;
  std::vector<std::vector<double>> correlation;
  bool covariance_ok = false;
  std::vector<FitChannel> channels;
  std::vector<FitSample> samples;  // every observation, by model time (a lagging sensor's later)
  int iterations = 0;              // Ceres iterations, all solves
  double solve_time_s = 0.0;
  bool converged = false;
  std::string termination;  // Ceres' message of the final solve
  double t_start_s = 0.0;   // fit window, log time
  double t_end_s = 0.0;
  double logged_apogee_m = 0.0;
  double predicted_apogee_m = 0.0;  // fitted model flown on to its apogee
  double prior_apogee_m = 0.0;      // the same with the file's values
  std::string axis_source;          // "logged attitude" or "flight path"
  std::string prior_widths;         // the priors' widths as used, in words (for the report)
  std::vector<std::string> notes;

  const FitParameter& Get(const std::string& name) const;
};

// Throws std::runtime_error when the log cannot be fitted (no ascent, too few rows in the window),
// or when the fit ran away (a fitted value or sigma not finite; C_d, v_e or the thrust scale
// beyond a factor 20 from the airframe's).
FitResult FitFlight(const Airframe& airframe, const LoggedFlight& log,
                    const FitOptions& options = {});

}  // namespace tvc::tuner
