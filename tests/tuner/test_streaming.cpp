// The streamed evaluation (flights folded into the summary as they come, the flights CSV written
// a set at a time), the confidence intervals and their coverage, and the sensitivity indices.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "io_test_util.hpp"
#include "tvc/core/math.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/campaign/intervals.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/campaign/objective.hpp"
#include "tvc/tuner/campaign/sensitivity.hpp"
#include "tvc/tuner/campaign/summary.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/report/report.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ReadText;
using testing::ScratchDir;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameStat(const Stat& a, const Stat& b, const std::string& what) {
  EXPECT_TRUE(SameBits(a.mean, b.mean)) << what;
  EXPECT_TRUE(SameBits(a.median, b.median)) << what;
  EXPECT_TRUE(SameBits(a.p95, b.p95)) << what;
  EXPECT_TRUE(SameBits(a.max, b.max)) << what;
  EXPECT_EQ(a.count, b.count) << what;
}

// Flights with every kind of outcome: finite, failed, non-finite, landed or not, a NaN figure.
std::vector<FlightMetrics> MixedFlights(int n) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<FlightMetrics> out;
  for (int k = 0; k < n; ++k) {
    FlightMetrics m;
    m.tilt_rms_deg = 2.0 * u(gen);
    m.tilt_max_deg = m.tilt_rms_deg * (1.0 + u(gen));
    m.gimbal_saturated_time_s = u(gen) < 0.5 ? 0.0 : u(gen);
    m.gimbal_saturated_fraction = m.gimbal_saturated_time_s / 8.0;
    m.gimbal_rate_rms_dps = 50.0 * u(gen);
    m.drift_at_apogee_m = 100.0 * u(gen);
    m.apogee_m = k % 37 == 0 ? std::nan("") : 1000.0 + 100.0 * u(gen);
    m.landed = k % 3 != 0;
    m.landing_x_m = 300.0 * (u(gen) - 0.5);
    m.landing_y_m = 200.0 * (u(gen) - 0.3);
    m.finite = k % 41 != 5;
    m.loss_of_control = k % 53 == 2;
    out.push_back(m);
  }
  return out;
}

TEST(EvaluationSummary, FoldedFlightByFlightIsEvaluateAndScoreBitForBit) {
  const std::vector<FlightMetrics> flights = MixedFlights(997);
  EvaluationSummary s;
  for (const FlightMetrics& m : flights) s.Add(m);
  const Evaluation e = s.Result();
  // Against the statistics taken on the whole vector.
  std::array<std::vector<double>, kSummarisedFigures.size()> values;
  for (const FlightMetrics& m : flights)
    for (size_t i = 0; i < kSummarisedFigures.size(); ++i)
      if (m.finite) values[i].push_back(m.*kSummarisedFigures[i].flight);
  for (size_t i = 0; i < kSummarisedFigures.size(); ++i)
    ExpectSameStat(e.*kSummarisedFigures[i].stat, Summarise(values[i]), kSummarisedFigures[i].key);
  const LandingDispersion whole = Landings(flights);
  EXPECT_EQ(e.landing.count, whole.count);
  EXPECT_TRUE(SameBits(e.landing.major_sigma_m, whole.major_sigma_m));
  EXPECT_TRUE(SameBits(e.landing.azimuth_deg, whole.azimuth_deg));
  EXPECT_TRUE(SameBits(e.landing.inside_fraction[1], whole.inside_fraction[1]));
  ExpectSameStat(e.landing.distance_m, whole.distance_m, "landing distance");
  for (ObjectiveKind k : kReportedObjectives) {
    Objective o;
    o.kind = k;
    EXPECT_TRUE(SameBits(s.ObjectiveScore(k), Score(o, flights))) << ObjectiveName(k);
  }
  EXPECT_EQ(e.flights, 997);
  int non_finite = 0;
  for (const FlightMetrics& m : flights) non_finite += m.finite ? 0 : 1;
  EXPECT_EQ(e.non_finite, non_finite);
}

TEST(EvaluationSummary, TheSilFlightsFlownInPartsGiveTheSameSummaryOnOneOrTwoThreads) {
  const Airframe a = LoadAirframe(TVC_DATA_DIR "/airframes/default.toml");
  const Scenario sc = LoadScenario(TVC_DATA_DIR "/scenarios/default.toml");
  const fw::Config c = ConfigFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  SilOptions o;
  o.stop = StopAt::kApogee;
  const std::vector<FlightMetrics> whole = FlyAll(a, c, MakeFlightSet(sc, 3, 0, 24), o, 1);
  EvaluationSummary parts;
  FlightsCsvStream csv;
  std::string csv_text;
  for (const auto& [first, count] : {std::pair{0, 10}, std::pair{10, 7}, std::pair{17, 7}}) {
    const FlightSet set = MakeFlightSet(sc, 3, static_cast<uint64_t>(first), count);
    const std::vector<FlightMetrics> flights = FlyAll(a, c, set, o, 2);
    for (const FlightMetrics& m : flights) parts.Add(m);
    csv.Add(set, flights);
    csv_text += csv.Take();
  }
  ASSERT_EQ(parts.flights(), 24);
  const Evaluation e = parts.Result(), w = Evaluate(whole);
  for (const SummarisedFigure& f : kSummarisedFigures) ExpectSameStat(e.*f.stat, w.*f.stat, f.key);
  EXPECT_EQ(csv_text, FlightsCsv(MakeFlightSet(sc, 3, 0, 24), whole));
}

// Coverage of the 95 % intervals on samples of known distributions, 1000 samples each: the share
// of intervals holding the true figure lies within 3 binomial sigmas (0.7 %) of 95 % (the
// order-statistic interval rounds its ranks outwards, so it may cover a little more).
TEST(Intervals, CoverTheTrueFigureNinetyFivePercentOfTheTime) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double true_p95 = std::log(20.0), true_median = std::log(2.0);  // exponential, rate 1
  int p95_in = 0, median_in = 0, mean_in = 0;
  const int samples = 1000;
  for (int s = 0; s < samples; ++s) {
    std::vector<double> v(400);
    for (double& x : v) x = -std::log(1.0 - u(gen));
    const Interval mean = MeanInterval(v);
    mean_in += mean.lo <= 1.0 && 1.0 <= mean.hi;
    std::vector<double> w = v;
    const Interval p95 = QuantileInterval(w, 0.95), median = QuantileInterval(v, 0.5);
    ASSERT_TRUE(p95.bounded() && median.bounded());
    p95_in += p95.lo <= true_p95 && true_p95 <= p95.hi;
    median_in += median.lo <= true_median && true_median <= median.hi;
  }
  const double tol = 3.0 * std::sqrt(0.95 * 0.05 / samples);
  for (int in : {p95_in, median_in}) {
    EXPECT_GE(in / static_cast<double>(samples), 0.95 - tol);
    EXPECT_LE(in / static_cast<double>(samples), 0.975 + tol);
  }
  EXPECT_NEAR(mean_in / static_cast<double>(samples), 0.95, tol);
}

TEST(Intervals, TooFewFlightsForAP95LeaveItUnbounded) {
  std::vector<double> v(50);
  for (size_t k = 0; k < v.size(); ++k) v[k] = static_cast<double>(k);
  EXPECT_FALSE(QuantileInterval(v, 0.95).bounded());
  std::vector<double> w(200);
  for (size_t k = 0; k < w.size(); ++k) w[k] = static_cast<double>(w.size() - k);
  const Interval i = QuantileInterval(w, 0.95);
  ASSERT_TRUE(i.bounded());
  // Ranks floor(190 - 6.04) = 183 and ceil(196.04) = 197 of the values 1..200.
  EXPECT_EQ(i.lo, 183.0);
  EXPECT_EQ(i.hi, 197.0);
}

TEST(Intervals, FigureNames) {
  EXPECT_EQ(ParseFigure("tilt_p95").objective, ObjectiveKind::kTiltP95);
  const FigureRef r = ParseFigure("apogee_m.median");
  EXPECT_FALSE(r.objective);
  EXPECT_EQ(std::string(kSummarisedFigures[r.figure].key), "apogee_m");
  EXPECT_EQ(r.stat, Statistic::kMedian);
  EXPECT_EQ(ParseFigure("landing_distance_m.p95").figure, kSummarisedFigures.size());
  for (const char* bad : {"tilt", "apogee_m", "apogee_m.max", "wobble.mean", ""})
    EXPECT_NE(ErrorOf([&] { ParseFigure(bad); }).find("unknown figure"), std::string::npos) << bad;
}

// y = 3 x1 + sin(2 pi x2) / 2 + noise, x uniform on [0, 1]: S = Var(part) / Var(y) with
// Var(3 x1) = 0.75, Var(sin / 2) = 0.125, Var(noise) = 0.125 (sigma 0.354), and 0 for x3. The
// sine has no linear trend: a correlation would miss it, the conditional means do not.
TEST(Sensitivity, BinnedConditionalMeansFindEachInputsShare) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, std::sqrt(0.125));
  const size_t n = 3000;
  std::vector<std::vector<double>> x(4, std::vector<double>(n));
  std::vector<double> y(n);
  for (size_t k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) x[static_cast<size_t>(i)][k] = u(gen);
    x[3][k] = 1.0;  // an input without spread: left out
    y[k] = 3.0 * x[0][k] + 0.5 * std::sin(2.0 * kPi * x[1][k]) + noise(gen);
  }
  SensitivityOptions o;
  o.resamples = 60;
  const std::vector<InputIndex> r = RankInputs(x, y, o);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].input, 0u);
  EXPECT_EQ(r[1].input, 1u);
  EXPECT_EQ(r[2].input, 2u);
  for (const auto& [input, truth] : {std::pair{0, 0.75}, std::pair{1, 0.125}, std::pair{2, 0.0}}) {
    const InputIndex& s = r[static_cast<size_t>(input)];
    EXPECT_GT(s.sigma, 0.0);
    EXPECT_NEAR(s.index, truth, 4.0 * s.sigma + 0.01) << input;
  }
}

TEST(OutputFiles, AStreamedOutputIsPublishedWithTheOthersAndNotBefore) {
  ScratchDir dir;
  dir.Write("flights.csv", "old rows");
  {
    OutputFiles out;
    const size_t csv = out.AddStreamed(dir.path() / "flights.csv");
    out.Append(csv, "a,b\n");
    out.Append(csv, "1,2\n");
    EXPECT_EQ(ReadText(dir.path() / "flights.csv"), "old rows");
    out.Add(dir.path() / "report.json", "{}");
    EXPECT_TRUE(out.Commit());
  }
  EXPECT_EQ(ReadText(dir.path() / "flights.csv"), "a,b\n1,2\n");
  EXPECT_EQ(ReadText(dir.path() / "report.json"), "{}");
  // Abandoned (an error or a stop between the appends): the old file, no temporary.
  {
    OutputFiles out;
    const size_t csv = out.AddStreamed(dir.path() / "flights.csv");
    out.Append(csv, "partial\n");
  }
  EXPECT_EQ(ReadText(dir.path() / "flights.csv"), "a,b\n1,2\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 2);
}

}  // namespace
}  // namespace tvc::tuner
