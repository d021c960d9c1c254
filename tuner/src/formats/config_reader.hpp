// The reader under the airframe and scenario loaders (airframe_loader.cpp, scenario_loader.cpp): a
// parsed TOML document with the --set overrides applied, typed getters, and Fail, whose message
// names the file, the line (or the --set that gave the value) and the dotted key. Every schema row
// with a member (config_schema.hpp) is read by Read/ReadRows; the loaders read the rest by hand.
// Private to the formats room.
#pragma once

#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/tuner/formats/config_schema.hpp"
#include "tvc/tuner/formats/enum_names.hpp"

namespace tvc::tuner {

// A number as the messages print it (FormatDouble).
std::string Num(double v);

// Parses a whole file; a syntax error names file, line and column.
toml::table ParseFile(const std::filesystem::path& path, const std::string& text);

// FNV-1a 64 over the file's text and each --set text (config_files.hpp, provenance).
std::uint64_t HashWithSets(const std::string& text, const std::vector<std::string>& sets);

// Reads and checks values of one parsed file, naming file, line and key in every message.
class Reader {
 public:
  // `known` are the dotted keys the file may hold; `option` is the command-line option the
  // overrides come from (--set, --scenario-set).
  Reader(toml::table& root, std::string file, const std::vector<std::string>& known,
         std::string option = "--set");

  // Throws std::runtime_error "file:line: key: what" (or "file: --set s: key: what").
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  // "section.key", or "section[i].key" for the i-th (from 1) table of an array of tables.
  const toml::node* Find(const std::string& key) const;
  bool Has(const std::string& key) const { return Find(key) != nullptr; }

  // The key prefixes of a section that may repeat: {} when absent, {"fins"} for a table,
  // {"fins[1]", "fins[2]", ...} for an array of tables.
  std::vector<std::string> Entries(const std::string& section) const;

  const std::string& file() const { return file_; }

  // One "section.key=value" override, applied to the parsed document.
  void ApplySet(const std::string& set);
  // Every key of the file must be known: typo protection.
  void RejectUnknown() const;

  std::optional<double> OptNumber(const std::string& key) const;  // finite
  double Number(const std::string& key) const;                    // required
  double NumberOr(const std::string& key, double fallback) const;
  std::optional<std::int64_t> OptInteger(const std::string& key) const;
  std::optional<bool> OptBool(const std::string& key) const;
  std::optional<std::string> OptString(const std::string& key) const;
  // A two-element numeric array.
  std::optional<std::array<double, 2>> OptPair(const std::string& key) const;
  // A table of (x, y) points, [[x0, y0], [x1, y1], ...]: at least two, finite numbers; {} when
  // absent. `what` names the pair in messages ("Mach, C_d").
  std::vector<std::array<double, 2>> PointTable(const std::string& key,
                                                const std::string& what) const;

  // An array of finite numbers, [a, b, ...]; {} when absent.
  std::vector<double> NumberList(const std::string& key) const;

  // Tuning bounds: 0 < lo < hi (they are searched in log space).
  // A search range [lo, hi] (SearchBounds's rules), or nullopt when the key is absent.
  std::optional<SearchBounds> OptBounds(const std::string& key) const;
  // A filter cutoff range below the Nyquist frequency of the flight computer's loop.
  void BelowNyquist(const std::string& key, const SearchBounds& b) const;
  // A scenario disturbance: [lo, hi], a number, or <key>_sigma.
  Spread ReadSpread(const std::string& key) const;
  // Range checks on a spread's possible values (NaN limits: no bound on that side).
  void SpreadWithin(const std::string& key, const Spread& s, double lo, double hi,
                    const std::string& why) const;
  // A number against a schema row's limits.
  void Check(const std::string& key, double v, const Limits& l, const std::string& unit) const;

  void Positive(const std::string& key, double v) const;
  void NonNegative(const std::string& key, double v) const;

  // Reads one schema row into its member (rows without a member are read by hand).
  template <class O>
  void Read(const KeyRow<O>& row, O& owner, const std::string& key) const;

  // Every row with a member, in the schema's order; `entry` names the table of a repeatable section
  // ("fins[2]"), empty for the rows' own section.
  template <class O>
  void ReadRows(const std::vector<KeyRow<O>>& rows, O& owner, const std::string& entry = "") const {
    for (const auto& row : rows) {
      if (!row.Generic()) continue;
      Read(row, owner, entry.empty() ? row.key : entry + row.key.substr(row.key.find('.')));
    }
  }

 private:
  std::array<double, 2> PairOf(const std::string& key, const toml::array& a, const std::string& at,
                               const std::string& what) const;

  toml::table& root_;
  std::string file_;
  const std::vector<std::string>& known_;
  std::string option_;
  std::map<std::string, std::string> set_origin_;
};

// The value a choice key names, from its enum_names.hpp table; an unknown name fails listing the
// table's ("unknown fin shape \"x\" (trapezoidal, elliptical, freeform)").
template <class E, std::size_t N>
E ParseChoice(const Reader& r, const std::string& key, const std::string& text,
              const std::array<EnumName<E>, N>& table, const std::string& what) {
  if (const auto v = ParseEnum(table, text)) return *v;
  r.Fail(key, "unknown " + what + " \"" + text + "\" (" + NameList(table) + ")");
}

template <class O>
void Reader::Read(const KeyRow<O>& row, O& owner, const std::string& key) const {
  if (row.number) {
    double& v = row.number(owner);
    v = row.Required() ? Number(key) : NumberOr(key, v);
    Check(key, v, row.limits, row.unit);
  } else if (row.optional_number) {
    std::optional<double>& v = row.optional_number(owner);
    if (const auto given = OptNumber(key)) v = given;
    if (v) Check(key, *v, row.limits, row.unit);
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
    if (auto b = OptBounds(key)) row.bounds(owner) = *b;
  }
}

}  // namespace tvc::tuner
