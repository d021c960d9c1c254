#include "tvc/tuner/tune/optimize.hpp"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/tune/infeasible.hpp"

namespace tvc::tuner {

namespace {

// Every stage keeps the margin constraints through NLopt's own support: the original DIRECT-L
// (Jones) and COBYLA take inequality constraints directly; any other algorithm runs inside AUGLAG
// (an augmented Lagrangian around it, NLopt's wrapper for algorithms without constraints).
struct AlgorithmSpec {
  const char* name;
  nlopt_algorithm global;  // NLOPT_NUM_ALGORITHMS: no global stage
  nlopt_algorithm local;   // NLOPT_NUM_ALGORITHMS: no local stage
  const char* help;
};

constexpr AlgorithmSpec kAlgorithms[] = {
    {"cobyla", NLOPT_NUM_ALGORITHMS, NLOPT_LN_COBYLA,
     "COBYLA (constraints native) from the starting gains, or from the nearest gains that meet "
     "the margins when the start does not (default)"},
    {"direct+cobyla", NLOPT_GN_ORIG_DIRECT_L, NLOPT_LN_COBYLA,
     "DIRECT-L (Jones's, with constraints) over the bounds (60 % of the budget), then COBYLA "
     "from its best"},
    {"direct+bobyqa", NLOPT_GN_ORIG_DIRECT_L, NLOPT_LN_BOBYQA,
     "DIRECT-L, then BOBYQA inside AUGLAG from its best"},
    {"crs+subplex", NLOPT_GN_CRS2_LM, NLOPT_LN_SBPLX,
     "controlled random search (CRS2-LM), then Subplex, each inside AUGLAG"},
    {"direct", NLOPT_GN_ORIG_DIRECT_L, NLOPT_NUM_ALGORITHMS, "DIRECT-L only"},
    {"crs", NLOPT_GN_CRS2_LM, NLOPT_NUM_ALGORITHMS, "CRS2-LM inside AUGLAG only"},
    {"bobyqa", NLOPT_NUM_ALGORITHMS, NLOPT_LN_BOBYQA,
     "BOBYQA inside AUGLAG from the starting gains only"},
    {"subplex", NLOPT_NUM_ALGORITHMS, NLOPT_LN_SBPLX,
     "Subplex inside AUGLAG from the starting gains only"},
    {"neldermead", NLOPT_NUM_ALGORITHMS, NLOPT_LN_NELDERMEAD,
     "Nelder-Mead inside AUGLAG from the starting gains only"},
};

bool TakesConstraints(nlopt_algorithm a) {
  return a == NLOPT_GN_ORIG_DIRECT_L || a == NLOPT_GN_ORIG_DIRECT || a == NLOPT_LN_COBYLA;
}

const AlgorithmSpec& FindAlgorithm(const std::string& name) {
  for (const AlgorithmSpec& a : kAlgorithms)
    if (name == a.name) return a;
  std::string known;
  for (const AlgorithmSpec& a : kAlgorithms)
    known += std::string(known.empty() ? "" : ", ") + a.name;
  throw std::runtime_error("unknown algorithm '" + name + "' (known: " + known + ")");
}

// x: ln of each searched figure (SearchedFigures), in the table's order.
using Point = std::vector<double>;
using Searched = std::vector<const TunedFigure*>;

Point ToX(const Searched& searched, const Gains& g) {
  Point x;
  for (const TunedFigure* f : searched) x.push_back(std::log(g.*f->gain));
  return x;
}
// The figures the search leaves alone keep their values in `start`.
Gains FromX(const Searched& searched, const Gains& start, const double* x) {
  Gains g = start;
  for (std::size_t i = 0; i < searched.size(); ++i) g.*searched[i]->gain = std::exp(x[i]);
  return g;
}

// Stop value of the DIRECT stage, and what the objective returns to reach it.
constexpr double kDirectStopVal = -1e300;
constexpr double kDirectStop = -2e300;

// State shared with NLopt's callbacks (captureless functions with a void*, as NLopt 2.7 needs).
struct SearchState {
  const Airframe* airframe;
  const fw::Config* base;  // the airframe's configuration; a candidate replaces its gains
  const Searched* searched;
  const Gains* start;
  std::string source;  // "airframe <path>", for messages
  const FlightSet* set;
  const TuneOptions* options;
  const std::atomic<bool>* stop;
  const std::function<void(const Progress&)>* progress;
  std::chrono::steady_clock::time_point t0;
  TuneResult* result;
  const std::vector<FlightCondition>* conditions;
  LoopTiming timing;
  int budget_left = 0;           // flown evaluations this stage may still spend
  long calls_left = 0;           // callback calls, flown or not (a stop for a search stuck outside)
  bool skip_infeasible = false;  // this stage treats infeasible points as undefined (DIRECT)
  nlopt_opt current = nullptr;
  double best = std::numeric_limits<double>::infinity();
  // The constraints of the last point asked about (NLopt asks for the objective and the
  // constraints of the same point one after the other).
  Point cached_x{};
  bool have_cache = false;
  std::vector<double> cached_shortfalls = {};
};

// The typed configuration a candidate is flown and its margins computed with.
fw::Config CandidateConfig(const SearchState& s, const Gains& g) {
  return WithGains(*s.base, g, s.source);
}

const std::vector<double>& Shortfalls(SearchState& s, const double* x) {
  const Point key(x, x + s.searched->size());
  if (!s.have_cache || key != s.cached_x) {
    const fw::Config config = CandidateConfig(s, FromX(*s.searched, *s.start, x));
    std::vector<Margins> m;
    for (const FlightCondition& c : *s.conditions) m.push_back(ComputeMargins(config, c, s.timing));
    s.cached_shortfalls = MarginShortfalls(m, s.options->margin_limits, s.timing.control_rate_hz);
    s.cached_x = key;
    s.have_cache = true;
  }
  return s.cached_shortfalls;
}

double MaxShortfall(const std::vector<double>& v) {
  double worst = -std::numeric_limits<double>::infinity();
  for (double x : v) worst = std::max(worst, x);
  return worst;
}

void NloptConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                      void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithms only
  SearchState& s = *static_cast<SearchState*>(data);
  const std::vector<double>& v = Shortfalls(s, x);
  for (unsigned i = 0; i < m; ++i) result[i] = v[i];
}

double NloptObjective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithms only
  SearchState& s = *static_cast<SearchState*>(data);
  if ((s.stop && s.stop->load()) || s.budget_left <= 0 || s.calls_left <= 0) {
    if (s.stop && s.stop->load()) s.result->interrupted = true;
    // NLopt 2.7's original DIRECT can crash when forced to stop (inside direct_direct_, seen
    // when stopped during its first sampling): it is stopped through its stop value instead,
    // which it checks at the end of each iteration (the values are not kept: the best so far
    // is tracked here).
    if (s.skip_infeasible) return kDirectStop;
    if (s.current) nlopt_force_stop(s.current);
    return std::isfinite(s.best) ? s.best : s.options->objective.failure_penalty_deg;
  }
  --s.calls_left;
  const Gains g = FromX(*s.searched, *s.start, x);
  const double shortfall = MaxShortfall(Shortfalls(s, x));
  const bool feasible = shortfall <= 0.0;
  TuneResult& r = *s.result;
  if (!feasible && s.skip_infeasible) {
    // DIRECT takes an undefined value (NaN) as a hidden constraint, as it takes a point whose
    // constraints fail: no flights needed to learn that.
    ++r.infeasible_skipped;
    return std::nan("");
  }
  --s.budget_left;
  double score = std::numeric_limits<double>::infinity();
  try {
    score = ScoreConfig(*s.airframe, CandidateConfig(s, g), *s.set, *s.options);
  } catch (const std::exception&) {
    score = s.options->objective.failure_penalty_deg;
  }
  if (!std::isfinite(score)) score = s.options->objective.failure_penalty_deg;
  ++r.evaluations;
  r.flights_flown += static_cast<long long>(s.set->draws.size());
  if (feasible && score < s.best) {
    s.best = score;
    r.best = g;
    r.best_training = score;
    r.best_feasible = true;
  }
  r.trace.push_back({r.evaluations, g, score, s.best, shortfall});
  if (*s.progress) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - s.t0).count();
    (*s.progress)({r.evaluations, s.options->max_evals, s.best,
                   elapsed > 0 ? static_cast<double>(r.flights_flown) / elapsed : 0.0, elapsed});
  }
  return score;
}

// One NLopt stage from x (updated to the stage's best feasible point).
void RunStage(nlopt_algorithm algorithm, SearchState& s, Point& x, const Point& lo,
              const Point& hi) {
  const bool native = TakesConstraints(algorithm);
  const unsigned n = static_cast<unsigned>(x.size());
  nlopt_opt opt = nlopt_create(native ? algorithm : NLOPT_AUGLAG, n);
  nlopt_opt inner = nullptr;
  Point step(n);
  for (unsigned i = 0; i < n; ++i) step[i] = (hi[i] - lo[i]) / 8.0;
  if (!native) {
    inner = nlopt_create(algorithm, n);
    nlopt_set_xtol_rel(inner, 1e-4);
    nlopt_set_initial_step(inner, step.data());
    nlopt_set_local_optimizer(opt, inner);
  }
  s.current = opt;
  s.skip_infeasible = algorithm == NLOPT_GN_ORIG_DIRECT_L || algorithm == NLOPT_GN_ORIG_DIRECT;
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, NloptObjective, &s);
  const unsigned m = static_cast<unsigned>(s.conditions->size() * 4);
  const std::vector<double> tol(m, 0.0);
  nlopt_add_inequality_mconstraint(opt, m, NloptConstraints, &s, tol.data());
  // The flown budget is counted in the callback; NLopt's own count includes the skipped points,
  // which cost a margin computation each (about 3 ms): a stage may ask about ten points per
  // flown evaluation it may still spend (DIRECT in a box that is mostly infeasible stops there).
  s.calls_left = 100L + 10L * s.budget_left;
  nlopt_set_maxeval(opt, static_cast<int>(std::min<long>(s.calls_left + 1, 1L << 30)));
  if (s.skip_infeasible) nlopt_set_stopval(opt, kDirectStopVal);
  nlopt_set_xtol_rel(opt, 1e-4);
  nlopt_set_initial_step(opt, step.data());
  double f = 0.0;
  const nlopt_result rc = nlopt_optimize(opt, x.data(), &f);
  // roundoff_limited and forced stops are soft ends: the best point so far stands.
  if (rc < 0 && rc != NLOPT_ROUNDOFF_LIMITED && rc != NLOPT_FORCED_STOP)
    s.result->stop_reason = std::string("NLopt: ") + nlopt_result_to_string(rc);
  nlopt_destroy(opt);
  if (inner) nlopt_destroy(inner);
  s.current = nullptr;
  if (s.result->best_feasible) x = ToX(*s.searched, s.result->best);
}

// The largest margin shortfall at x, for the restoration below.
double NloptWorstShortfall(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;
  return MaxShortfall(Shortfalls(*static_cast<SearchState*>(data), x));
}

// Restoration: from x (infeasible), the nearest gains that meet the margin limits with a little
// to spare, found by Nelder-Mead on the worst shortfall alone (margins only, no flights: a few
// hundred cheap evaluations). Leaves x where it ended.
void RestoreFeasibility(SearchState& s, Point& x, const Point& lo, const Point& hi) {
  const unsigned n = static_cast<unsigned>(x.size());
  nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, n);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, NloptWorstShortfall, &s);
  nlopt_set_stopval(opt, -0.05);  // 5 % inside every limit
  nlopt_set_maxeval(opt, 600);
  nlopt_set_xtol_rel(opt, 1e-6);
  Point step(n);
  for (unsigned i = 0; i < n; ++i) step[i] = (hi[i] - lo[i]) / 16.0;
  nlopt_set_initial_step(opt, step.data());
  double f = 0.0;
  nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
}

}  // namespace

std::string AlgorithmHelp() {
  std::string out;
  for (const AlgorithmSpec& a : kAlgorithms)
    out += "  " + std::string(a.name) + std::string(15 - std::string(a.name).size(), ' ') + a.help +
           "\n";
  return out;
}

void CheckAlgorithm(const std::string& name) { FindAlgorithm(name); }

void CheckBoundsWithinFigures(const TuningBounds& b) {
  for (const TunedFigure* f : SearchedFigures(b)) {
    // The figure's absolute ends; the cutoff's Nyquist end is the file reader's.
    const fw::FigureBound& lo = f->figure.lo;
    const fw::FigureBound& hi = f->figure.hi;
    const SearchBounds& v = *f->bounds(b);
    if ((lo.times == nullptr && (lo.open ? v.lo() <= lo.value : v.lo() < lo.value)) ||
        (hi.times == nullptr && (hi.open ? v.hi() >= hi.value : v.hi() > hi.value)))
      throw std::runtime_error(std::string(f->tuning_key) + ": bounds [" + std::to_string(v.lo()) +
                               ", " + std::to_string(v.hi()) +
                               "] reach outside the figure's range (" + f->figure.what + ")");
  }
}

double ScoreConfig(const Airframe& airframe, const fw::Config& config, const FlightSet& set,
                   const TuneOptions& options, std::vector<FlightMetrics>* flights) {
  std::vector<FlightMetrics> m = FlyAll(airframe, config, set, options.sil, options.threads);
  const double score = Score(options.objective, m);
  if (flights) *flights = std::move(m);
  return score;
}

TuneResult Tune(const Airframe& airframe, const Scenario& scenario, const Gains& start,
                const TuneOptions& options, const std::atomic<bool>* stop,
                const std::function<void(const Progress&)>& progress) {
  CheckBoundsWithinFigures(options.bounds);
  const AlgorithmSpec& algorithm = FindAlgorithm(options.algorithm);
  if (options.flights <= 0) throw std::runtime_error("--flights must be at least 1");
  if (options.validation_flights <= 0)
    throw std::runtime_error("--validation-flights must be at least 1");
  if (options.max_evals <= 0) throw std::runtime_error("--max-evals must be at least 1");

  const auto t0 = std::chrono::steady_clock::now();
  TuneResult r;
  r.start = start;
  r.best = start;
  const FlightSet training = MakeFlightSet(scenario, options.seed, 0, options.flights);

  const Searched searched = SearchedFigures(options.bounds);
  Point lo, hi;
  for (const TunedFigure* f : searched) {
    lo.push_back(std::log(f->bounds(options.bounds)->lo()));
    hi.push_back(std::log(f->bounds(options.bounds)->hi()));
  }
  // The starting point, clamped into the bounds, is also the first candidate.
  Point x = ToX(searched, start);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);

  // The flight conditions do not depend on the gains: found once, from the nominal flight.
  const fw::Config base = ConfigForAirframe(airframe, start);
  LoopTiming timing = TimingFor(airframe, scenario, base, options.sil.step_s);
  const std::vector<FlightCondition> along = NominalConditions(airframe, base);
  timing.lowest_demanded_hz = LowestDemandedHz(along);
  const std::vector<FlightCondition> conditions = KeyConditions(along);

  SearchState s{&airframe, &base,       &searched, &start,    "airframe " + airframe.source,
                &training, &options,    stop,      &progress, t0,
                &r,        &conditions, timing};
  const unsigned dims = static_cast<unsigned>(x.size());
  s.budget_left = options.max_evals;
  s.calls_left = 2;  // the start and the restored start
  r.start_training = NloptObjective(dims, x.data(), nullptr, &s);
  r.start_feasible = r.best_feasible;
  if (!r.best_feasible) r.best_training = r.start_training;
  // Starting gains that miss the margins: the nearest ones that meet them are the second
  // candidate, and the local stage's start unless the global stage finds better.
  Gains closest = start;  // the gains nearest to meeting the limits, for a diagnosis
  if (!r.best_feasible && !r.interrupted) {
    Point xr = x;
    RestoreFeasibility(s, xr, lo, hi);
    closest = FromX(searched, start, xr.data());
    if (MaxShortfall(Shortfalls(s, xr.data())) <= 0.0) {
      NloptObjective(dims, xr.data(), nullptr, &s);
      x = xr;
    }
  }

  const bool two_stage =
      algorithm.global != NLOPT_NUM_ALGORITHMS && algorithm.local != NLOPT_NUM_ALGORITHMS;
  if (algorithm.global != NLOPT_NUM_ALGORITHMS && !r.interrupted) {
    const int global_budget = two_stage ? (options.max_evals * 3) / 5 : s.budget_left;
    const int rest = s.budget_left - global_budget;
    s.budget_left = global_budget;
    RunStage(algorithm.global, s, x, lo, hi);
    s.budget_left += rest;
  }
  if (algorithm.local != NLOPT_NUM_ALGORITHMS && !r.interrupted && s.budget_left > 0)
    RunStage(algorithm.local, s, x, lo, hi);
  if (r.stop_reason.empty())
    r.stop_reason = r.interrupted ? "interrupted" : "evaluation budget or tolerance reached";
  r.start_margins =
      MarginsAtKeyConditions(airframe, scenario, CandidateConfig(s, start), options.sil.step_s);
  r.best_margins =
      MarginsAtKeyConditions(airframe, scenario, CandidateConfig(s, r.best), options.sil.step_s);
  if (!r.best_feasible)
    r.diagnosis = DiagnoseInfeasible(
        MarginsAtKeyConditions(airframe, scenario, CandidateConfig(s, closest), options.sil.step_s),
        options.margin_limits, airframe);

  if (!r.interrupted) {
    const FlightSet validation =
        MakeFlightSet(scenario, options.seed, kValidationIndexBase, options.validation_flights);
    // Flown in slices so that a stop request ends the validation too (the scores are over all
    // the flights, the same as one FlyAll).
    const auto validate = [&](const Gains& g, std::vector<FlightMetrics>& m) {
      constexpr std::size_t kSlice = 64;
      const fw::Config config = CandidateConfig(s, g);
      m.clear();
      for (std::size_t i = 0; i < validation.draws.size() && !r.interrupted; i += kSlice) {
        const std::size_t n = std::min(kSlice, validation.draws.size() - i);
        FlightSet slice;
        slice.seed = validation.seed;
        slice.indices.assign(validation.indices.begin() + static_cast<std::ptrdiff_t>(i),
                             validation.indices.begin() + static_cast<std::ptrdiff_t>(i + n));
        slice.draws.assign(validation.draws.begin() + static_cast<std::ptrdiff_t>(i),
                           validation.draws.begin() + static_cast<std::ptrdiff_t>(i + n));
        std::vector<FlightMetrics> part =
            FlyAll(airframe, config, slice, options.sil, options.threads);
        m.insert(m.end(), part.begin(), part.end());
        r.flights_flown += static_cast<long long>(n);
        if (stop && stop->load()) r.interrupted = true;
      }
      return Score(options.objective, m);
    };
    std::vector<FlightMetrics> m;
    r.start_validation = validate(start, m);
    r.start_validation_eval = Evaluate(m);
    if (!r.interrupted) {
      r.best_validation = validate(r.best, m);
      r.best_validation_eval = Evaluate(m);
    }
    r.validated = !r.interrupted;
    if (r.interrupted) r.stop_reason = "interrupted during the validation flights";
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tvc::tuner
