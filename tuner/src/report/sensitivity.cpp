// The sensitivity reports (report.hpp).
#include <string>

#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

Json SensitivityJson(const std::vector<FigureSensitivity>& figures) {
  Json out = Json::object();
  for (const FigureSensitivity& f : figures) {
    Json j = Json::object();
    j["label"] = f.label;
    j["unit"] = f.unit;
    j["flights"] = f.flights;
    j["mean"] = f.mean;
    j["sd"] = f.sd;
    double sum = 0.0;
    Json inputs = Json::array();
    for (const InputIndex& s : f.ranked) {
      const DrawnInput& in = DrawnInputs()[s.input];
      Json i = Json::object();
      i["input"] = in.name;
      i["unit"] = in.unit;
      i["index"] = s.index;
      i["sigma"] = s.sigma;
      inputs.push_back(std::move(i));
      sum += s.index;
    }
    j["sum_of_indices"] = sum;
    j["inputs"] = std::move(inputs);
    out[f.key] = std::move(j);
  }
  return out;
}

std::string SensitivityCsv(const std::vector<FigureSensitivity>& figures) {
  CsvWriter csv({"figure", "rank", "input", "unit", "index", "sigma"});
  for (const FigureSensitivity& f : figures) {
    for (size_t r = 0; r < f.ranked.size(); ++r) {
      const InputIndex& s = f.ranked[r];
      const DrawnInput& in = DrawnInputs()[s.input];
      csv.Cell(f.key).Cell(static_cast<double>(r + 1)).Cell(in.name).Cell(in.unit);
      csv.Cell(s.index).Cell(s.sigma).EndRow();
    }
  }
  return csv.str();
}

}  // namespace tvc::tuner
