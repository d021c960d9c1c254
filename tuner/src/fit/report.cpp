// The fit's report; see report.hpp.
#include "report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace tvc::tuner::fit_detail {

namespace {

// A channel whose residual RMS exceeds this many times its noise level gets a note; so does a
// measured quantity (ignition time, pad offsets) fitted this many prior sigmas from its value
// (a normal posterior lands there once in 16 000).
constexpr double kMisfitRatio = 3.0;
constexpr double kMisfitPull = 4.0;

// Residual RMS per channel at pb.x, every sample against the model, and a note for a channel
// whose residual is well above its noise (model error: the sigmas carry it, raised to the
// residual RMS in the final solve, but a parameter may absorb it).
void SummariseResiduals(const Problem& pb, const std::vector<double>& t,
                        const std::array<double, kChannelCount>& noise,
                        const std::array<double, kChannelCount>& sigma, FitResult& res) {
  const FitData& d = pb.data;
  const std::vector<double> r = RawResiduals(pb);
  res.samples.reserve(r.size());
  for (std::size_t j = 0; j < r.size(); ++j) {
    const Observation& o = d.obs[j];
    res.samples.push_back({t[static_cast<std::size_t>(o.row)], kChannelNames[o.channel], o.value,
                           o.value + r[j], 1.0 / o.weight});
  }
  std::array<double, kChannelCount> sq{};
  std::array<int, kChannelCount> cnt{};
  for (std::size_t j = 0; j < r.size(); ++j) {
    const auto c = static_cast<std::size_t>(d.obs[j].channel);
    sq[c] += r[j] * r[j];
    ++cnt[c];
  }
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    if (cnt[c] == 0) continue;
    const double rms = std::sqrt(sq[c] / cnt[c]);
    res.channels.push_back({kChannelNames[c], cnt[c], noise[c], sigma[c], rms});
    if (rms > kMisfitRatio * noise[c]) {
      res.notes.push_back(std::string(kChannelNames[c]) + " residual " + FormatFigure(rms) + " " +
                          kChannelUnits[c] + " RMS is " + FormatFigure(rms / noise[c]) +
                          " times its noise: the model does not describe this flight fully" +
                          (c == kAltitude && !pb.free[kBaroPortCp]
                               ? " (a fast flight's barometer: try --fit-baro-port)"
                               : ""));
    }
  }
}

// The parameters in physical units with their priors and one-sigma values, identifiability and
// the correlation of the fitted ones.
void ReportParameters(const Problem& pb, const Vehicle& vehicle, double t_ign_prior,
                      const std::vector<int>& fitted, const Eigen::MatrixXd& cov, FitResult& res) {
  const std::array<double, kParamCount> prior_value = {
      vehicle.cd, vehicle.exhaust_velocity, 1.0, t_ign_prior,
      0.0,        pb.x0[kAltitudeOffset],   0.0, pb.x0[kStartSpeed]};
  for (std::size_t i = 0; i < kParamCount; ++i) {
    FitParameter fp;
    fp.name = kParamNames[i];
    const bool is_log = i == kCd || i == kVe || i == kScale;
    fp.prior = prior_value[i];
    fp.value = is_log ? std::exp(pb.x[i]) : pb.x[i];
    fp.prior_sigma = is_log ? prior_value[i] * pb.w[i] : pb.w[i];
    fp.fitted = pb.free[i];
    if (fp.fitted) {
      const double s_log = std::sqrt(std::max(0.0, cov(static_cast<int>(i), static_cast<int>(i))));
      fp.sigma = is_log ? fp.value * s_log : s_log;
      fp.nuisance = i == kAccelOffset || i == kAltitudeOffset || i == kStartSpeed;
      // A nuisance parameter is there to carry its prior's uncertainty into the others' sigmas;
      // the data need not improve on it.
      fp.identifiable = res.covariance_ok && (fp.nuisance || s_log < 0.5 * pb.w[i]);
    }
    // Measured quantities (the ignition from the early climb, the pad offsets) that end far
    // outside what was measured point at a model that misses something.
    const bool measured =
        i == kIgnition || i == kAccelOffset || i == kAltitudeOffset || i == kStartSpeed;
    if (fp.fitted && measured && fp.prior_sigma > 0.0) {
      const double pull = std::abs(fp.value - fp.prior) / fp.prior_sigma;
      if (pull > kMisfitPull) {
        res.notes.push_back(fp.name + " ended " + FormatFigure(pull) +
                            " prior sigmas from its measured value: the model does not describe "
                            "this flight fully");
      }
    }
    res.parameters.push_back(fp);
  }
  for (int a : fitted) res.correlation_names.emplace_back(kParamNames[static_cast<std::size_t>(a)]);
  for (int a : fitted) {
    std::vector<double> row;
    for (int b : fitted) {
      const double den = std::sqrt(cov(a, a) * cov(b, b));
      row.push_back(den > 0.0 ? cov(a, b) / den : (a == b ? 1.0 : 0.0));
    }
    res.correlation.push_back(row);
  }
}

}  // namespace

void Report(PreparedFit& prepared, const Solved& solved, const Vehicle& vehicle,
            const LoggedFlight& log, const FitOptions& options) {
  Problem& pb = prepared.pb;
  const FitData& d = pb.data;
  FitResult& res = prepared.res;
  const SolveOutcome& outcome = solved.outcome;
  SummariseResiduals(pb, log.time_s, prepared.noise, solved.sigma, res);

  // Covariance of the fitted parameters, priors included.
  std::vector<int> fitted;
  for (int i = 0; i < kParamCount; ++i)
    if (pb.free[static_cast<std::size_t>(i)]) fitted.push_back(i);
  const Eigen::MatrixXd cov = FittedCovariance(pb, fitted, res);

  ReportParameters(pb, vehicle, solved.t_ign_prior, fitted, cov, res);

  res.predicted_apogee_m = ModelApogee(d, ParamsOf(pb.x), pb.x[kStartSpeed]);
  res.prior_apogee_m = ModelApogee(d, ParamsOf(pb.x0), pb.x0[kStartSpeed]);
  res.prior_widths = fmt::format(
      "C_d +-{:g} %, v_e +-{:g} %, thrust scale +-{:g} % (one sigma, on the logarithm); "
      "ignition time +-{:g} s; accelerometer offset: the pad mean's standard error ({:g} mg "
      "without pad rows); pad altitude: the pad samples' standard error (the altitude noise "
      "without pad rows); static-port C_p (--fit-baro-port) 0 +-{:g}; start speed (a log "
      "starting in flight): the slope of its first samples, +-({:g} % + {:g} m/s)",
      100.0 * options.prior_cd_rel, 100.0 * options.prior_ve_rel, 100.0 * options.prior_scale_rel,
      options.prior_ignition_s, 1000.0 * kAccelOffsetPriorNoPad / kG0, options.prior_baro_port_cp,
      100.0 * kStartSpeedRel, kStartSpeedAbs);
  res.iterations = solved.iterations;
  res.converged = outcome.converged;
  res.termination = outcome.message;
  res.notes.insert(res.notes.end(), log.notes.begin(), log.notes.end());
}

}  // namespace tvc::tuner::fit_detail
