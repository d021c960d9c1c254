#include "tvc/tuner/campaign/montecarlo.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "tvc/core/math.hpp"
#include "tvc/tuner/base/distributed.hpp"
#include "tvc/tuner/campaign/summary.hpp"

namespace tvc::tuner {

FlightSet MakeFlightSet(const Scenario& scenario, uint64_t seed, uint64_t first_index, int count) {
  FlightSet set;
  set.seed = seed;
  set.indices.reserve(static_cast<size_t>(count));
  set.draws.reserve(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k) {
    const uint64_t index = first_index + static_cast<uint64_t>(k);
    set.indices.push_back(index);
    set.draws.push_back(SampleDisturbances(scenario, seed, index));
  }
  return set;
}

std::vector<FlightMetrics> FlyAll(const Airframe& airframe, const fw::Config& config,
                                  const FlightSet& set, const SilOptions& options, int threads) {
  static_assert(std::is_trivially_copyable_v<FlightMetrics>,
                "FlightMetrics travels between processes as bytes (distributed.hpp)");
  const int n = static_cast<int>(set.draws.size());
  SilOptions quiet = options;
  quiet.record_truth = false;
  quiet.record_log = false;
  // Only the metrics are kept: a flight to apogee may end once its drogue decision is judged.
  quiet.end_once_judged = true;
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
  auto fly = [&](int k) {
    try {
      return FlySil(airframe, config, set.draws[static_cast<size_t>(k)], quiet).metrics;
    } catch (const std::exception&) {
      FlightMetrics failed;
      failed.finite = false;
      return failed;
    }
  };
  // Dynamic schedule: flights differ in length (a diverging one ends early), and the result of
  // each flight goes to its own slot, so the schedule cannot change the numbers.
  if (ProcessCount() == 1) {
    std::vector<FlightMetrics> out(static_cast<size_t>(n));
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads)
    for (int k = 0; k < n; ++k) out[static_cast<size_t>(k)] = fly(k);
    return out;
  }
  // With MPI the processes take chunks of the set on demand (a process on a slower core flies
  // fewer); the gather puts every flight back in its slot on every process. Process 0's main
  // thread answers the others' requests before each flight it flies.
  WorkDealer dealer(n, nthreads);
  std::vector<std::pair<int, FlightMetrics>> mine;
  for (std::pair<int, int> c = dealer.Next(); c.first < c.second; c = dealer.Next()) {
    std::vector<FlightMetrics> part(static_cast<size_t>(c.second - c.first));
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads)
    for (int k = c.first; k < c.second; ++k) {
      if (omp_get_thread_num() == 0) dealer.Serve();
      part[static_cast<size_t>(k - c.first)] = fly(k);
    }
    for (int k = c.first; k < c.second; ++k)
      mine.emplace_back(k, part[static_cast<size_t>(k - c.first)]);
  }
  dealer.Finish();
  return GatherByIndex(mine, n);
}

double Percentile(std::vector<double> v, double p) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return v[lo] + f * (v[hi] - v[lo]);
}

Stat Summarise(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  Stat s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) {
    s.mean = s.median = s.p95 = s.max = std::nan("");
    return s;
  }
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  s.max = *std::max_element(v.begin(), v.end());
  s.median = Percentile(v, 50.0);
  s.p95 = Percentile(std::move(v), 95.0);
  return s;
}

bool LandedForDispersion(const FlightMetrics& m) {
  return m.landed && std::isfinite(m.landing_x_m) && std::isfinite(m.landing_y_m);
}

LandingDispersion Landings(const std::vector<FlightMetrics>& flights) {
  std::vector<double> xs, ys;
  for (const FlightMetrics& m : flights) {
    if (!LandedForDispersion(m)) continue;
    xs.push_back(m.landing_x_m);
    ys.push_back(m.landing_y_m);
  }
  return Landings(xs, ys);
}

LandingDispersion Landings(const std::vector<double>& xs, const std::vector<double>& ys) {
  LandingDispersion d;
  std::vector<double> distance(xs.size());
  for (size_t k = 0; k < xs.size(); ++k) distance[k] = std::hypot(xs[k], ys[k]);
  const size_t n = xs.size();
  d.count = static_cast<int>(n);
  d.distance_m = Summarise(distance);
  const double nan = std::nan("");
  if (n == 0) {
    d.mean_x_m = d.mean_y_m = d.sigma_x_m = d.sigma_y_m = d.correlation = nan;
    d.major_sigma_m = d.minor_sigma_m = d.azimuth_deg = nan;
    d.inside_fraction = {nan, nan, nan};
    return d;
  }
  for (size_t k = 0; k < n; ++k) {
    d.mean_x_m += xs[k];
    d.mean_y_m += ys[k];
  }
  d.mean_x_m /= static_cast<double>(n);
  d.mean_y_m /= static_cast<double>(n);
  // Sample covariance (n - 1); a single landing has none.
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double dx = xs[k] - d.mean_x_m, dy = ys[k] - d.mean_y_m;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  const double dof = n > 1 ? static_cast<double>(n - 1) : 1.0;
  sxx /= dof;
  syy /= dof;
  sxy /= dof;
  d.sigma_x_m = std::sqrt(sxx);
  d.sigma_y_m = std::sqrt(syy);
  d.correlation = sxx > 0.0 && syy > 0.0 ? sxy / std::sqrt(sxx * syy) : 0.0;
  // Eigenvalues of [[sxx, sxy], [sxy, syy]] and the major axis's direction.
  const double mid = 0.5 * (sxx + syy);
  const double half = std::hypot(0.5 * (sxx - syy), sxy);
  const double l1 = mid + half, l2 = std::max(mid - half, 0.0);
  d.major_sigma_m = std::sqrt(l1);
  d.minor_sigma_m = std::sqrt(l2);
  // Angle of the major axis from East (counter-clockwise), then as an azimuth from North.
  const double from_east = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  double azimuth = 90.0 - from_east * 180.0 / kPi;
  azimuth = std::fmod(azimuth, 180.0);
  if (azimuth < 0.0) azimuth += 180.0;
  d.azimuth_deg = azimuth;
  // Share inside each ellipse: Mahalanobis distance through the inverse covariance.
  const double det = sxx * syy - sxy * sxy;
  std::array<int, 3> inside{};
  for (size_t k = 0; k < n; ++k) {
    const double dx = xs[k] - d.mean_x_m, dy = ys[k] - d.mean_y_m;
    const double m2 = det > 0.0 ? (syy * dx * dx - 2.0 * sxy * dx * dy + sxx * dy * dy) / det : 0.0;
    for (int s = 0; s < 3; ++s) {
      const double k_sigma = static_cast<double>(s + 1);
      if (m2 <= k_sigma * k_sigma) ++inside[static_cast<size_t>(s)];
    }
  }
  for (size_t s = 0; s < 3; ++s)
    d.inside_fraction[s] = static_cast<double>(inside[s]) / static_cast<double>(n);
  return d;
}

Evaluation Evaluate(const std::vector<FlightMetrics>& flights) {
  EvaluationSummary summary;
  for (const FlightMetrics& m : flights) summary.Add(m);
  return summary.Result();
}

void FaultOutcomes::Add(const FlightMetrics& m) {
  ++flights;
  ++drogue[static_cast<size_t>(m.drogue)];
  ++main[static_cast<size_t>(m.main)];
  if (m.loss_of_control) ++loss_of_control;
  if (m.pyro_on_pad) ++pyro_on_pad;
  if (!m.finite) ++non_finite;
}

void FaultStatistics::Add(const FlightMetrics& m) {
  if (m.faults == 0) {
    clean.Add(m);
    return;
  }
  faulted.Add(m);
  bool baro = false, imu = false;
  for (int k = 0; k < kFaultKindCount; ++k) {
    if (!(m.faults & (1u << k))) continue;
    kinds[static_cast<size_t>(k)].Add(m);
    const FaultSensor sensor = FaultSensorOf(static_cast<FaultKind>(k));
    baro = baro || sensor == FaultSensor::kBaro || sensor == FaultSensor::kBoth;
    imu = imu || sensor == FaultSensor::kImu || sensor == FaultSensor::kBoth;
  }
  if (baro && !imu) baro_only.Add(m);
  if (imu && !baro) imu_only.Add(m);
}

FaultStatistics SummariseFaults(const std::vector<FlightMetrics>& flights) {
  FaultStatistics s;
  for (const FlightMetrics& m : flights) s.Add(m);
  return s;
}

std::vector<FaultKind> ParseFaultKinds(const std::string& text) {
  std::vector<FaultKind> kinds;
  if (text == "all") {
    for (int k = 0; k < kFaultKindCount; ++k)
      if (FaultSupported(static_cast<FaultKind>(k))) kinds.push_back(static_cast<FaultKind>(k));
    return kinds;
  }
  std::stringstream ss(text);
  std::string name;
  while (std::getline(ss, name, ',')) {
    FaultKind kind{};
    if (!FaultFromName(name, &kind) || !FaultSupported(kind)) {
      std::string known;
      for (int k = 0; k < kFaultKindCount; ++k) {
        if (!FaultSupported(static_cast<FaultKind>(k))) continue;
        known += known.empty() ? "" : ", ";
        known += FaultName(static_cast<FaultKind>(k));
      }
      throw std::runtime_error("--faults: unknown fault kind '" + name + "' (all, or a comma " +
                               "list of: " + known + ")");
    }
    kinds.push_back(kind);
  }
  if (kinds.empty()) throw std::runtime_error("--faults: no fault kind given");
  return kinds;
}

void AssignFaults(const Scenario& scenario, const std::vector<FaultKind>& kinds, FlightSet& set) {
  for (size_t k = 0; k < set.draws.size(); ++k) {
    FaultDraw draw;
    ForceFault(scenario.faults, set.seed, set.indices[k], kinds[set.indices[k] % kinds.size()],
               draw);
    set.draws[k].faults = draw;
  }
}

}  // namespace tvc::tuner
