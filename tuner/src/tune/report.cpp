#include "tvc/tuner/tune/report.hpp"

#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

Json TuneReportJson(const TuneOptions& o, const TuneResult& r, const TuneVerdict& verdict,
                    const TuneInputs& inputs, const std::optional<std::string>& header_written) {
  Json report = Json::object();
  report["command"] = "tune";
  report["airframe"] = inputs.airframe_path;
  report["scenario"] = inputs.scenario_path;
  report["objective"] = verdict.provenance.objective;
  report["algorithm"] = o.algorithm;
  report["seed"] = o.seed;
  report["training_flights"] = o.flights;
  report["validation_flights"] = o.validation_flights;
  report["evaluations"] = r.evaluations;
  report["flights_flown"] = r.flights_flown;
  report["seconds"] = r.seconds;
  report["interrupted"] = verdict.interrupted;
  report["stop_reason"] = r.stop_reason;
  report["start_gains_header"] = inputs.start_header;
  report["start_from"] = inputs.start_from;
  report["start_meets_margins"] = r.start_feasible;
  if (!r.diagnosis.empty()) report["diagnosis"] = r.diagnosis;
  report["start"] = GainsJson(r.start);
  report["best"] = GainsJson(r.best);
  Json training = Json::object();
  training["start"] = r.start_training;
  training["best"] = r.best_training;
  report["training_score"] = std::move(training);
  if (r.validated) {
    Json validation = Json::object();
    validation["start"] = r.start_validation;
    validation["best"] = r.best_validation;
    validation["improvement_percent"] = 100.0 * (1.0 - r.best_validation / r.start_validation);
    validation["generalisation_gap"] = r.best_validation - r.best_training;
    validation["start_evaluation"] = EvaluationJson(r.start_validation_eval);
    validation["best_evaluation"] = EvaluationJson(r.best_validation_eval);
    report["validation"] = std::move(validation);
  }
  Json margins = Json::object();
  margins["start"] = MarginsJson(r.start_margins, o.margin_limits);
  margins["best"] = MarginsJson(r.best_margins, o.margin_limits);
  report["margins"] = std::move(margins);
  report["infeasible_skipped"] = r.infeasible_skipped;
  report["validation_passed"] = verdict.accepted();
  if (!verdict.accepted()) report["refusal"] = verdict.refusal;
  report["header_written"] = header_written ? Json(*header_written) : Json();
  return report;
}

std::string TuningTraceCsv(const std::vector<TraceEntry>& trace, const TuningBounds& bounds) {
  const std::vector<const TunedFigure*> searched = SearchedFigures(bounds);
  std::vector<std::string> columns = {"evaluation"};
  for (const TunedFigure* f : searched) columns.push_back(f->figure.member);
  for (const char* c : {"score", "best", "margin_shortfall"}) columns.push_back(c);
  CsvWriter csv(columns);
  for (const TraceEntry& t : trace) {
    std::vector<double> row = {static_cast<double>(t.evaluation)};
    for (const TunedFigure* f : searched) row.push_back(t.gains.*f->gain);
    for (const double v : {t.score, t.best, t.shortfall}) row.push_back(v);
    csv.AddRow(row);
  }
  return csv.str();
}

}  // namespace tvc::tuner
