// The reports the commands write: a flight's figures, a Monte Carlo evaluation, the landing
// dispersion, fault statistics, gains and stability margins as JSON; the truth trajectory and a
// run's flights as CSV. Field names and units are the output contract (docs/FORMATS.md).
#pragma once

#include <string>
#include <vector>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/params.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/campaign/sensitivity.hpp"
#include "tvc/tuner/campaign/summary.hpp"
#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/json_writer.hpp"

namespace tvc::tuner {

// Adds a flight's figures (apogee_m, tilt_rms_deg, events, ...) to the object `j`.
void AddMetricsJson(Json& j, const FlightMetrics& m);
Json StatJson(const Stat& s);
Json EvaluationJson(const Evaluation& e);
// The 95 % intervals of every summarised figure (mean, median, p95), the landing distance and
// the objectives, with the method (campaign/intervals.hpp).
Json ConfidenceJson(const EvaluationSummary& s);
// The landing dispersion (mean, 1/2/3-sigma ellipses, distance from the pad); null if none landed.
Json LandingJson(const LandingDispersion& d);
// Direction of (x East, y North) from the pad, clockwise from North, 0-360 deg.
double BearingDeg(double x_east_m, double y_north_m);
// Per fault kind and group: flights, drogue and main outcomes, losses of control, pad pyros.
Json FaultStatisticsJson(const FaultStatistics& s);
Json GainsJson(const Gains& g);
// The flight's hardware as flown, in numbers: the airframe's [gimbal] figures with the flight's
// draws applied (servo time constant, rate, deadband, backlash, frame rate, linkage gains, zero
// offsets, pivot shift) and the IMU's and loop's timing (imu_latency_s: the mean age of a read).
Json HardwareJson(const Airframe& airframe, const Disturbances& draw);
// The limits, whether they are met and each condition's figures and margins.
Json MarginsJson(const MarginReport& report, const MarginLimits& limits);

// The sensitivity rankings (campaign/sensitivity.hpp): per figure its flights, mean, standard
// deviation and every input's index and sigma, largest first; and the same as CSV (figure, rank,
// input, unit, index, sigma), for scripts/plot_sensitivity.py.
Json SensitivityJson(const std::vector<FigureSensitivity>& figures);
std::string SensitivityCsv(const std::vector<FigureSensitivity>& figures);

// The truth trajectory as CSV (one row per control tick).
std::string TruthCsv(const std::vector<TruthRow>& rows);
// One row per flight of a Monte Carlo run.
std::string FlightsCsv(const FlightSet& set, const std::vector<FlightMetrics>& flights);
// The same table a set of flights at a time, for a run that writes it as its flights come in:
// Take() after each Add gives the text so far (the header row first), the pieces joined being
// FlightsCsv of all the sets.
class FlightsCsvStream {
 public:
  FlightsCsvStream();
  void Add(const FlightSet& set, const std::vector<FlightMetrics>& flights);
  std::string Take() { return csv_.Take(); }

 private:
  CsvWriter csv_;
};

}  // namespace tvc::tuner
