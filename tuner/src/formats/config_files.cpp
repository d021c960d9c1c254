#include "tvc/tuner/formats/config_files.hpp"

#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/drag_estimate.hpp"
#include "tvc/core/fault_params.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_schema.hpp"
#include "tvc/tuner/formats/enum_names.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner {

namespace {

std::string Num(double v) { return FormatDouble(v); }

template <class O>
void AddKeys(std::vector<std::string>& keys, std::set<std::string>& text,
             const std::vector<KeyRow<O>>& rows) {
  for (const auto& row : rows) {
    keys.push_back(row.key);
    if (row.type == KeyType::kSpread) keys.push_back(row.key + "_sigma");
    if (row.type == KeyType::kString) text.insert(row.key);
  }
}

// The keys each file may hold (spreads twice: "x" and "x_sigma"), and those whose value is text
// (a --set value that is not a TOML string is taken verbatim), from the schema.
struct KeySets {
  std::vector<std::string> keys;
  std::set<std::string> text;
};

KeySets MakeAirframeKeys() {
  KeySets k;
  const AirframeSchema& s = AirframeKeySchema();
  AddKeys(k.keys, k.text, s.top);
  AddKeys(k.keys, k.text, s.transitions);
  AddKeys(k.keys, k.text, s.fins);
  AddKeys(k.keys, k.text, s.rail_buttons);
  AddKeys(k.keys, k.text, s.launch_lugs);
  AddKeys(k.keys, k.text, s.body_sections);
  AddKeys(k.keys, k.text, s.tuning);
  return k;
}

KeySets MakeScenarioKeys() {
  KeySets k;
  const ScenarioSchema& s = ScenarioKeySchema();
  AddKeys(k.keys, k.text, s.top);
  AddKeys(k.keys, k.text, s.faults);
  AddKeys(k.keys, k.text, s.tuning);
  return k;
}

const KeySets& AirframeKeySets() {
  static const KeySets k = MakeAirframeKeys();
  return k;
}
const KeySets& ScenarioKeySets() {
  static const KeySets k = MakeScenarioKeys();
  return k;
}

bool IsTextKey(const std::string& key) {
  return AirframeKeySets().text.count(key) > 0 || ScenarioKeySets().text.count(key) > 0;
}

// Sections that may also be arrays of tables ([[fins]] for several fin sets); their entries are
// named "fins[1]", "fins[2]", ... in messages.
const std::set<std::string> kArraySections = {"fins", "transitions", "rail_buttons", "launch_lugs",
                                              "body_sections"};

bool Contains(const std::vector<std::string>& v, std::string_view k) {
  return std::find(v.begin(), v.end(), k) != v.end();
}

// Edit distance (insertions, deletions, substitutions) between two keys.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean x?)" for the known key nearest a mistyped one, within two edits; else "".
std::string Suggestion(const std::vector<std::string>& known, const std::string& key) {
  const std::string* best = nullptr;
  std::size_t best_distance = 3;
  for (const auto& k : known) {
    const std::size_t d = EditDistance(k, key);
    if (d < best_distance) {
      best = &k;
      best_distance = d;
    }
  }
  return best ? " (did you mean " + *best + "?)" : "";
}

std::string TypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    default:
      return "nothing";
  }
}

std::string ParseErrorText(const toml::parse_error& e) {
  std::ostringstream os;
  os << e.description();
  return os.str();
}

// Parses the value text of a --set as TOML; a bare word that is not TOML is a string.
toml::table ParseSetValue(const std::string& key, const std::string& text) {
  const std::string doc = "v = " + text + "\n";
  try {
    toml::table t = toml::parse(doc);
    if (IsTextKey(key) && !t["v"].is_string()) {
      toml::table s;
      s.insert("v", text);
      return s;
    }
    return t;
  } catch (const toml::parse_error& e) {
    if (IsTextKey(key) || (text.find_first_of("\"'[]{}=") == std::string::npos && !text.empty())) {
      toml::table s;
      s.insert("v", text);
      return s;
    }
    throw std::runtime_error("'" + text + "' is not a TOML value (" + ParseErrorText(e) + ")");
  }
}

// Reads and checks values of one parsed file, naming file, line and key in every message.
class Reader {
 public:
  // `option` is the command-line option the overrides came from (--set, --scenario-set).
  Reader(toml::table& root, std::string file, const std::vector<std::string>& known,
         std::string option = "--set")
      : root_(root), file_(std::move(file)), known_(known), option_(std::move(option)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    std::string where = file_;
    if (auto it = set_origin_.find(key); it != set_origin_.end()) {
      where += ": " + option_ + " " + it->second + ": ";
    } else if (const toml::node* n = Find(key); n != nullptr && n->source().begin.line > 0) {
      where += ":" + std::to_string(n->source().begin.line) + ": ";
    } else {
      where += ": ";
    }
    throw std::runtime_error(where + key + ": " + what);
  }

  // "section.key", or "section[i].key" for the i-th (from 1) table of an array of tables.
  const toml::node* Find(const std::string& key) const {
    const auto dot = key.rfind('.');
    if (dot == std::string::npos) return root_.get(key);
    std::string name = key.substr(0, dot);
    std::size_t index = 0;
    if (const auto br = name.find('['); br != std::string::npos && name.back() == ']') {
      index = std::stoul(name.substr(br + 1, name.size() - br - 2));
      name = name.substr(0, br);
    }
    const toml::node* section = root_.get(name);
    if (section == nullptr) return nullptr;
    if (index > 0) {
      const auto* arr = section->as_array();
      if (arr == nullptr || index > arr->size()) return nullptr;
      section = arr->get(index - 1);
    }
    if (!section->is_table()) return nullptr;
    return section->as_table()->get(key.substr(dot + 1));
  }

  // The key prefixes of a section that may repeat: {} when absent, {"fins"} for a table,
  // {"fins[1]", "fins[2]", ...} for an array of tables.
  std::vector<std::string> Entries(const std::string& section) const {
    const toml::node* n = root_.get(section);
    if (n == nullptr) return {};
    if (n->is_table()) return {section};
    std::vector<std::string> out;
    if (const auto* arr = n->as_array()) {
      for (std::size_t i = 1; i <= arr->size(); ++i) {
        out.push_back(section + "[" + std::to_string(i) + "]");
      }
    }
    return out;
  }

  const std::string& file() const { return file_; }

  bool Has(const std::string& key) const { return Find(key) != nullptr; }

  void ApplySet(const std::string& set) {
    const auto [key, text] = SplitSetOption(set, option_);
    if (!Contains(known_, key)) {
      throw std::runtime_error(file_ + ": " + option_ + " " + set + ": unknown key " + key +
                               Suggestion(known_, key));
    }
    toml::table parsed;
    try {
      parsed = ParseSetValue(key, text);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(file_ + ": " + option_ + " " + set + ": " + key + ": " + e.what());
    }
    toml::node* value = parsed.get("v");
    toml::table* target = &root_;
    std::string leaf = key;
    if (const auto dot = key.rfind('.'); dot != std::string::npos) {
      const std::string section = key.substr(0, dot);
      leaf = key.substr(dot + 1);
      if (toml::node* s = root_.get(section); s != nullptr && !s->is_table()) {
        throw std::runtime_error(file_ + ": " + option_ + " " + set + ": " + section +
                                 " is not a table in the file");
      }
      if (!root_.contains(section)) root_.insert(section, toml::table{});
      target = root_.get(section)->as_table();
    }
    // A spread set one way replaces the other form, so --set wins over the file.
    if (leaf.size() > 6 && leaf.ends_with("_sigma")) {
      target->erase(leaf.substr(0, leaf.size() - 6));
    } else {
      target->erase(leaf + "_sigma");
    }
    target->insert_or_assign(leaf, std::move(*value));
    set_origin_[key] = set;
  }

  // Every key of the file must be known: typo protection.
  void RejectUnknown() const {
    std::set<std::string> sections;
    for (const auto& k : known_) {
      if (const auto dot = k.rfind('.'); dot != std::string::npos)
        sections.insert(k.substr(0, dot));
    }
    for (const auto& [k, node] : root_) {
      const std::string key(k.str());
      if (node.is_table() && sections.count(key)) {
        for (const auto& [k2, node2] : *node.as_table()) {
          const std::string dotted = key + "." + std::string(k2.str());
          if (!Contains(known_, dotted)) {
            Fail(dotted, "unknown key " + dotted + Suggestion(known_, dotted));
          }
        }
      } else if (node.is_array() && kArraySections.count(key) && sections.count(key)) {
        const auto& arr = *node.as_array();
        for (std::size_t i = 0; i < arr.size(); ++i) {
          const std::string entry = key + "[" + std::to_string(i + 1) + "]";
          const auto* t = arr.get(i)->as_table();
          if (t == nullptr) {
            throw std::runtime_error(file_ + ": " + entry + ": expected a table ([[" + key +
                                     "]]), got " + TypeName(*arr.get(i)));
          }
          for (const auto& [k2, node2] : *t) {
            const std::string dotted = key + "." + std::string(k2.str());
            if (!Contains(known_, dotted)) {
              Fail(entry + "." + std::string(k2.str()),
                   "unknown key " + dotted + Suggestion(known_, dotted));
            }
          }
        }
      } else if (sections.count(key)) {
        Fail(key, "expected a table [" + key + "], got " + TypeName(node));
      } else if (!Contains(known_, key)) {
        Fail(key, node.is_table() ? "unknown table [" + key + "]"
                                  : "unknown key " + key + Suggestion(known_, key));
      }
    }
  }

  std::optional<double> OptNumber(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    double v = 0.0;
    if (const auto* i = n->as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = n->as_floating_point()) {
      v = f->get();
    } else {
      Fail(key, "expected a number, got " + TypeName(*n));
    }
    if (!std::isfinite(v)) Fail(key, "must be finite, got " + Num(v));
    return v;
  }

  double Number(const std::string& key) const {
    if (auto v = OptNumber(key)) return *v;
    Fail(key, "missing required key");
  }

  double NumberOr(const std::string& key, double fallback) const {
    return OptNumber(key).value_or(fallback);
  }

  std::optional<std::int64_t> OptInteger(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    if (const auto* i = n->as_integer()) return i->get();
    Fail(key, "expected an integer, got " + TypeName(*n));
  }

  std::optional<bool> OptBool(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    if (const auto* b = n->as_boolean()) return b->get();
    Fail(key, "expected true or false, got " + TypeName(*n));
  }

  std::optional<std::string> OptString(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    if (const auto* s = n->as_string()) return s->get();
    Fail(key, "expected a string, got " + TypeName(*n));
  }

  // A two-element numeric array.
  std::optional<std::array<double, 2>> OptPair(const std::string& key) const {
    const toml::node* n = Find(key);
    if (n == nullptr) return std::nullopt;
    const auto* a = n->as_array();
    if (a == nullptr || a->size() != 2) {
      Fail(key, "expected a two-element array [lo, hi], got " +
                    (a ? "an array of " + std::to_string(a->size()) : TypeName(*n)));
    }
    return PairOf(key, *a, "", "in [lo, hi]");
  }

  // The two finite numbers of a two-element array; `at` and `what` word the messages.
  std::array<double, 2> PairOf(const std::string& key, const toml::array& a, const std::string& at,
                               const std::string& what) const {
    std::array<double, 2> out{};
    for (std::size_t i = 0; i < 2; ++i) {
      const toml::node& e = *a.get(i);
      if (const auto* iv = e.as_integer()) {
        out[i] = static_cast<double>(iv->get());
      } else if (const auto* fv = e.as_floating_point()) {
        out[i] = fv->get();
      } else {
        Fail(key, at + "expected numbers " + what + ", got " + TypeName(e));
      }
      if (!std::isfinite(out[i])) Fail(key, at + "must be finite, got " + Num(out[i]));
    }
    return out;
  }

  // A table of (x, y) points, [[x0, y0], [x1, y1], ...]: at least two, finite numbers.
  std::vector<std::array<double, 2>> PointTable(const std::string& key,
                                                const std::string& what) const {
    std::vector<std::array<double, 2>> out;
    const toml::node* n = Find(key);
    if (n == nullptr) return out;
    const auto* a = n->as_array();
    if (a == nullptr) Fail(key, "expected an array of " + what + " pairs, got " + TypeName(*n));
    if (a->size() < 2) {
      Fail(key, "expected at least two " + what + " points, got " + std::to_string(a->size()));
    }
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto* p = a->get(i)->as_array();
      const std::string at = "point " + std::to_string(i + 1) + ": ";
      if (p == nullptr || p->size() != 2) Fail(key, at + "expected a pair [" + what + "]");
      out.push_back(PairOf(key, *p, at, "[" + what + "]"));
    }
    return out;
  }

  // Tuning bounds: 0 < lo < hi (they are searched in log space).
  std::array<double, 2> Bounds(const std::string& key, std::array<double, 2> fallback) const {
    const auto b = OptPair(key);
    if (!b) return fallback;
    if ((*b)[0] <= 0.0)
      Fail(key, "lower bound must be > 0 (searched in log space), got " + Num((*b)[0]));
    if ((*b)[0] >= (*b)[1]) {
      Fail(key, "bounds out of order: lo " + Num((*b)[0]) + " must be < hi " + Num((*b)[1]));
    }
    return *b;
  }

  // A filter cutoff range below the Nyquist frequency of the flight computer's loop.
  void BelowNyquist(const std::string& key, const std::array<double, 2>& b) const {
    const double nyquist = static_cast<double>(fw::DefaultConfig().control_rate_hz) / 2.0;
    if (!(b[1] < nyquist)) {
      Fail(key, "upper bound " + Num(b[1]) + " Hz must be below the Nyquist frequency " +
                    Num(nyquist) + " Hz (half the flight computer's control rate)");
    }
  }

  Spread ReadSpread(const std::string& key) const {
    const std::string sigma_key = key + "_sigma";
    const bool has_base = Has(key);
    const bool has_sigma = Has(sigma_key);
    if (has_base && has_sigma) Fail(key, "give either " + key + " or " + sigma_key + ", not both");
    if (has_sigma) {
      const double s = Number(sigma_key);
      if (s < 0.0) Fail(sigma_key, "a standard deviation must be >= 0, got " + Num(s));
      return Spread::Normal(s);
    }
    if (!has_base) return Spread{};
    const toml::node* n = Find(key);
    if (n->is_array()) {
      const auto p = *OptPair(key);
      if (p[0] > p[1]) Fail(key, "range out of order: " + Num(p[0]) + " > " + Num(p[1]));
      return Spread::Uniform(p[0], p[1]);
    }
    if (!n->is_number()) {
      Fail(key, "expected [lo, hi], a number, or " + sigma_key + " = sigma; got " + TypeName(*n));
    }
    return Spread::Fixed(*OptNumber(key));
  }

  // Range checks on a spread's possible values (NaN limits: no bound on that side).
  void SpreadWithin(const std::string& key, const Spread& s, double lo, double hi,
                    const std::string& why) const {
    if (s.kind == Spread::Kind::kNormal) {
      const double max_sigma = (hi - lo) / 2.0;
      if (s.sigma > max_sigma) {
        Fail(key + "_sigma",
             "must be <= " + Num(max_sigma) + " (" + why + "), got " + Num(s.sigma));
      }
    } else if (s.kind == Spread::Kind::kUniform) {
      if (s.lo < lo || s.hi > hi) {
        Fail(key, "values must lie in [" + Num(lo) + ", " +
                      (std::isnan(hi) ? "inf)" : Num(hi) + "]") + " (" + why + "), got [" +
                      Num(s.lo) + ", " + Num(s.hi) + "]");
      }
    }
  }

  // A number against a schema row's limits.
  void Check(const std::string& key, double v, const Limits& l, const std::string& unit) const {
    if (!l.Bounded()) return;
    const bool low_ok = std::isnan(l.lo) || (l.lo_open ? v > l.lo : v >= l.lo);
    const bool high_ok = std::isnan(l.hi) || (l.hi_open ? v < l.hi : v <= l.hi);
    if (low_ok && high_ok) return;
    if (std::isnan(l.hi) && l.lo == 0.0) {
      Fail(key, std::string(l.lo_open ? "must be > 0" : "must be >= 0") + ", got " + Num(v));
    }
    std::string interval = std::string(l.lo_open ? "(" : "[") +
                           (std::isnan(l.lo) ? "-inf" : Num(l.lo)) + ", " +
                           (std::isnan(l.hi) ? "inf" : Num(l.hi)) + (l.hi_open ? ")" : "]");
    if (*l.why != '\0') {
      interval += std::string(" (") + l.why + ")";
    } else if (!unit.empty()) {
      interval += " " + unit;
    }
    Fail(key, "must lie in " + interval + ", got " + Num(v));
  }

  // Reads one schema row into its member (rows without a member are read by hand).
  template <class O>
  void Read(const KeyRow<O>& row, O& owner, const std::string& key) const {
    if (row.number) {
      double& v = row.number(owner);
      v = row.Required() ? Number(key) : NumberOr(key, v);
      Check(key, v, row.limits, row.unit);
    } else if (row.flag) {
      bool& b = row.flag(owner);
      b = OptBool(key).value_or(b);
    } else if (row.spread) {
      Spread& sp = row.spread(owner);
      if (Has(key) || Has(key + "_sigma")) sp = ReadSpread(key);
      if (row.limits.Bounded()) {
        SpreadWithin(key, sp, std::isnan(row.limits.lo) ? -HUGE_VAL : row.limits.lo, row.limits.hi,
                     row.limits.why);
      }
      if (*row.limits.no_sigma != '\0' && sp.kind == Spread::Kind::kNormal) {
        Fail(key + "_sigma", row.limits.no_sigma);
      }
    } else if (row.bounds) {
      auto& b = row.bounds(owner);
      b = Bounds(key, b);
    }
  }

  // Every row with a member, in the schema's order; `entry` names the table of a repeatable
  // section ("fins[2]"), empty for the rows' own section.
  template <class O>
  void ReadRows(const std::vector<KeyRow<O>>& rows, O& owner, const std::string& entry = "") const {
    for (const auto& row : rows) {
      if (!row.Generic()) continue;
      Read(row, owner, entry.empty() ? row.key : entry + row.key.substr(row.key.find('.')));
    }
  }

  void Positive(const std::string& key, double v) const {
    if (!(v > 0.0)) Fail(key, "must be > 0, got " + Num(v));
  }
  void NonNegative(const std::string& key, double v) const {
    if (!(v >= 0.0)) Fail(key, "must be >= 0, got " + Num(v));
  }

 private:
  toml::table& root_;
  std::string file_;
  const std::vector<std::string>& known_;
  std::string option_;
  std::map<std::string, std::string> set_origin_;
};

toml::table ParseFile(const std::filesystem::path& path, const std::string& text) {
  try {
    return toml::parse(text, path.string());
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw std::runtime_error(path.string() + ":" + std::to_string(src.begin.line) + ":" +
                             std::to_string(src.begin.column) +
                             ": TOML parse error: " + ParseErrorText(e));
  }
}

std::uint64_t HashWithSets(const std::string& text, const std::vector<std::string>& sets) {
  std::uint64_t h = Fnv1a64(text);
  for (const auto& s : sets) {
    h = Fnv1a64Update(h, std::string_view("\n--set ", 7));
    h = Fnv1a64Update(h, s);
  }
  return h;
}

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

// The value a choice key names, from its enum_names.hpp table; an unknown name fails listing the
// table's ("unknown fin shape \"x\" (trapezoidal, elliptical, freeform)").
template <class E, std::size_t N>
E ParseChoice(const Reader& r, const std::string& key, const std::string& text,
              const std::array<EnumName<E>, N>& table, const std::string& what) {
  if (const auto v = ParseEnum(table, text)) return *v;
  r.Fail(key, "unknown " + what + " \"" + text + "\" (" + NameList(table) + ")");
}

// A C_d(Mach) table as CSV: "Mach,C_d" per line (comma, semicolon, tab or space separated), an
// optional header line of names first, '#' comments and blank lines skipped.
std::vector<std::array<double, 2>> ReadDragCurveCsv(const std::filesystem::path& path) {
  const std::string text = ReadFile(path);
  std::vector<std::array<double, 2>> out;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    for (char& c : line) {
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    }
    std::istringstream fields(line);
    std::vector<std::string> cells;
    for (std::string f; fields >> f;) cells.push_back(f);
    if (cells.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(line_no) + ": ";
    std::array<double, 2> v{};
    bool numeric = cells.size() == 2;
    for (std::size_t i = 0; numeric && i < 2; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(cells[i].c_str(), &end);
      numeric = end != cells[i].c_str() && *end == '\0' && std::isfinite(v[i]);
    }
    if (!numeric) {
      if (first) {
        first = false;
        continue;  // a header line
      }
      throw std::runtime_error(where + "expected two numbers \"Mach,C_d\", got \"" + line + "\"");
    }
    first = false;
    out.push_back(v);
  }
  if (out.size() < 2) {
    throw std::runtime_error(path.string() +
                             ": a drag curve needs at least two Mach,C_d rows, got " +
                             std::to_string(out.size()));
  }
  return out;
}

}  // namespace

std::pair<std::string, std::string> SplitSetOption(const std::string& set,
                                                   std::string_view option) {
  const std::string opt(option);
  const auto eq = set.find('=');
  if (eq == std::string::npos) {
    throw std::runtime_error(opt + " " + set + ": expected section.key=value");
  }
  std::string key(Trim(std::string_view(set).substr(0, eq)));
  std::string value(Trim(std::string_view(set).substr(eq + 1)));
  if (key.empty()) throw std::runtime_error(opt + " " + set + ": empty key");
  return {key, value};
}

const std::vector<std::string>& AirframeKeys() { return AirframeKeySets().keys; }
const std::vector<std::string>& ScenarioKeys() { return ScenarioKeySets().keys; }

Airframe LoadAirframe(const std::filesystem::path& path, const std::vector<std::string>& sets,
                      const std::optional<std::filesystem::path>& motor_override) {
  const std::string text = ReadFile(path, kMaxConfigBytes, "an airframe file");
  const std::string file = path.string();
  toml::table root = ParseFile(path, text);
  Reader r(root, file, AirframeKeys());
  for (const auto& s : sets) r.ApplySet(s);
  r.RejectUnknown();

  // Every key with a member (schema rows), then the keys read by hand and the checks across keys.
  const AirframeSchema& schema = AirframeKeySchema();
  Airframe a;
  a.source = file;
  a.name = r.OptString("name").value_or(path.stem().string());
  r.ReadRows(schema.top, a);

  const double length = a.body.length_m;
  const double radius = a.body.diameter_m / 2.0;
  const auto within_body = [&](const std::string& key, double station) {
    if (!(station > 0.0 && station < length)) {
      r.Fail(key, "station " + Num(station) + " m lies outside the body (0, " + Num(length) +
                      ") m from the nose tip");
    }
  };

  within_body("mass.cg_m", a.mass.cg_m);
  // Triangle inequality of a rigid body's principal moments: I_axial <= I_x + I_y = 2 I_t.
  if (a.mass.inertia_axial_kgm2 > 2.0 * a.mass.inertia_transverse_kgm2) {
    r.Fail("mass.inertia_axial_kgm2",
           "no rigid body has an axial moment above twice the transverse one (" +
               Num(a.mass.inertia_axial_kgm2) + " > 2 * " + Num(a.mass.inertia_transverse_kgm2) +
               ")");
  }

  if (auto shape = r.OptString("nose.shape")) {
    a.nose.shape = ParseChoice(r, "nose.shape", *shape, kNoseShapeNames, "shape");
  }
  if (a.nose.length_m >= length) {
    r.Fail("nose.length_m", "nose (" + Num(a.nose.length_m) + " m) is not shorter than the body (" +
                                Num(length) + " m)");
  }
  a.nose.shape_parameter = r.NumberOr("nose.shape_parameter", DefaultShapeParameter(a.nose.shape));
  if (a.nose.shape_parameter < 0.0 || a.nose.shape_parameter > 1.0) {
    r.Fail("nose.shape_parameter", "must lie in [0, 1], got " + Num(a.nose.shape_parameter));
  }

  // Transitions (body-diameter changes, boat tails), in station order.
  double profile_end = a.nose.length_m;
  for (const std::string& t : r.Entries("transitions")) {
    TransitionParams tr;
    r.ReadRows(schema.transitions, tr, t);
    if (tr.position_m < profile_end - 1e-9) {
      r.Fail(t + ".position_m", "station " + Num(tr.position_m) +
                                    " m lies inside the nose or the previous transition (which end "
                                    "at " +
                                    Num(profile_end) + " m)");
    }
    if (tr.position_m + tr.length_m > length + 1e-9) {
      r.Fail(t + ".length_m", "the transition (" + Num(tr.position_m) + " + " + Num(tr.length_m) +
                                  " m) runs past the aft end (" + Num(length) + " m)");
    }
    profile_end = tr.position_m + tr.length_m;
    a.transitions.push_back(tr);
  }

  // Fin sets: [fins] for one, [[fins]] for several.
  const std::vector<std::string> fin_entries = r.Entries("fins");
  if (fin_entries.empty()) r.Fail("fins.count", "missing required key");
  a.fin_sets.clear();
  for (const std::string& f : fin_entries) {
    FinParams fins;
    const auto count = r.OptInteger(f + ".count");
    if (!count) r.Fail(f + ".count", "missing required key");
    if (*count < 0 || *count > 8) {
      r.Fail(f + ".count", "must be 0 (finless) to 8, got " + std::to_string(*count));
    }
    fins.count = static_cast<int>(*count);
    if (auto shape = r.OptString(f + ".shape")) {
      fins.shape = ParseChoice(r, f + ".shape", *shape, kFinShapeNames, "fin shape");
    }
    if (auto cs = r.OptString(f + ".cross_section")) {
      fins.cross_section =
          ParseChoice(r, f + ".cross_section", *cs, kFinCrossSectionNames, "cross-section");
    }
    r.ReadRows(schema.fins, fins, f);
    fins.surface_roughness_m = r.OptNumber(f + ".surface_roughness_m");
    if (fins.surface_roughness_m)
      r.NonNegative(f + ".surface_roughness_m", *fins.surface_roughness_m);
    fins.cd = r.OptNumber(f + ".cd");
    if (fins.cd) r.NonNegative(f + ".cd", *fins.cd);
    const bool needed = fins.count > 0;
    // A finless set may keep its (unused) geometry in the file; it is read for type checks.
    const auto get = [&](const std::string& key, double fallback) {
      return needed ? r.Number(key) : r.NumberOr(key, fallback);
    };
    fins.position_m = get(f + ".position_m", fins.position_m);
    if (fins.shape == FinShape::kFreeform) {
      fins.points = r.PointTable(f + ".points", "x, y");
      if (needed && fins.points.empty()) r.Fail(f + ".points", "missing required key");
      fins.span_m = 0.0;
      for (const auto& q : fins.points) fins.span_m = std::max(fins.span_m, q[1]);
      fins.root_chord_m = fins.points.empty() ? 0.0 : fins.points.back()[0];
    } else {
      fins.root_chord_m = get(f + ".root_chord_m", fins.root_chord_m);
      fins.span_m = get(f + ".span_m", fins.span_m);
      if (fins.shape == FinShape::kTrapezoidal) {
        fins.tip_chord_m = get(f + ".tip_chord_m", fins.tip_chord_m);
        fins.sweep_m = get(f + ".sweep_m", fins.sweep_m);
      }
      if (needed) {
        r.Positive(f + ".root_chord_m", fins.root_chord_m);
        r.Positive(f + ".span_m", fins.span_m);
        if (fins.shape == FinShape::kTrapezoidal)
          r.NonNegative(f + ".tip_chord_m", fins.tip_chord_m);
      }
    }
    if (needed) {
      within_body(f + ".position_m", fins.position_m);
      try {
        (void)Planform(fins);
      } catch (const std::runtime_error& e) {
        r.Fail(f + (fins.shape == FinShape::kFreeform ? ".points" : ".span_m"), e.what());
      }
      const double root_end = fins.position_m + fins.root_chord_m;
      if (root_end > length + 1e-9) {
        r.Fail(f + ".position_m", "the fin root (" + Num(fins.position_m) + " + " +
                                      Num(fins.root_chord_m) + " m) runs past the aft end (" +
                                      Num(length) + " m)");
      }
    }
    a.fin_sets.push_back(fins);
  }

  // Rail buttons and launch lugs (drag only).
  for (const std::string& b : r.Entries("rail_buttons")) {
    ProtuberanceParams q;
    q.kind = ProtuberanceParams::Kind::kRailButton;
    const auto count = r.OptInteger(b + ".count").value_or(2);
    if (count < 1 || count > 16)
      r.Fail(b + ".count", "must lie in 1 to 16, got " + std::to_string(count));
    q.count = static_cast<int>(count);
    q.position_m = r.Number(b + ".position_m");
    within_body(b + ".position_m", q.position_m);
    r.ReadRows(schema.rail_buttons, q, b);
    q.cd = r.OptNumber(b + ".cd");
    if (q.cd) r.NonNegative(b + ".cd", *q.cd);
    if (q.position_m + (q.count - 1) * q.separation_m > length) {
      r.Fail(b + ".separation_m", "the last button lies past the aft end");
    }
    q.inner_diameter_m = r.NumberOr(b + ".inner_diameter_m", q.outer_diameter_m);
    r.Positive(b + ".inner_diameter_m", q.inner_diameter_m);
    if (q.inner_diameter_m > q.outer_diameter_m) {
      r.Fail(b + ".inner_diameter_m", "the waist is wider than the flange");
    }
    q.inner_height_m = r.NumberOr(b + ".inner_height_m", 0.0);
    if (q.inner_height_m < 0.0 || q.inner_height_m > q.height_m) {
      r.Fail(b + ".inner_height_m", "must lie in [0, height_m], got " + Num(q.inner_height_m));
    }
    a.protuberances.push_back(q);
  }
  for (const std::string& l : r.Entries("launch_lugs")) {
    ProtuberanceParams q;
    q.kind = ProtuberanceParams::Kind::kLaunchLug;
    const auto count = r.OptInteger(l + ".count").value_or(1);
    if (count < 1 || count > 16)
      r.Fail(l + ".count", "must lie in 1 to 16, got " + std::to_string(count));
    q.count = static_cast<int>(count);
    q.position_m = r.Number(l + ".position_m");
    within_body(l + ".position_m", q.position_m);
    r.ReadRows(schema.launch_lugs, q, l);
    q.cd = r.OptNumber(l + ".cd");
    if (q.cd) r.NonNegative(l + ".cd", *q.cd);
    q.surface_roughness_m = r.OptNumber(l + ".surface_roughness_m");
    if (q.surface_roughness_m) r.NonNegative(l + ".surface_roughness_m", *q.surface_roughness_m);
    if (q.inner_diameter_m >= q.outer_diameter_m) {
      r.Fail(l + ".inner_diameter_m", "the bore must be narrower than the tube");
    }
    a.protuberances.push_back(q);
  }

  // Body stretches with their own finish or a stated C_d, in station order, inside the body.
  double section_end = 0.0;
  for (const std::string& b : r.Entries("body_sections")) {
    BodySectionParams sec;
    r.ReadRows(schema.body_sections, sec, b);
    if (sec.from_m < section_end - 1e-9) {
      r.Fail(b + ".from_m", "station " + Num(sec.from_m) +
                                " m lies before the body's tip or inside the previous stretch");
    }
    if (!(sec.to_m > sec.from_m) || sec.to_m > length + 1e-9) {
      r.Fail(b + ".to_m",
             "must lie in (from_m, body length " + Num(length) + " m], got " + Num(sec.to_m));
    }
    section_end = sec.to_m;
    sec.surface_roughness_m = r.OptNumber(b + ".surface_roughness_m");
    if (sec.surface_roughness_m)
      r.NonNegative(b + ".surface_roughness_m", *sec.surface_roughness_m);
    sec.cd = r.OptNumber(b + ".cd");
    if (sec.cd) r.NonNegative(b + ".cd", *sec.cd);
    a.body_sections.push_back(sec);
  }

  a.aero.reference_area_m2 = r.OptNumber("aero.reference_area_m2");
  if (a.aero.reference_area_m2) r.Positive("aero.reference_area_m2", *a.aero.reference_area_m2);

  // C_d: a constant (aero.cd alone), a curve (aero.cd_mach inline or aero.cd_mach_file), or, when
  // the file gives neither, the geometry estimate (drag_estimate.hpp). aero.cd_scale multiplies a
  // curve; aero.cd with a curve rescales it so its first point is aero.cd (the older rule, kept):
  // give at most one of the two.
  if (r.Has("aero.cd_mach") && r.Has("aero.cd_mach_file")) {
    r.Fail("aero.cd_mach_file", "give aero.cd_mach or aero.cd_mach_file, not both");
  }
  if (r.Has("aero.cd_added") &&
      (r.Has("aero.cd") || r.Has("aero.cd_mach") || r.Has("aero.cd_mach_file"))) {
    r.Fail("aero.cd_added", "adds to the geometry estimate: not with aero.cd or a curve");
  }
  if (r.Has("aero.cd") && r.Has("aero.cd_scale")) {
    r.Fail("aero.cd_scale", "give aero.cd (the curve's first point) or aero.cd_scale, not both");
  }
  std::string curve_key = "aero.cd_mach";
  if (auto f = r.OptString("aero.cd_mach_file")) {
    curve_key = "aero.cd_mach_file";
    if (f->empty()) r.Fail(curve_key, "empty path");
    const std::filesystem::path given(*f);
    const auto curve_path = given.is_absolute() ? given : path.parent_path() / given;
    try {
      a.aero.cd_mach = ReadDragCurveCsv(curve_path);
    } catch (const std::runtime_error& e) {
      r.Fail(curve_key, e.what());
    }
    a.aero.cd_source = DragSource::kCurve;
  } else {
    a.aero.cd_mach = r.PointTable("aero.cd_mach", "Mach, C_d");
    if (!a.aero.cd_mach.empty()) a.aero.cd_source = DragSource::kCurve;
  }
  // C_d against Mach: Mach from >= 0 strictly increasing, C_d > 0.
  for (std::size_t i = 0; i < a.aero.cd_mach.size(); ++i) {
    const auto& [mach, cd] = a.aero.cd_mach[i];
    const std::string at = "point " + std::to_string(i + 1) + ": ";
    if (!(mach >= 0.0)) r.Fail(curve_key, at + "Mach must be >= 0, got " + Num(mach));
    if (i > 0 && !(mach > a.aero.cd_mach[i - 1][0])) {
      r.Fail(curve_key, at + "Mach " + Num(mach) + " must be above the previous point's " +
                            Num(a.aero.cd_mach[i - 1][0]));
    }
    if (!(cd > 0.0)) r.Fail(curve_key, at + "C_d must be > 0, got " + Num(cd));
  }
  if (a.aero.cd_mach.empty() && !r.Has("aero.cd")) {
    try {
      a.aero.cd_mach = GeometryDragCurve(a);
    } catch (const std::runtime_error& e) {
      r.Fail("aero.cd", std::string("no aero.cd and the geometry estimate failed: ") + e.what());
    }
    a.aero.cd_source = DragSource::kGeometry;
  }
  for (auto& p : a.aero.cd_mach) p[1] *= a.aero.cd_scale;
  if (r.Has("aero.cd")) {
    a.aero.cd = r.Number("aero.cd");
    if (a.aero.cd_mach.empty()) a.aero.cd_source = DragSource::kConstant;
  } else {
    a.aero.cd = a.aero.cd_mach.front()[1];
  }
  r.Positive("aero.cd", a.aero.cd);
  a.aero.cn_alpha_per_rad = r.OptNumber("aero.cn_alpha_per_rad");
  if (a.aero.cn_alpha_per_rad) r.Positive("aero.cn_alpha_per_rad", *a.aero.cn_alpha_per_rad);
  a.aero.cp_m = r.OptNumber("aero.cp_m");
  if (a.aero.cp_m) within_body("aero.cp_m", *a.aero.cp_m);

  // The motor: --motor, else [motor] file relative to this file's directory.
  std::filesystem::path motor_path;
  if (motor_override) {
    motor_path = *motor_override;
    a.motor.file = motor_override->string();
    (void)r.OptString("motor.file");  // still type-checked, though superseded
  } else {
    auto f = r.OptString("motor.file");
    if (!f) r.Fail("motor.file", "missing required key (or give a motor file on the command line)");
    if (f->empty()) r.Fail("motor.file", "empty path");
    a.motor.file = *f;
    const std::filesystem::path given(*f);
    motor_path = given.is_absolute() ? given : path.parent_path() / given;
  }
  std::string motor_bytes;
  try {
    a.motor_data = LoadMotorFile(motor_path, motor_bytes);
  } catch (const std::runtime_error& e) {
    if (motor_override) throw;
    r.Fail("motor.file", e.what());
  }
  const double motor_length = a.motor_data.length_m;
  a.motor.position_m = r.Number("motor.position_m");
  if (!(a.motor.position_m > 0.0 && a.motor.position_m <= length + motor_length)) {
    r.Fail("motor.position_m", "nozzle exit station " + Num(a.motor.position_m) +
                                   " m must lie in (0, body length + motor length = " +
                                   Num(length + motor_length) + "] m");
  }
  if (a.motor.position_m - motor_length < 0.0) {
    r.Fail("motor.position_m", "the motor (" + Num(motor_length) +
                                   " m long) would stick out of "
                                   "the nose: nozzle exit at " +
                                   Num(a.motor.position_m) + " m");
  }
  // With a motor from the command line, the airframe's motor.cg_from_nozzle_m, casing_radius_m
  // and exhaust_velocity_mps describe another motor: the new file's figures replace them (its
  // centre of mass when it gives one, else half its length; half its diameter; impulse over
  // propellant mass). The keys are still type-checked.
  const bool own_motor = !motor_override;
  const double file_cg = a.motor_data.cg_from_nozzle_m.value_or(motor_length / 2.0);
  a.motor.cg_from_nozzle_m = r.NumberOr("motor.cg_from_nozzle_m", file_cg);
  if (!own_motor) a.motor.cg_from_nozzle_m = file_cg;
  if (!(a.motor.cg_from_nozzle_m > 0.0 && a.motor.cg_from_nozzle_m <= motor_length)) {
    r.Fail("motor.cg_from_nozzle_m", "must lie in (0, motor length " + Num(motor_length) +
                                         "] m, got " + Num(a.motor.cg_from_nozzle_m));
  }
  a.motor.casing_radius_m = r.NumberOr("motor.casing_radius_m", a.motor_data.diameter_m / 2.0);
  if (!own_motor) a.motor.casing_radius_m = a.motor_data.diameter_m / 2.0;
  r.Positive("motor.casing_radius_m", a.motor.casing_radius_m);
  if (a.motor.casing_radius_m > radius) {
    r.Fail("motor.casing_radius_m", "casing radius " + Num(a.motor.casing_radius_m) +
                                        " m exceeds the body radius " + Num(radius) + " m");
  }
  a.motor.exhaust_velocity_mps = r.OptNumber("motor.exhaust_velocity_mps");
  if (!own_motor) a.motor.exhaust_velocity_mps.reset();
  if (a.motor.exhaust_velocity_mps) {
    r.Positive("motor.exhaust_velocity_mps", *a.motor.exhaust_velocity_mps);
  }

  a.gimbal.pivot_m = r.Number("gimbal.pivot_m");
  if (!(a.gimbal.pivot_m > a.mass.cg_m && a.gimbal.pivot_m <= length + motor_length)) {
    r.Fail("gimbal.pivot_m", "pivot station " + Num(a.gimbal.pivot_m) +
                                 " m must lie aft of the rocket's centre of mass (" +
                                 Num(a.mass.cg_m) + " m), or the gimbal steers the wrong way");
  }
  if (a.gimbal.deadband_deg >= a.gimbal.max_angle_deg) {
    r.Fail("gimbal.deadband_deg", "deadband " + Num(a.gimbal.deadband_deg) +
                                      " deg is not below the angle limit " +
                                      Num(a.gimbal.max_angle_deg) + " deg");
  }
  r.ReadRows(schema.tuning, a.tuning);
  r.BelowNyquist("tuning.cutoff_hz", a.tuning.cutoff_hz);
  if (r.Has("tuning.integral_limit"))
    a.tuning.integral_limit = r.Bounds("tuning.integral_limit", {});

  std::uint64_t h = HashWithSets(text, sets);
  h = Fnv1a64Update(h, std::string_view("\n--motor\n", 9));
  a.content_hash = HexHash(Fnv1a64Update(h, motor_bytes));
  return a;
}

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
  sc.recovery.ejection_delay_s = r.OptNumber("recovery.ejection_delay_s");
  if (sc.recovery.ejection_delay_s) {
    const double d = *sc.recovery.ejection_delay_s;
    if (!(d >= 0.0 && d <= 60.0)) {
      r.Fail("recovery.ejection_delay_s", "must lie in [0, 60] s, got " + Num(d));
    }
  }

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
    if (r.Has("tuning.integral_limit")) b.integral_limit = r.Bounds("tuning.integral_limit", {});
    sc.tuning = b;
  }

  sc.content_hash = HexHash(HashWithSets(text, sets));
  return sc;
}

namespace {

bool IsDataDir(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "airframes" / "default.toml", ec);
}

std::filesystem::path ExecutableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

std::filesystem::path FindDataDir() {
  if (const char* env = std::getenv("TVC_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!IsDataDir(env)) {
      throw std::runtime_error(std::string("TVC_DATA_DIR=") + env +
                               ": not a data directory (no airframes/default.toml in it)");
    }
    return env;
  }
  std::vector<std::filesystem::path> tried;
  if (const auto exe_dir = ExecutableDir(); !exe_dir.empty()) {
    for (const char* rel : {"data", "../share/tvc-tune/data", "../data", "../../data"}) {
      tried.push_back(exe_dir / rel);
    }
  }
#ifdef TVC_SOURCE_DIR
  tried.push_back(std::filesystem::path(TVC_SOURCE_DIR) / "data");
#endif
  for (const auto& dir : tried) {
    if (IsDataDir(dir)) return dir.lexically_normal();
  }
  std::string list;
  for (const auto& dir : tried) {
    list += ' ';
    list += dir.lexically_normal().string();
  }
  throw std::runtime_error("cannot find the data directory (set TVC_DATA_DIR); tried:" + list);
}

std::filesystem::path AirframePathOrDefault(const std::optional<std::filesystem::path>& given) {
  return given ? *given : FindDataDir() / "airframes" / "default.toml";
}

std::filesystem::path ScenarioPathOrDefault(const std::optional<std::filesystem::path>& given) {
  return given ? *given : FindDataDir() / "scenarios" / "default.toml";
}

}  // namespace tvc::tuner
