// LoadScenario (config_files.hpp): every schema row with a member, the [faults] table (its kinds
// share table-wide ranges) and the optional [tuning] table, which gives all its bounds or none.
#include <algorithm>
#include <stdexcept>

#include "atmosphere_loader.hpp"
#include "config_reader.hpp"
#include "tvc/core/fault_params.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/config_schema.hpp"

namespace tvc::tuner {

namespace {

// [faults] (fault_params.hpp): per kind a probability and its onset and duration ranges, with
// table-wide default ranges, and the size of each kind's effect.
void ReadFaults(const Reader& r, FaultScenario& f) {
  r.ReadRows(ScenarioKeySchema().faults, f);
  auto range = [&](const std::string& key, std::array<double, 2> fallback, double min,
                   const std::string& what) {
    const auto p = r.OptPair(key);
    if (!p) return fallback;
    if ((*p)[0] > (*p)[1])
      r.Fail(key, "range out of order: " + Num((*p)[0]) + " > " + Num((*p)[1]));
    if ((*p)[0] < min) r.Fail(key, what + " must be >= " + Num(min) + ", got " + Num((*p)[0]));
    return *p;
  };
  auto fraction = [&](const std::string& key, double fallback) {
    const double v = r.NumberOr(key, fallback);
    if (v < 0.0 || v > 1.0) r.Fail(key, "a probability must lie in [0, 1], got " + Num(v));
    return v;
  };
  // Onsets may be negative (on the pad, before the igniter command); 10 min is past any flight.
  const auto onset = range("faults.onset_s", FaultSpec{}.onset_s, -600.0, "an onset");
  const auto duration = range("faults.duration_s", FaultSpec{}.duration_s, 0.0, "a duration");
  for (int k = 0; k < kFaultKindCount; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    FaultSpec& spec = f.kinds[static_cast<size_t>(k)];
    spec.onset_s = onset;
    spec.duration_s = duration;
    if (!FaultSupported(kind)) continue;
    const std::string name = std::string("faults.") + FaultName(kind);
    spec.probability = fraction(name, 0.0);
    if (kind == FaultKind::kFcReset) continue;  // its tick is drawn over the flight
    spec.onset_s = range(name + "_onset_s", onset, -600.0, "an onset");
    // A rebooting BNO055 is out for its power-on time (650 ms) and its set-up, whatever the
    // table-wide durations say.
    const std::array<double, 2> kind_duration =
        kind == FaultKind::kImuReset ? std::array<double, 2>{0.65, 1.0} : duration;
    spec.duration_s = range(name + "_duration_s", kind_duration, 0.0, "a duration");
  }
}

}  // namespace

Scenario LoadScenario(const std::filesystem::path& path, const std::vector<std::string>& sets) {
  const std::string text = ReadFile(path, kMaxConfigBytes, "a scenario file");
  const std::string file = path.string();
  toml::table root = ParseFile(path, text);
  Reader r(root, file, ScenarioKeys(), "--scenario-set");
  for (const auto& s : sets) r.ApplySet(s);
  r.RejectUnknown();

  // Every key with a member (schema rows); absent keys keep Scenario{}'s values (params.hpp:
  // disturbances off, sensor imperfections off, the model figures' defaults).
  Scenario sc;
  sc.source = file;
  sc.name = r.OptString("name").value_or(path.stem().string());
  r.ReadRows(ScenarioKeySchema().top, sc);

  ReadFaults(r, sc.faults);
  std::uint64_t hash = HashWithSets(text, sets);
  ReadAtmosphere(r, path, sc.atmosphere, hash);

  if (r.Has("tuning")) {
    TuningBounds b;
    const auto& rows = ScenarioKeySchema().tuning;
    const auto required = static_cast<std::size_t>(
        std::count_if(rows.begin(), rows.end(), [](const auto& row) { return row.Generic(); }));
    for (const auto& row : rows) {
      if (row.Generic() && !r.Has(row.key)) {
        r.Fail(row.key, "missing: a scenario's [tuning] table must give all " +
                            std::to_string(required) + " bounds of the gains and the cutoff");
      }
    }
    r.ReadRows(rows, b);
    r.BelowNyquist("tuning.cutoff_hz", b.cutoff_hz);
    b.integral_limit = r.OptBounds("tuning.integral_limit");
    sc.tuning = b;
  }

  sc.content_hash = HexHash(hash);
  return sc;
}

}  // namespace tvc::tuner
