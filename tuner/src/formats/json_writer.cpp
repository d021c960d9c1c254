#include "tvc/tuner/formats/json_writer.hpp"

#include <utility>

namespace tvc::tuner {

std::string DumpJson(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + '\n';
}

std::string JsonQuote(std::string_view text) {
  return Json(std::string(text)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json NamedMatrixJson(const std::vector<std::string>& names,
                     const std::vector<std::vector<double>>& rows) {
  Json out = Json::object();
  out["names"] = Json(names);
  Json matrix = Json::array();
  for (const std::vector<double>& row : rows) matrix.push_back(Json(row));
  out["matrix"] = std::move(matrix);
  return out;
}

}  // namespace tvc::tuner
