// The CSV reports (report.hpp).
#include <cmath>
#include <string>

#include "tvc/core/math.hpp"
#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {

std::string TruthCsv(const std::vector<TruthRow>& rows) {
  CsvWriter csv({"time_s",
                 "x_m",
                 "y_m",
                 "z_m",
                 "vx_mps",
                 "vy_mps",
                 "vz_mps",
                 "q_w",
                 "q_x",
                 "q_y",
                 "q_z",
                 "wx_radps",
                 "wy_radps",
                 "wz_radps",
                 "mass_kg",
                 "thrust_n",
                 "alpha_deg",
                 "mach",
                 "tilt_deg",
                 "gimbal_cmd_x_rad",
                 "gimbal_cmd_y_rad",
                 "gimbal_x_rad",
                 "gimbal_y_rad",
                 "wind_x_mps",
                 "wind_y_mps",
                 "wind_z_mps",
                 "state"});
  for (const TruthRow& r : rows) {
    csv.AddRow({r.t_s,          r.p_W[0],           r.p_W[1],
                r.p_W[2],       r.v_W[0],           r.v_W[1],
                r.v_W[2],       r.q_WB[0],          r.q_WB[1],
                r.q_WB[2],      r.q_WB[3],          r.w_B[0],
                r.w_B[1],       r.w_B[2],           r.mass_kg,
                r.thrust_n,     r.alpha_deg,        r.mach,
                r.tilt_deg,     r.gimbal_cmd_x_rad, r.gimbal_cmd_y_rad,
                r.gimbal_x_rad, r.gimbal_y_rad,     r.wind_W[0],
                r.wind_W[1],    r.wind_W[2],        static_cast<double>(r.state)});
  }
  return csv.str();
}

namespace {

std::vector<std::string> FlightsCsvColumns() {
  std::vector<std::string> columns{"flight"};
  for (const SummarisedFigure& f : kSummarisedFigures) columns.emplace_back(f.key);
  for (const char* c : {"failed", "landing_x_m", "landing_y_m", "landing_distance_m",
                        "landing_speed_mps", "faults", "drogue", "main"})
    columns.emplace_back(c);
  return columns;
}

}  // namespace

FlightsCsvStream::FlightsCsvStream() : csv_(FlightsCsvColumns()) {}

void FlightsCsvStream::Add(const FlightSet& set, const std::vector<FlightMetrics>& flights) {
  const double nan = std::nan("");
  std::vector<double> row;
  for (size_t k = 0; k < flights.size(); ++k) {
    const FlightMetrics& m = flights[k];
    row.assign({static_cast<double>(set.indices[k])});
    for (const SummarisedFigure& f : kSummarisedFigures) row.push_back(m.*f.flight);
    row.insert(row.end(), {m.failed() ? 1.0 : 0.0, m.landed ? m.landing_x_m : nan,
                           m.landed ? m.landing_y_m : nan,
                           m.landed ? std::hypot(m.landing_x_m, m.landing_y_m) : nan,
                           m.landed ? m.landing_speed_mps : nan, static_cast<double>(m.faults),
                           static_cast<double>(m.drogue), static_cast<double>(m.main)});
    csv_.AddRow(row);
  }
}

std::string FlightsCsv(const FlightSet& set, const std::vector<FlightMetrics>& flights) {
  FlightsCsvStream csv;
  csv.Add(set, flights);
  return csv.Take();
}

}  // namespace tvc::tuner
