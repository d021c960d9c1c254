// The identification's problem; see prepare.hpp.
#include "prepare.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinematics.hpp"
#include "tvc/core/atmosphere.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/tuner/base/residual_stats.hpp"

namespace tvc::tuner::identify_detail {

namespace {

// The least command activity identifiable from: the RMS of the command about its mean, on the
// more active axis, at the servo's resolution (the default airframe's 0.05 deg).
constexpr double kLeastActivityRad = 0.05 * kDegToRad;
// The gyro's bias prior without pad rows (BNO055: +-1 deg/s zero-rate offset after calibration).
constexpr double kGyroBiasPriorNoPad = 1.0 * kDegToRad;
// The gyro's resolution (1/16 deg/s) over sqrt(12): the floor of the pad mean's scatter.
constexpr double kGyroFloor = (kDegToRad / 16.0) / 3.4641;
// The least window: a few servo time constants and a turn of the crossover's mode.
constexpr double kLeastWindowS = 1.0;
// Rows further apart than this many ticks start a new segment (lost rows).
constexpr double kGapTicks = 3.0;
// The BNO055's gyro range: 2000 deg/s.
constexpr double kGyroClipRadps = 2000.0 * kDegToRad;
// The wind's profile: the power law above the reference height (data/scenarios/default.toml).
constexpr double kWindReferenceM = 10.0;
constexpr double kShear = 0.14;

[[noreturn]] void Fail(const LoggedFlight& log, const std::string& what) {
  throw std::runtime_error(log.source + ": " + what);
}

// The command as the servo driver latches it (gimbal_actuator.hpp): rounded to the resolution,
// clamped to the travel.
double LatchedCommand(const GimbalParams& g, double c) {
  const double res = g.resolution_deg * kDegToRad;
  if (res > 0.0) c = res * std::round(c / res);
  const double max = g.max_angle_deg * kDegToRad;
  return std::clamp(c, -max, max);
}

}  // namespace

Prepared Prepare(const Airframe& airframe, const LoggedFlight& log, const IdentifyOptions& opt) {
  if (log.format != LogFormat::kOwn)
    Fail(log, "identify needs the flight computer's own log (tvc-flight-log), not " +
                  LogFormatName(log.format));
  std::string missing;
  if (!log.gyro_radps) missing += " gyro_x_radps..gyro_z_radps";
  if (!log.gimbal_cmd_rad) missing += " gimbal_x_rad, gimbal_y_rad";
  if (!log.thrust_n) missing += " thrust_n";
  if (!log.mass_kg) missing += " mass_kg";
  if (!log.vel_W_mps) missing += " vel_x_mps..vel_z_mps";
  if (!missing.empty()) Fail(log, "the log lacks the columns identify needs:" + missing);
  const std::size_t n = log.time_s.size();
  std::size_t a0 = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (log.state[i] == "ASCENT") {
      a0 = i;
      break;
    }
  }
  if (a0 == n) Fail(log, "no ASCENT rows: the log has no controlled flight to identify from");
  std::size_t a1 = a0;
  while (a1 + 1 < n && log.state[a1 + 1] == "ASCENT") ++a1;

  Prepared p;
  IdData& d = p.pb.data;
  const Vehicle v = BuildVehicle(airframe);
  // Rail exit: the vertical speed integrated from launch reaches the rail's length.
  std::size_t exit = a0;
  double climbed = 0.0;
  const std::vector<double>& vz_log = *log.vertical_speed_mps;
  while (exit < a1 && climbed < airframe.rail.length_m) {
    climbed += 0.5 * (vz_log[exit] + vz_log[exit + 1]) * (log.time_s[exit + 1] - log.time_s[exit]);
    ++exit;
  }
  if (log.time_s[a1] - log.time_s[exit] < kLeastWindowS) {
    Fail(log, "the controlled flight after the rail lasts " +
                  fmt::format("{:.3g}", log.time_s[a1] - log.time_s[exit]) + " s, under the " +
                  fmt::format("{:.3g}", kLeastWindowS) + " s identify needs");
  }

  // The gyro's pad bias per axis.
  std::vector<std::size_t> pad;
  for (std::size_t i = 0; i < a0; ++i)
    if (log.state[i] == "INITIAL") pad.push_back(i);
  const std::vector<std::array<double, 3>>& gyro = *log.gyro_radps;
  const std::vector<std::array<double, 2>>& cmd = *log.gimbal_cmd_rad;
  std::array<double, kAxes> bias_w{};
  std::array<double, 3> pad_bias3{};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> g(n);
    for (std::size_t i = 0; i < n; ++i) g[i] = gyro[i][static_cast<std::size_t>(a)];
    const PadMean pm = MeanOfPadRows(g, pad, kGyroFloor);
    pad_bias3[static_cast<std::size_t>(a)] = pm.count >= 2 ? pm.mean : 0.0;
    if (a < kAxes) {
      p.pad_bias[static_cast<std::size_t>(a)] = pad_bias3[static_cast<std::size_t>(a)];
      bias_w[static_cast<std::size_t>(a)] = pm.count >= 2 ? pm.standard_error : kGyroBiasPriorNoPad;
    }
  }
  if (pad.size() < 2) p.res.notes.push_back("no pad rows: the gyro bias prior is 1 deg/s wide");

  // The window's inputs, from launch (the command's history) to the last ASCENT row.
  const double site = log.site_elevation_m.value_or(0.0);
  const double area = v.reference_area;
  const Kinematics kin = RebuildKinematics(log, v, a0, a1, pad_bias3, site, p.res);
  for (std::size_t i = a0; i <= a1; ++i) {
    d.t.push_back(log.time_s[i]);
    const double m = (*log.mass_kg)[i];
    const double left =
        std::clamp(m - v.mass.rocket_mass - v.mass.casing_mass, 0.0, v.mass.propellant_mass);
    const MassProperties mp =
        v.mass.Properties((v.mass.propellant_mass - left) * v.exhaust_velocity, v.exhaust_velocity);
    const double arm = v.pivot_m - mp.cg_m;
    d.control.push_back(kin.thrust_n[i - a0] * arm / mp.inertia_transverse);
    const double speed = kin.vel_W[i - a0].norm();
    const double rho = AirDensity(site + log.altitude_agl_m[i]);
    const double qbar = 0.5 * rho * speed * speed;
    d.stiffness.push_back(v.cn_alpha * qbar * area * (v.cp_m - mp.cg_m) / mp.inertia_transverse);
    d.damping.push_back(PitchDamping(v, rho, speed, mp.cg_m) / mp.inertia_transverse);
    d.speed.push_back(std::max(speed, 1.0));
    for (int a = 0; a < kAxes; ++a) {
      d.axis[a].command.push_back(cmd[i][static_cast<std::size_t>(a)]);
      d.axis[a].latched.push_back(
          LatchedCommand(airframe.gimbal, cmd[i][static_cast<std::size_t>(a)]));
      d.axis[a].gyro.push_back(gyro[i][static_cast<std::size_t>(a)]);
    }
  }
  const std::size_t m = d.t.size();
  const int first = static_cast<int>(exit - a0);
  for (int a = 0; a < kAxes; ++a) {
    d.axis[a].pad_bias = p.pad_bias[static_cast<std::size_t>(a)];
    d.axis[a].incidence.assign(m, 0.0);
    d.axis[a].wind_coef.assign(m, {0.0, 0.0});
  }
  // The incidence: the rebuilt velocity in the rebuilt attitude (kinematics.hpp).
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = a0 + k;
    const Eigen::Matrix3d R = kin.q_WB[k].toRotationMatrix();  // body to launch frame
    const Eigen::Vector3d v_B = R.transpose() * kin.vel_W[k];
    const double speed = d.speed[k];
    // The moment turns the nose toward the air's velocity: body z x v_air (rocket_sim.cpp).
    d.axis[0].incidence[k] = -v_B.y() / speed;
    // The wind at the reference height, grown with height by the power law of the default
    // scenario's open terrain (exponent 1/7).
    const double shear =
        std::pow(std::max(log.altitude_agl_m[i], kWindReferenceM) / kWindReferenceM, kShear);
    d.axis[0].wind_coef[k] = {shear * R(0, 1) / speed, shear * R(1, 1) / speed};
    d.axis[1].incidence[k] = v_B.x() / speed;
    d.axis[1].wind_coef[k] = {-shear * R(0, 0) / speed, -shear * R(1, 0) / speed};
  }

  // Timing: the control tick from the rows' spacing (median), the loop's part of the delay.
  std::vector<double> dt;
  for (std::size_t k = 1; k < m; ++k) dt.push_back(d.t[k] - d.t[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double tick = dt[dt.size() / 2];
  p.res.control_rate_hz = 1.0 / tick;
  // The command is held over the tick (half a tick behind the line through the rows) and the
  // servo driver takes it at its next frame (half a frame later on average).
  p.res.loop_delay_s = 0.5 * tick + 0.5 / airframe.gimbal.update_hz;
  // The frame's phase against the loop is the servo's own (its PWM timer runs free): the wait
  // is uniform over a frame, its sigma frame / sqrt(12).
  p.res.loop_delay_sigma_s = 1.0 / (airframe.gimbal.update_hz * std::sqrt(12.0));
  p.res.zero_floor_deg = airframe.gimbal.resolution_deg / std::sqrt(12.0);
  d.substep_s = 0.5 * tick;

  // Noise and activity per axis over the predicted rows.
  std::vector<int> idx;
  for (std::size_t k = static_cast<std::size_t>(first); k < m; ++k)
    idx.push_back(static_cast<int>(k));
  double activity = 0.0;
  for (int a = 0; a < kAxes; ++a) {
    const AxisData& ax = d.axis[a];
    p.noise[a] = std::max(HighFrequencySigma(d.t, ax.gyro, idx), ResolutionSigma(ax.gyro, idx));
    p.noise[a] = std::max(p.noise[a], kGyroFloor);
    double mean = 0.0;
    for (int k : idx) mean += ax.command[static_cast<std::size_t>(k)];
    mean /= static_cast<double>(idx.size());
    double sq = 0.0;
    for (int k : idx) {
      const double e = ax.command[static_cast<std::size_t>(k)] - mean;
      sq += e * e;
    }
    p.command_rms[a] = std::sqrt(sq / static_cast<double>(idx.size()));
    for (std::size_t j = 1; j < idx.size(); ++j) {
      const auto k = static_cast<std::size_t>(idx[j]);
      p.res.command_rate_max_dps =
          std::max(p.res.command_rate_max_dps,
                   std::abs(ax.command[k] - ax.command[k - 1]) / (d.t[k] - d.t[k - 1]) * kRadToDeg);
    }
    activity = std::max(activity, p.command_rms[a]);
  }
  if (!(activity >= kLeastActivityRad)) {
    Fail(log, "no control activity to identify from: the gimbal command varies by " +
                  fmt::format("{:.3g}", activity * kRadToDeg) +
                  " deg RMS over the controlled ascent (" +
                  fmt::format("{:.3g}", kLeastActivityRad * kRadToDeg) +
                  " deg at least; was the control off?)");
  }

  // Clipped gyro rows weigh nothing: at the chip's range, or on a plateau at the largest |rate|
  // of the window (five rows or more at exactly that value: a range set below the chip's).
  for (int a = 0; a < kAxes; ++a) {
    const AxisData& ax = d.axis[a];
    std::vector<double>& w = p.pb.row_weight[static_cast<std::size_t>(a)];
    w.assign(m, 1.0);
    double peak = 0.0;
    for (int k : idx) peak = std::max(peak, std::abs(ax.gyro[static_cast<std::size_t>(k)]));
    int at_peak = 0;
    for (int k : idx) at_peak += std::abs(ax.gyro[static_cast<std::size_t>(k)]) == peak ? 1 : 0;
    const double clip = at_peak >= 5 ? peak : kGyroClipRadps;
    int clipped = 0;
    for (int k : idx) {
      if (std::abs(ax.gyro[static_cast<std::size_t>(k)]) >= clip * (1.0 - 1e-9)) {
        w[static_cast<std::size_t>(k)] = 0.0;
        ++clipped;
      }
    }
    if (clipped > 0) {
      p.res.notes.push_back(std::to_string(clipped) + " rows of gyro_" + (a == 0 ? "x" : "y") +
                            " clipped at " + fmt::format("{:.4g}", clip) +
                            " rad/s: left out of the comparison");
    }
    p.res.clipped_rows += clipped;
  }

  // Segments: every segment_s, and anew after lost rows.
  int start = first;
  for (int k = first + 1; k <= static_cast<int>(m); ++k) {
    const bool end = k == static_cast<int>(m);
    const bool gap =
        !end &&
        d.t[static_cast<std::size_t>(k)] - d.t[static_cast<std::size_t>(k - 1)] > kGapTicks * tick;
    const bool full =
        !end &&
        d.t[static_cast<std::size_t>(k)] - d.t[static_cast<std::size_t>(start)] >= opt.segment_s;
    if (end || gap || full) {
      if (k - 1 > start) d.segments.push_back({start, k - 1});
      start = k;
    }
  }
  p.res.t_start_s = d.t[static_cast<std::size_t>(first)];
  p.res.t_end_s = d.t.back();
  p.res.source = log.source;
  if (log.state[a1] == "ASCENT" && a1 + 1 == n)
    p.res.notes.push_back("the log ends in ASCENT: identified on the controlled flight it holds");

  // Priors and the starting point.
  Problem& pb = p.pb;
  Priors& pr = pb.prior;
  pr.centre.global = {
      std::log(airframe.gimbal.time_constant_s > 0.0 ? airframe.gimbal.time_constant_s : 0.02),
      std::log(airframe.gimbal.rate_limit_dps * kDegToRad),
      0.0,
      0.0,
      airframe.gimbal.deadband_deg * kDegToRad,
      0.0,
      0.0,
      0.0};
  pr.global_w = {opt.prior_tau_rel,
                 opt.prior_rate_rel,
                 0.0,
                 opt.prior_scale_rel,
                 opt.prior_play_deg * kDegToRad,
                 opt.prior_wind_mps,
                 opt.prior_wind_mps,
                 opt.prior_play_deg * kDegToRad};
  for (int a = 0; a < kAxes; ++a) {
    pr.centre.axis[a] = {0.0, p.pad_bias[a], 0.0};
    pr.axis_w[a] = {opt.prior_zero_deg * kDegToRad, bias_w[a], opt.prior_incidence_deg * kDegToRad};
  }
  pb.x.global = pr.centre.global;
  pb.x.global[kDelay] = p.res.loop_delay_s - 0.5 * tick;
  pb.x.axis = pr.centre.axis;
  for (const Segment& s : d.segments) {
    const auto k = static_cast<std::size_t>(s.first);
    pb.x.start_rate.push_back(
        {d.axis[0].gyro[k] - p.pad_bias[0], d.axis[1].gyro[k] - p.pad_bias[1]});
  }
  pb.x.moment.assign(d.segments.size(), {0.0, 0.0});
  // The segments' moments: one sigma, the aerodynamic moment of an incidence the model does not
  // see (the gusts, the flown rocket's CG and CP against the file's) at the segment's mean
  // stiffness, with the gimbal's moment at a small angle (at the window's mean effectiveness) on
  // top where the air is slow.
  double control_mean = 0.0;
  for (std::size_t k = static_cast<std::size_t>(first); k < m; ++k) control_mean += d.control[k];
  control_mean /= static_cast<double>(m - static_cast<std::size_t>(first));
  const double floor_moment = std::max(control_mean, 1e-6) * opt.prior_moment_deg * kDegToRad;
  for (const Segment& sg : d.segments) {
    double ka = 0.0;
    for (int k = sg.first; k <= sg.last; ++k) ka += d.stiffness[static_cast<std::size_t>(k)];
    ka /= static_cast<double>(sg.last - sg.first + 1);
    pr.segment_moment_w.push_back(
        std::hypot(std::abs(ka) * opt.prior_moment_incidence_deg * kDegToRad, floor_moment));
  }
  pb.sigma = p.noise;
  p.res.segments = static_cast<int>(d.segments.size());
  return p;
}

}  // namespace tvc::tuner::identify_detail
