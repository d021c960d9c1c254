#include "tvc/tuner/fit/fit_report.hpp"

#include <utility>
#include <vector>

#include "tvc/tuner/formats/csv_writer.hpp"

namespace tvc::tuner {

Json FitReportJson(const FitResult& r, const std::string& log_path,
                   const std::string& airframe_path) {
  Json j = Json::object();
  j["command"] = "fit";
  j["log"] = log_path;
  j["airframe"] = airframe_path;
  Json params = Json::array();
  for (const FitParameter& p : r.parameters) {
    Json o = Json::object();
    o["name"] = p.name;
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
  j["prior_widths"] = r.prior_widths;
  j["identifiability_rule"] =
      "not identifiable when the covariance is rank deficient or the posterior sigma exceeds "
      "half the prior width";
  j["correlation"] = NamedMatrixJson(r.correlation_names, r.correlation);
  j["covariance_ok"] = r.covariance_ok;
  Json ch = Json::array();
  for (const FitChannel& c : r.channels) {
    Json o = Json::object();
    o["name"] = c.name;
    o["samples"] = c.samples;
    o["noise_sigma"] = c.noise_sigma;
    o["sigma_used"] = c.sigma;
    o["residual_rms"] = c.rms;
    ch.push_back(std::move(o));
  }
  j["channels"] = std::move(ch);
  j["axis"] = r.axis_source;
  j["window_s"] = Json(std::vector<double>{r.t_start_s, r.t_end_s});
  j["iterations"] = r.iterations;
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["solve_time_s"] = r.solve_time_s;
  Json ap = Json::object();
  ap["logged_m"] = r.logged_apogee_m;
  ap["predicted_m"] = r.predicted_apogee_m;
  ap["prior_model_m"] = r.prior_apogee_m;
  j["apogee"] = std::move(ap);
  Json notes = Json::array();
  for (const std::string& n : r.notes) notes.push_back(n);
  j["notes"] = std::move(notes);
  return j;
}

std::string FitResidualsCsv(const FitResult& r) {
  CsvWriter csv({"time_s", "channel", "logged", "model", "residual", "sigma"});
  for (const FitSample& s : r.samples) {
    csv.Cell(s.t_s).Cell(s.channel).Cell(s.logged).Cell(s.model).Cell(s.model - s.logged);
    csv.Cell(s.sigma).EndRow();
  }
  return csv.str();
}

}  // namespace tvc::tuner
