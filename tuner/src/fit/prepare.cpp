// The fit's log preparation; see prepare.hpp. Prepare runs the steps below in order: the model
// and the priors, the logged apogee, the ignition guess, the window (and a start in flight), the
// controller's held axis, every channel's rows, their noise levels, the pad altitude's prior, the
// samples, the integration nodes and the logged axis at each.
#include "prepare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "noise.hpp"
#include "tvc/core/atmosphere_profile.hpp"
#include "tvc/tuner/base/fs_util.hpp"

namespace tvc::tuner::fit_detail {

namespace {

// Threshold altitude of the ignition-time guess: 20 times the barometer noise of a hobby sensor
// (0.25 m), so that noise does not trigger it, and low enough to be within the first second.
constexpr double kGuessAltitude = 5.0;
// The integration starts this long before the guessed ignition (the rocket at rest on the pad).
constexpr double kLeadTime = 0.5;
// A log that starts in flight: its start speed's prior comes from a quadratic through the
// altitude samples of this much of the log's start (at least kStartRows of them); its width is
// kStartSpeedRel of the estimate plus kStartSpeedAbs (problem.hpp).
constexpr double kStartWindow = 0.3;
constexpr std::size_t kStartRows = 4;
// Pad rows needed to measure the accelerometer's offset there.
constexpr int kMinPadRows = 20;

using Rows = std::array<std::vector<int>, kChannelCount>;  // per channel, log row indices

// Whether channel ch is sampled in row i (NaN: not sampled there).
bool Sampled(const std::optional<std::vector<double>>& ch, std::size_t i) {
  return ch && std::isfinite((*ch)[i]);
}

Eigen::Vector3d AxisFromQuaternion(const std::array<double, 4>& q) {
  const Eigen::Quaterniond qw(q[0], q[1], q[2], q[3]);
  return (qw.normalized() * Eigen::Vector3d::UnitZ()).normalized();
}

// The window of log rows the fit uses, [i0, i1], and the guessed ignition time.
struct Window {
  std::size_t i0 = 0;
  std::size_t i1 = 0;
  double t_ign_guess = 0.0;
};

// The fixed model: the vehicle's translational dynamics, the site, the rail, the step and the
// Huber scale.
void SetUpModel(const Vehicle& vehicle, const Airframe& airframe, const LoggedFlight& log,
                const FitOptions& options, FitData& d, FitResult& res) {
  d.model = vehicle.Translational();
  if (airframe.site.elevation_m == 0.0 && log.site_elevation_m) {
    d.model.site_elevation_m = *log.site_elevation_m;
    res.notes.push_back("site elevation from the log: " + std::to_string(*log.site_elevation_m) +
                        " m");
  }
  if (d.model.atmosphere != nullptr) {
    const AtmosphereProfile& air = *d.model.atmosphere;
    const double pad = air.Offset(d.model.site_elevation_m);
    res.notes.push_back(
        "air from the scenario's [atmosphere] (" + std::to_string(air.levels().size()) +
        " levels): at the pad " + FormatDouble(air.Temperature(pad)) + " K, " +
        FormatDouble(air.Pressure(pad)) + " Pa, " + FormatDouble(air.Density(pad)) + " kg/m^3");
  }
  d.rail_axis_W = (vehicle.initial_attitude * Eigen::Vector3d::UnitZ()).normalized();
  if (options.rail_tilt_deg >= 0.0) {
    if (!(options.rail_tilt_deg < 90.0))
      throw std::runtime_error("fit: rail tilt " + std::to_string(options.rail_tilt_deg) +
                               " deg from vertical: must be below 90");
    const double tilt = options.rail_tilt_deg * kPi / 180.0;
    d.rail_axis_W = Eigen::Vector3d(std::sin(tilt), 0.0, std::cos(tilt));
  }
  d.rail_length = vehicle.rail_length;
  d.max_step = options.max_step_s;
  d.huber_k = options.huber_k;
}

// The priors' centres (the airframe's and motor's values) and widths (the options'); the
// measured ones (ignition, pad offsets, start speed) are set when measured.
void SetPriors(const Vehicle& vehicle, const FitOptions& options, Problem& pb) {
  pb.x0 = {std::log(vehicle.cd), std::log(vehicle.exhaust_velocity), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  pb.w = {options.prior_cd_rel,       options.prior_ve_rel,
          options.prior_scale_rel,    options.prior_ignition_s,
          kAccelOffsetPriorNoPad,     0.0,
          options.prior_baro_port_cp, 1.0};
  pb.x = pb.x0;
}

// The rows with an altitude sample (NaN: that channel was not sampled in the row).
std::vector<std::size_t> AltitudeRows(const LoggedFlight& log) {
  const std::vector<double>& alt = log.altitude_agl_m;
  std::vector<std::size_t> alt_rows;
  for (std::size_t i = 0; i < alt.size(); ++i)
    if (std::isfinite(alt[i])) alt_rows.push_back(i);
  if (alt_rows.size() < kMinLogRows)
    throw std::runtime_error(log.source + ": too few altitude samples to fit");
  return alt_rows;
}

// Logged apogee: the row of the highest altitude sample; the fit window ends there.
std::size_t ApogeeRow(const std::vector<double>& alt, const std::vector<std::size_t>& alt_rows) {
  std::size_t i_apogee = alt_rows.front();
  for (const std::size_t i : alt_rows)
    if (alt[i] > alt[i_apogee]) i_apogee = i;
  return i_apogee;
}

// The time the prior model, ignited at 0, takes to climb kGuessAltitude.
double ModelTimeToGuessAltitude(const FitData& base, const TranslationalParams<double>& prm) {
  FitData d = base;
  d.axis_W.clear();
  d.t = {0.0};
  d.in_flight = false;
  TranslationalParams<double> p0 = prm;
  p0.ignition_time = 0.0;
  PointMassFlight<double> flight(d, p0, 0.0);
  constexpr double kStep = 0.001;
  double t = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double z0 = flight.p().z();
    flight.AdvanceFrom(0, t, kStep);
    t += kStep;
    const double z1 = flight.p().z();
    if (z1 >= kGuessAltitude) return t - kStep * (z1 - kGuessAltitude) / (z1 - z0);
  }
  throw std::runtime_error("fit: the airframe's model does not climb " +
                           std::to_string(kGuessAltitude) + " m within 20 s of ignition");
}

// Ignition guess: the time the log first climbs through kGuessAltitude (the first of three
// consecutive altitude samples above it) less the prior model's time to climb that high.
double GuessIgnition(const LoggedFlight& log, const std::vector<std::size_t>& alt_rows,
                     std::size_t i_apogee, const Problem& pb) {
  const std::vector<double>& t = log.time_s;
  const std::vector<double>& alt = log.altitude_agl_m;
  std::size_t j_guess = alt_rows.size();
  for (std::size_t j = 1; j + 2 < alt_rows.size() && alt_rows[j] <= i_apogee; ++j) {
    if (alt[alt_rows[j]] > kGuessAltitude && alt[alt_rows[j + 1]] > kGuessAltitude &&
        alt[alt_rows[j + 2]] > kGuessAltitude) {
      j_guess = j;
      break;
    }
  }
  if (j_guess == alt_rows.size() || j_guess == 0)
    throw std::runtime_error(log.source + ": no ascent above " + std::to_string(kGuessAltitude) +
                             " m AGL before the apogee (after the first row)");
  const std::size_t ia = alt_rows[j_guess - 1], ib = alt_rows[j_guess];
  const double f_guess = (kGuessAltitude - alt[ia]) / (alt[ib] - alt[ia]);
  const double t_guess_log = t[ia] + std::clamp(f_guess, 0.0, 1.0) * (t[ib] - t[ia]);
  return t_guess_log - ModelTimeToGuessAltitude(pb.data, ParamsOf(pb.x0));
}

// A log that starts in flight, at row i0: the model starts at that sample's altitude with a
// fitted speed along the rail axis, its prior the slope at the start of a quadratic through the
// first samples.
void StartInFlight(const LoggedFlight& log, const std::vector<std::size_t>& alt_rows,
                   std::size_t i0, Problem& pb, FitResult& res) {
  const std::vector<double>& t = log.time_s;
  const std::vector<double>& alt = log.altitude_agl_m;
  FitData& d = pb.data;
  d.in_flight = true;
  d.start_altitude = alt[i0];
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  std::size_t used = 0;
  for (const std::size_t i : alt_rows) {
    if (used >= kStartRows && t[i] > t[i0] + kStartWindow) break;
    const double dt = t[i] - t[i0];
    const Eigen::Vector3d row(1.0, dt, dt * dt);
    ata += row * row.transpose();
    atb += row * alt[i];
    ++used;
  }
  const double v0 = ata.ldlt().solve(atb)[1];
  pb.x0[kStartSpeed] = pb.x[kStartSpeed] = v0;
  pb.w[kStartSpeed] = kStartSpeedRel * std::abs(v0) + kStartSpeedAbs;
  res.notes.push_back("the log starts in flight (" + FormatFigure(d.start_altitude) + " m, " +
                      FormatFigure(v0) +
                      " m/s from its first samples): the model starts there, its start "
                      "speed fitted");
}

// Window: from kLeadTime before the guessed ignition (or the first row) to the apogee. A log
// whose first altitude sample comes after the guessed ignition starts in flight there.
Window ChooseWindow(const LoggedFlight& log, const std::vector<std::size_t>& alt_rows,
                    std::size_t i_apogee, double t_ign_guess, Problem& pb, FitResult& res) {
  const std::vector<double>& t = log.time_s;
  const std::size_t n = t.size();
  Window w;
  w.t_ign_guess = t_ign_guess;
  std::size_t& i0 = w.i0;
  while (i0 + 1 < n && t[i0 + 1] <= t_ign_guess - kLeadTime) ++i0;
  if (t[alt_rows.front()] > t_ign_guess) {
    i0 = alt_rows.front();
    StartInFlight(log, alt_rows, i0, pb, res);
  }
  w.i1 = i_apogee;
  if (w.i1 < i0 + kMinLogRows)
    throw std::runtime_error(log.source + ": too few rows between ignition and apogee");
  res.t_start_s = t[i0];
  res.t_end_s = t[w.i1];
  return w;
}

// The controller's vertical: the flight computer starts its attitude from the fused quaternion
// on the pad, so the fusion's error there (the accelerometer's bias tilts its "down") is the
// angle at which it then holds the rocket, mirrored: where the pad quaternion says the truly
// vertical axis points, u, the steered axis sits at (-u_x, -u_y, u_z).
void HoldControllerAxis(const LoggedFlight& log, const FitOptions& options, FitData& d,
                        FitResult& res) {
  if (!(options.tvc_held_axis && log.q_WB && log.burnout_time_s && log.launch_time_s)) return;
  const std::vector<double>& t = log.time_s;
  const std::size_t n = t.size();
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  int count = 0;
  for (std::size_t i = 0; i < n && t[i] < *log.launch_time_s - 0.5; ++i, ++count)
    u += AxisFromQuaternion((*log.q_WB)[i]);
  if (count > 0) {
    u.normalize();
    d.held_axis_W = Eigen::Vector3d(-u.x(), -u.y(), u.z()).normalized();
    d.held_until_t = *log.burnout_time_s;
    res.notes.push_back(
        "axis held by the controller until its burnout at " + std::to_string(d.held_until_t) +
        " s, " + std::to_string(std::acos(std::clamp(d.held_axis_W.z(), -1.0, 1.0)) * 180.0 / kPi) +
        " deg from vertical (the pad fusion's error, mirrored)");
  }
}

// The altitude rows in the window, skipping held barometer samples (a row repeating the previous
// sample's value).
std::vector<int> AltitudeSampleRows(const std::vector<double>& alt,
                                    const std::vector<std::size_t>& alt_rows, const Window& w) {
  std::vector<int> rows;
  double previous = std::numeric_limits<double>::quiet_NaN();
  for (const std::size_t i : alt_rows) {
    const bool held = alt[i] == previous;  // a held barometer sample
    previous = alt[i];
    if (i < w.i0 || i > w.i1 || held) continue;
    rows.push_back(static_cast<int>(i));
  }
  return rows;
}

// The accelerometer's offset: the pad rows (before the window's ignition guess less
// kLeadTime / 2, while the rocket surely sits still) read g0 plus the bias. When there are enough
// of them the bias is removed from `accel` and the remaining offset's prior width set.
void RemoveAccelOffset(const LoggedFlight& log, const Window& w, std::vector<double>& accel,
                       Problem& pb, FitResult& res) {
  const std::vector<double>& t = log.time_s;
  const std::size_t n = t.size();
  std::vector<std::size_t> pad;
  for (std::size_t i = 0; i < n && t[i] < w.t_ign_guess - 0.5 * kLeadTime; ++i)
    if (Sampled(log.axial_accel_mps2, i)) pad.push_back(i);
  const PadMean m = MeanOfPadRows(accel, pad, kSigmaFloor[kAxialAccel]);
  if (m.count >= kMinPadRows) {
    const double accel_bias = m.mean - kG0;
    for (double& a : accel) a -= accel_bias;
    // The offset is measured, not known: the pad mean's standard error (white sensor noise,
    // the rocket still) is the prior width of the remaining offset, a nuisance parameter of
    // the fit. Held fixed, its error (about noise / sqrt(pad rows), e.g. 0.012 / sqrt(270) =
    // 7e-4 m/s^2 over a thousand flight rows) would bias C_d and v_e beyond their sigmas.
    pb.w[kAccelOffset] = m.standard_error;
    res.notes.push_back(
        "axial accelerometer offset from the pad rows: " + std::to_string(accel_bias) +
        " m/s^2 +- " + std::to_string(pb.w[kAccelOffset]) + ", removed");
  }
}

// The axial acceleration rows in the window after the ignition guess (on the pad they carry no
// information on the parameters), skipping those at the sensor's clip limit.
std::vector<int> AccelSampleRows(const LoggedFlight& log, const Window& w, FitResult& res) {
  const std::vector<double>& t = log.time_s;
  std::vector<int> rows;
  const double limit = log.axial_accel_facts.clip_limit.value_or(1e300) * ChannelFacts::kClipMargin;
  int clipped = 0;
  for (std::size_t i = w.i0; i <= w.i1; ++i) {
    if (!Sampled(log.axial_accel_mps2, i)) continue;
    if (t[i] < w.t_ign_guess) continue;  // on the pad: no information on the parameters
    if (std::abs((*log.axial_accel_mps2)[i]) >= limit) {
      ++clipped;
      continue;
    }
    rows.push_back(static_cast<int>(i));
  }
  if (clipped > 0)
    res.notes.push_back(std::to_string(clipped) +
                        " axial acceleration rows at the sensor's clip limit skipped");
  return rows;
}

// The vertical speed rows in the window, when the log's vertical speed is a measurement.
std::vector<int> VerticalSpeedSampleRows(const LoggedFlight& log, const Window& w, FitResult& res) {
  std::vector<int> rows;
  if (log.vertical_speed_facts.measurement) {
    for (std::size_t i = w.i0; i <= w.i1; ++i)
      if (Sampled(log.vertical_speed_mps, i)) rows.push_back(static_cast<int>(i));
  } else {
    res.notes.push_back("vertical speed not used: in a " + LogFormatName(log.format) +
                        " log it is an estimator's output, not a measurement");
  }
  return rows;
}

// Each channel's noise level: the largest of its floor, its rounding error and its
// high-frequency content.
std::array<double, kChannelCount> NoiseLevels(
    const std::vector<double>& t,
    const std::array<const std::vector<double>*, kChannelCount>& values, const Rows& rows) {
  std::array<double, kChannelCount> noise{};
  for (int c = 0; c < kChannelCount; ++c) {
    const auto cu = static_cast<std::size_t>(c);
    if (rows[cu].empty()) continue;
    noise[cu] = std::max({kSigmaFloor[cu], ResolutionSigma(*values[cu], rows[cu]),
                          HighFrequencySigma(t, *values[cu], rows[cu])});
  }
  return noise;
}

// The logged altitude's zero: the pad reading the log (or its reader) subtracted is a mean of
// noisy samples, so the model's pad sits at an offset h_0 from it, known to the standard error
// of the pad samples before the window (fresh samples only): a nuisance parameter with that
// prior. Held at zero, its error (e.g. 0.25 m / sqrt(100) = 0.025 m against a flight's 800
// samples, which pin a constant to 0.009 m) would bias v_e beyond its sigma.
void SetPadAltitudePrior(const std::vector<double>& alt, const std::vector<std::size_t>& alt_rows,
                         const Window& w, double altitude_noise, Problem& pb) {
  std::vector<std::size_t> pad;
  double previous = std::numeric_limits<double>::quiet_NaN();
  for (const std::size_t i : alt_rows) {
    if (i >= w.i0) break;
    if (alt[i] != previous) pad.push_back(i);  // fresh barometer samples
    previous = alt[i];
  }
  const PadMean m = MeanOfPadRows(alt, pad, kSigmaFloor[kAltitude]);
  if (m.count >= kMinPadRows) {
    pb.x0[kAltitudeOffset] = pb.x[kAltitudeOffset] = m.mean;
    pb.w[kAltitudeOffset] = m.standard_error;
  } else {
    // Too few pad samples to measure: the zero is as good as one sample (or the log's reader
    // took it from a few): the altitude noise.
    pb.w[kAltitudeOffset] = altitude_noise;
  }
}

// The samples of every channel by the time of the state they show: a lagging sensor's sample at
// t shows the state at t - latency.
std::vector<Sample> ChannelSamples(const LoggedFlight& log, const FitOptions& options,
                                   const Rows& rows, const Window& w) {
  const std::vector<double>& t = log.time_s;
  const std::size_t i0 = w.i0;
  const double latency =
      options.accel_latency_s >= 0.0 ? options.accel_latency_s : log.axial_accel_facts.latency_s;
  std::vector<Sample> samples;
  for (int c = 0; c < kChannelCount; ++c) {
    const double lag = c == kAxialAccel ? latency : 0.0;
    for (const int i : rows[static_cast<std::size_t>(c)]) {
      const double ts = t[static_cast<std::size_t>(i)] - lag;
      if (ts >= t[i0] - kNodeMerge)
        samples.push_back({std::max(ts, t[i0]), c, static_cast<std::size_t>(i)});
    }
  }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const Sample& x, const Sample& y) { return x.t < y.t; });
  return samples;
}

// Integration nodes: the window's start and every sample's time, those within kNodeMerge one.
std::vector<double> IntegrationNodes(double t_start, const std::vector<Sample>& samples) {
  std::vector<double> nodes = {t_start};
  for (const Sample& sm : samples)
    if (sm.t > nodes.back() + kNodeMerge) nodes.push_back(sm.t);
  return nodes;
}

// The logged axis at each node, between the rows around it.
std::vector<Eigen::Vector3d> LoggedAxes(const LoggedFlight& log, const std::vector<double>& nodes,
                                        const Window& w) {
  const std::vector<double>& t = log.time_s;
  const std::size_t i1 = w.i1;
  std::vector<Eigen::Vector3d> axes;
  std::size_t r = w.i0;
  for (const double tn : nodes) {
    while (r + 1 <= i1 && t[r + 1] <= tn) ++r;
    const Eigen::Vector3d a0 = AxisFromQuaternion((*log.q_WB)[r]);
    if (r + 1 > i1 || t[r] >= tn) {
      axes.push_back(a0);
    } else {
      const double wr = (tn - t[r]) / (t[r + 1] - t[r]);
      axes.push_back(((1.0 - wr) * a0 + wr * AxisFromQuaternion((*log.q_WB)[r + 1])).normalized());
    }
  }
  return axes;
}

}  // namespace

void PreparedFit::BuildObservations(const std::array<double, kChannelCount>& sigma, double t_max) {
  FitData& d = pb.data;
  d.obs.clear();
  for (const Sample& sm : samples) {
    if (sm.t > t_max) break;
    const auto cu = static_cast<std::size_t>(sm.channel);
    const int node =
        static_cast<int>(std::lower_bound(d.t.begin(), d.t.end(), sm.t - kNodeMerge) - d.t.begin());
    d.obs.push_back(
        {node, sm.channel, values[cu][sm.row], 1.0 / sigma[cu], static_cast<int>(sm.row)});
  }
}

PreparedFit Prepare(const Vehicle& vehicle, const Airframe& airframe, const LoggedFlight& log,
                    const FitOptions& options) {
  PreparedFit prepared;
  FitResult& res = prepared.res;
  const std::vector<double>& t = log.time_s;
  const std::vector<double>& alt = log.altitude_agl_m;
  if (t.size() < kMinLogRows || alt.size() != t.size())
    throw std::runtime_error(log.source + ": too few rows to fit");

  Problem& pb = prepared.pb;
  FitData& d = pb.data;
  SetUpModel(vehicle, airframe, log, options, d, res);
  SetPriors(vehicle, options, pb);

  const std::vector<std::size_t> alt_rows = AltitudeRows(log);
  const std::size_t i_apogee = ApogeeRow(alt, alt_rows);
  res.logged_apogee_m = alt[i_apogee];
  const double t_ign_guess = GuessIgnition(log, alt_rows, i_apogee, pb);
  const Window w = ChooseWindow(log, alt_rows, i_apogee, t_ign_guess, pb, res);
  HoldControllerAxis(log, options, d, res);
  const bool have_attitude = options.use_attitude && log.q_WB.has_value();
  res.axis_source = have_attitude ? "logged attitude" : "flight path";

  // Observations per channel (log row indices) and their high-frequency noise levels.
  Rows rows;
  rows[kAltitude] = AltitudeSampleRows(alt, alt_rows, w);
  std::vector<double> accel;
  if (options.use_axial_accel && log.axial_accel_mps2) {
    accel = *log.axial_accel_mps2;
    RemoveAccelOffset(log, w, accel, pb, res);
    rows[kAxialAccel] = AccelSampleRows(log, w, res);
  }
  if (options.use_vertical_speed && log.vertical_speed_mps)
    rows[kVerticalSpeed] = VerticalSpeedSampleRows(log, w, res);
  const std::array<const std::vector<double>*, kChannelCount> values = {
      &alt, &accel, log.vertical_speed_mps ? &*log.vertical_speed_mps : nullptr};
  const std::array<double, kChannelCount> noise = NoiseLevels(t, values, rows);
  SetPadAltitudePrior(alt, alt_rows, w, noise[kAltitude], pb);

  prepared.samples = ChannelSamples(log, options, rows, w);
  d.t = IntegrationNodes(t[w.i0], prepared.samples);
  if (have_attitude) d.axis_W = LoggedAxes(log, d.t, w);
  for (std::size_t c = 0; c < kChannelCount; ++c)
    if (values[c] != nullptr) prepared.values[c] = *values[c];
  prepared.noise = noise;
  prepared.have_accel = !rows[kAxialAccel].empty();
  prepared.t_ign_guess = t_ign_guess;
  return prepared;
}

}  // namespace tvc::tuner::fit_detail
