// The identification's report JSON; see identify.hpp.
#include <utility>
#include <vector>

#include "tvc/tuner/identify/identify.hpp"

namespace tvc::tuner {

Json IdentifyReportJson(const IdentifyResult& r, const std::string& log_path,
                        const std::string& airframe_path) {
  Json j = Json::object();
  j["command"] = "identify";
  j["log"] = log_path;
  j["airframe"] = airframe_path;
  Json params = Json::array();
  for (const IdentifiedParameter& p : r.parameters) {
    Json o = Json::object();
    o["name"] = p.name;
    o["unit"] = p.unit;
    o["fitted"] = p.fitted;
    o["value"] = p.value;
    o["sigma"] = p.fitted ? Json(p.sigma) : Json();
    o["prior"] = p.prior;
    o["prior_sigma"] = p.prior_sigma;
    o["identifiable"] = p.fitted ? Json(p.identifiable) : Json();
    o["nuisance"] = p.nuisance;
    params.push_back(std::move(o));
  }
  j["parameters"] = std::move(params);
  j["identifiability_rule"] =
      "not identifiable when the covariance is rank deficient or the posterior sigma exceeds "
      "half the prior width (the delay: half a control tick)";
  j["correlation"] = NamedMatrixJson(r.correlation_names, r.correlation);
  j["covariance_ok"] = r.covariance_ok;
  Json axes = Json::array();
  for (const IdentifyAxis& a : r.axes) {
    Json o = Json::object();
    o["name"] = a.name;
    o["samples"] = a.samples;
    o["noise_sigma_radps"] = a.noise_sigma;
    o["sigma_used_radps"] = a.sigma;
    o["residual_rms_radps"] = a.rms;
    o["residual_lag_one_correlation"] = a.lag_one_correlation;
    o["command_rms_deg"] = a.command_rms_deg;
    axes.push_back(std::move(o));
  }
  j["axes"] = std::move(axes);
  j["window_s"] = Json(std::vector<double>{r.t_start_s, r.t_end_s});
  j["control_rate_hz"] = r.control_rate_hz;
  j["segments"] = r.segments;
  j["clipped_rows"] = r.clipped_rows;
  j["command_rate_max_dps"] = r.command_rate_max_dps;
  j["iterations"] = r.iterations;
  j["converged"] = r.converged;
  j["solve_time_s"] = r.solve_time_s;
  Json notes = Json::array();
  for (const std::string& n : r.notes) notes.push_back(n);
  j["notes"] = std::move(notes);
  return j;
}

}  // namespace tvc::tuner
