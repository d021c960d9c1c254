#include "config_reader.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "tvc/fw/config.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"

namespace tvc::tuner {

namespace {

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

}  // namespace

std::string Num(double v) { return FormatDouble(v); }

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

Reader::Reader(toml::table& root, std::string file, const std::vector<std::string>& known,
               std::string option)
    : root_(root), file_(std::move(file)), known_(known), option_(std::move(option)) {}

void Reader::Fail(const std::string& key, const std::string& what) const {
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

const toml::node* Reader::Find(const std::string& key) const {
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

std::vector<std::string> Reader::Entries(const std::string& section) const {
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

void Reader::ApplySet(const std::string& set) {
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

void Reader::RejectUnknown() const {
  std::set<std::string> sections;
  for (const auto& k : known_) {
    if (const auto dot = k.rfind('.'); dot != std::string::npos) sections.insert(k.substr(0, dot));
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

std::optional<double> Reader::OptNumber(const std::string& key) const {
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

double Reader::Number(const std::string& key) const {
  if (auto v = OptNumber(key)) return *v;
  Fail(key, "missing required key");
}

double Reader::NumberOr(const std::string& key, double fallback) const {
  return OptNumber(key).value_or(fallback);
}

std::optional<std::int64_t> Reader::OptInteger(const std::string& key) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* i = n->as_integer()) return i->get();
  Fail(key, "expected an integer, got " + TypeName(*n));
}

std::optional<bool> Reader::OptBool(const std::string& key) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* b = n->as_boolean()) return b->get();
  Fail(key, "expected true or false, got " + TypeName(*n));
}

std::optional<std::string> Reader::OptString(const std::string& key) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* s = n->as_string()) return s->get();
  Fail(key, "expected a string, got " + TypeName(*n));
}

std::optional<std::array<double, 2>> Reader::OptPair(const std::string& key) const {
  const toml::node* n = Find(key);
  if (n == nullptr) return std::nullopt;
  const auto* a = n->as_array();
  if (a == nullptr || a->size() != 2) {
    Fail(key, "expected a two-element array [lo, hi], got " +
                  (a ? "an array of " + std::to_string(a->size()) : TypeName(*n)));
  }
  return PairOf(key, *a, "", "in [lo, hi]");
}

std::array<double, 2> Reader::PairOf(const std::string& key, const toml::array& a,
                                     const std::string& at, const std::string& what) const {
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

std::vector<std::array<double, 2>> Reader::PointTable(const std::string& key,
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

std::vector<double> Reader::NumberList(const std::string& key) const {
  std::vector<double> out;
  const toml::node* n = Find(key);
  if (n == nullptr) return out;
  const auto* a = n->as_array();
  if (a == nullptr) Fail(key, "expected an array of numbers, got " + TypeName(*n));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string at = "element " + std::to_string(i + 1) + ": ";
    double v = 0.0;
    if (const auto* iv = e.as_integer()) {
      v = static_cast<double>(iv->get());
    } else if (const auto* fv = e.as_floating_point()) {
      v = fv->get();
    } else {
      Fail(key, at + "expected a number, got " + TypeName(e));
    }
    if (!std::isfinite(v)) Fail(key, at + "must be finite, got " + Num(v));
    out.push_back(v);
  }
  return out;
}

std::optional<SearchBounds> Reader::OptBounds(const std::string& key) const {
  const auto b = OptPair(key);
  if (!b) return std::nullopt;
  const std::string why = SearchBounds::Problem((*b)[0], (*b)[1]);
  if (!why.empty()) Fail(key, why);
  return SearchBounds((*b)[0], (*b)[1]);
}

void Reader::BelowNyquist(const std::string& key, const SearchBounds& b) const {
  const double nyquist = static_cast<double>(fw::DefaultConfig().control_rate_hz) / 2.0;
  if (!(b.hi() < nyquist)) {
    Fail(key, "upper bound " + Num(b.hi()) + " Hz must be below the Nyquist frequency " +
                  Num(nyquist) + " Hz (half the flight computer's control rate)");
  }
}

Spread Reader::ReadSpread(const std::string& key) const {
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

void Reader::SpreadWithin(const std::string& key, const Spread& s, double lo, double hi,
                          const std::string& why) const {
  if (s.kind == Spread::Kind::kNormal) {
    const double max_sigma = (hi - lo) / 2.0;
    if (s.sigma > max_sigma) {
      Fail(key + "_sigma", "must be <= " + Num(max_sigma) + " (" + why + "), got " + Num(s.sigma));
    }
  } else if (s.kind == Spread::Kind::kUniform) {
    if (s.lo < lo || s.hi > hi) {
      Fail(key, "values must lie in [" + Num(lo) + ", " +
                    (std::isnan(hi) ? "inf)" : Num(hi) + "]") + " (" + why + "), got [" +
                    Num(s.lo) + ", " + Num(s.hi) + "]");
    }
  }
}

void Reader::Check(const std::string& key, double v, const Limits& l,
                   const std::string& unit) const {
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

void Reader::Positive(const std::string& key, double v) const {
  if (!(v > 0.0)) Fail(key, "must be > 0, got " + Num(v));
}

void Reader::NonNegative(const std::string& key, double v) const {
  if (!(v >= 0.0)) Fail(key, "must be >= 0, got " + Num(v));
}

}  // namespace tvc::tuner
