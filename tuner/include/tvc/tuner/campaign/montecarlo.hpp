// Monte Carlo evaluation: many SIL flights of one airframe and scenario, in parallel (OpenMP).
//
// Determinism: flight i of a run with seed S draws its disturbances only from (S, i)
// (SampleDisturbances). A FlightSet holds those draws, so every candidate gain set of a tuning
// run is flown on the same flights (common random numbers). Each flight writes only its own slot
// of the result, and every statistic is computed afterwards in flight order, so the numbers are
// the same bit for bit with 1 or N threads.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tvc/core/disturbances.hpp"
#include "tvc/core/faults.hpp"
#include "tvc/core/params.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/fw/config.hpp"

namespace tvc::tuner {

// Validation flights draw from flight indices starting here, disjoint from any training set.
inline constexpr uint64_t kValidationIndexBase = uint64_t{1} << 40;

// The flights of a run: their indices and disturbance draws.
struct FlightSet {
  uint64_t seed = 0;
  std::vector<uint64_t> indices;
  std::vector<Disturbances> draws;
};

// Flights first_index, first_index + 1, ... of the run with `seed`.
FlightSet MakeFlightSet(const Scenario& scenario, uint64_t seed, uint64_t first_index, int count);

// Flies every flight of `set` with `config`; result k belongs to set.indices[k]. `threads` <= 0
// uses OpenMP's default. A flight that throws or diverges comes back with finite = false.
std::vector<FlightMetrics> FlyAll(const Airframe& airframe, const fw::Config& config,
                                  const FlightSet& set, const SilOptions& options, int threads);

// Mean, median, 95th percentile and maximum of a sample (linear interpolation between order
// statistics for the percentiles; NaN-free input expected, non-finite values are skipped).
struct Stat {
  double mean = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
  int count = 0;
};
Stat Summarise(std::vector<double> values);
double Percentile(std::vector<double> values, double p);

// Where the flights that landed came down (launch frame: x East, y North, from the pad). The
// k-sigma ellipse is the contour at Mahalanobis distance k of the sample's mean and covariance:
// semi-axes k sqrt(lambda) of the covariance's eigenvalues, the major one at `azimuth_deg`
// (clockwise from North, 0-180). For a normal distribution in two dimensions the 1, 2 and
// 3-sigma ellipses hold 1 - exp(-k^2/2) = 39.3 %, 86.5 % and 98.9 % of the landings;
// `inside_fraction` is the share of this sample's landings that fall inside each.
struct LandingDispersion {
  int count = 0;  // flights that landed (the others are left out)
  double mean_x_m = 0.0, mean_y_m = 0.0;
  double sigma_x_m = 0.0, sigma_y_m = 0.0, correlation = 0.0;
  double major_sigma_m = 0.0, minor_sigma_m = 0.0;  // one-sigma semi-axes
  double azimuth_deg = 0.0;                         // of the major axis
  std::array<double, 3> inside_fraction{};          // within the 1, 2, 3-sigma ellipse
  Stat distance_m;                                  // from the pad
};
// The dispersion of the landed flights; count 0 (and NaN figures) when none landed.
LandingDispersion Landings(const std::vector<FlightMetrics>& flights);
// The same from the landing points of the flights that landed, in flight order.
LandingDispersion Landings(const std::vector<double>& xs, const std::vector<double>& ys);
// Whether a flight counts as landed in the dispersion (it landed, at a finite point).
bool LandedForDispersion(const FlightMetrics& m);

// The evaluation report's figures over a set of flights.
struct Evaluation {
  int flights = 0;
  int failures = 0;
  int loss_of_control = 0;
  int non_finite = 0;
  int pyro_faults = 0;
  int no_liftoff = 0;  // never left the rail
  Stat tilt_rms_deg, tilt_max_deg, gimbal_saturated_time_s, gimbal_rate_rms_dps, drift_at_apogee_m,
      apogee_m;
  LandingDispersion landing;
};
// Statistics over the flights that stayed finite; failures counted over all. The flights folded
// one by one into an EvaluationSummary (summary.hpp), which a streamed run uses directly.
Evaluation Evaluate(const std::vector<FlightMetrics>& flights);

// The per-flight figures an evaluation summarises, one entry each, in the order every output
// lists them: Evaluate, the report's "evaluation" object, the flights CSV's columns after
// "flight", and evaluate's table.
struct SummarisedFigure {
  const char* key;    // the report's key and the CSV's column
  const char* label;  // evaluate's table
  const char* unit;
  double FlightMetrics::*flight;
  Stat Evaluation::*stat;
};
inline constexpr std::array<SummarisedFigure, 6> kSummarisedFigures{{
    {"tilt_rms_deg", "tilt RMS (powered)", "deg", &FlightMetrics::tilt_rms_deg,
     &Evaluation::tilt_rms_deg},
    {"tilt_max_deg", "tilt max (powered)", "deg", &FlightMetrics::tilt_max_deg,
     &Evaluation::tilt_max_deg},
    {"gimbal_saturated_time_s", "gimbal saturated", "s", &FlightMetrics::gimbal_saturated_time_s,
     &Evaluation::gimbal_saturated_time_s},
    {"gimbal_rate_rms_dps", "gimbal rate RMS", "deg/s", &FlightMetrics::gimbal_rate_rms_dps,
     &Evaluation::gimbal_rate_rms_dps},
    {"drift_at_apogee_m", "drift at apogee", "m", &FlightMetrics::drift_at_apogee_m,
     &Evaluation::drift_at_apogee_m},
    {"apogee_m", "apogee", "m", &FlightMetrics::apogee_m, &Evaluation::apogee_m},
}};

// Outcomes of a group of fault-injected flights (FlightMetrics::drogue, main, faults).
struct FaultOutcomes {
  int flights = 0;
  std::array<int, 5> drogue{};  // indexed by Deployment
  std::array<int, 5> main{};
  int loss_of_control = 0;
  int pyro_on_pad = 0;
  int non_finite = 0;
  void Add(const FlightMetrics& m);
};
// Per kind (a flight with several faults counts under each), the flights whose faults take out
// the barometer and not the IMU, the IMU and not the barometer (faults.hpp FaultSensorOf; other
// kinds may come with them), every faulted flight, and the flights without a fault.
struct FaultStatistics {
  std::array<FaultOutcomes, kFaultKindCount> kinds{};
  FaultOutcomes baro_only, imu_only, faulted, clean;
  void Add(const FlightMetrics& m);
};
FaultStatistics SummariseFaults(const std::vector<FlightMetrics>& flights);

// `--faults KINDS` (a comma list of fault names, or "all"): the kinds, in order; throws
// std::runtime_error naming an unknown or unsupported kind.
std::vector<FaultKind> ParseFaultKinds(const std::string& text);
// Flight i of the set gets kinds[i % size] alone (i its index, so a run flown a part at a time
// assigns the same), with its onset and duration drawn from (seed, i) as the scenario's ranges
// say: each kind on an equal share of the flights.
void AssignFaults(const Scenario& scenario, const std::vector<FaultKind>& kinds, FlightSet& set);

}  // namespace tvc::tuner
