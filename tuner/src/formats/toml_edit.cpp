#include "tvc/tuner/formats/toml_edit.hpp"

#include <toml++/toml.h>

#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "tvc/tuner/base/fs_util.hpp"

namespace tvc::tuner {

namespace {

// "a . b" -> "a.b", "\"x\"" -> "x" (simple quoted segments).
std::string NormaliseKey(std::string_view key) {
  std::string out;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    std::string_view part = Trim(
        key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (part.size() >= 2 && (part.front() == '"' || part.front() == '\'') &&
        part.back() == part.front()) {
      part = part.substr(1, part.size() - 2);
    }
    if (!out.empty()) out += '.';
    out += part;
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return out;
}

// Scans value text from `pos`: updates the open-bracket depth and returns where a comment starts
// (or the line's end). Throws on triple-quoted (multi-line) strings.
std::size_t ScanValue(std::string_view line, std::size_t pos, int& depth, const std::string& key) {
  for (std::size_t i = pos; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"' || c == '\'') {
      if (line.substr(i, 3) == std::string(3, c)) {
        throw std::runtime_error("toml edit: " + key + ": multi-line strings are not supported");
      }
      ++i;
      while (i < line.size() && line[i] != c) {
        if (c == '"' && line[i] == '\\') ++i;
        ++i;
      }
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == '#') {
      return i;
    }
  }
  return line.size();
}

// The '=' of a key/value line outside quoted keys, or npos.
std::size_t FindEquals(std::string_view line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '=') {
      return i;
    } else if (c == '#') {
      return std::string_view::npos;
    }
  }
  return std::string_view::npos;
}

struct KeyLine {
  std::size_t first = 0;  // line of the key
  std::size_t last = 0;   // line where its value ends
  std::size_t value_begin = 0;
  std::size_t value_end = 0;  // on line `last`: where the value's trailing blanks/comment begin
};

struct TableInfo {
  std::size_t header = 0;  // line of [name]; npos for the root table
  std::size_t last = 0;    // last line belonging to its last key (or the header)
  bool has_keys = false;
};

}  // namespace

std::string UpdateTomlKeys(std::string_view text,
                           const std::vector<std::pair<std::string, std::string>>& updates) {
  for (const auto& [key, value] : updates) {
    try {
      (void)toml::parse("v = " + value + "\n");
    } catch (const toml::parse_error& e) {
      std::ostringstream os;
      os << e.description();
      throw std::runtime_error("toml edit: " + key + ": '" + value + "' is not a TOML value (" +
                               os.str() + ")");
    }
  }

  const bool crlf = text.find("\r\n") != std::string_view::npos;
  const std::string eol = crlf ? "\r\n" : "\n";
  std::vector<std::string> lines;
  {
    std::size_t start = 0;
    while (start < text.size()) {
      auto end = text.find('\n', start);
      if (end == std::string_view::npos) end = text.size();
      std::string_view line = text.substr(start, end - start);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      lines.emplace_back(line);
      start = end + 1;
    }
  }
  const bool ends_with_newline = text.empty() || text.back() == '\n';

  // Index the keys and tables.
  std::map<std::string, KeyLine> keys;
  std::map<std::string, TableInfo> tables;
  std::vector<std::string> table_order;
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  tables[""] = {kNone, kNone, false};
  std::string table;
  std::size_t first_header = kNone;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view t = Trim(lines[i]);
    if (t.empty() || t.front() == '#') continue;
    if (t.front() == '[') {
      const bool array = t.starts_with("[[");
      const auto close = t.find(array ? "]]" : "]");
      if (close == std::string_view::npos) continue;  // the final parse reports it
      table = NormaliseKey(t.substr(array ? 2 : 1, close - (array ? 2 : 1)));
      if (!tables.count(table)) table_order.push_back(table);
      tables[table] = {i, i, false};
      if (first_header == kNone) first_header = i;
      continue;
    }
    const auto eq = FindEquals(lines[i]);
    if (eq == std::string_view::npos) continue;
    const std::string key = NormaliseKey(std::string_view(lines[i]).substr(0, eq));
    const std::string dotted = table.empty() ? key : table + "." + key;
    KeyLine k;
    k.first = i;
    k.value_begin = lines[i].find_first_not_of(" \t", eq + 1);
    if (k.value_begin == std::string::npos) k.value_begin = lines[i].size();
    int depth = 0;
    std::size_t end = ScanValue(lines[i], k.value_begin, depth, dotted);
    std::size_t j = i;
    while (depth > 0 && j + 1 < lines.size()) {
      ++j;
      end = ScanValue(lines[j], 0, depth, dotted);
    }
    k.last = j;
    while (end > 0 && (lines[j][end - 1] == ' ' || lines[j][end - 1] == '\t')) --end;
    k.value_end = end;
    keys[dotted] = k;
    tables[table].last = j;
    tables[table].has_keys = true;
    i = j;
  }

  // Plan the edits: replacements of line ranges and insertions after a line.
  std::map<std::size_t, std::pair<std::size_t, std::string>> replace;  // first -> {last, text}
  std::map<std::size_t, std::vector<std::string>> insert_after;        // kNone = before line 0
  std::vector<std::pair<std::string, std::vector<std::string>>> new_tables;
  for (const auto& [dotted, value] : updates) {
    if (auto it = keys.find(dotted); it != keys.end()) {
      const KeyLine& k = it->second;
      const std::string& first = lines[k.first];
      const std::string& last = lines[k.last];
      std::string suffix = last.substr(k.value_end);
      const std::size_t old_len = k.first == k.last ? k.value_end - k.value_begin : value.size();
      // Keep a trailing comment at its column when the new value leaves room.
      if (const auto hash = suffix.find('#'); hash != std::string::npos && hash > 0) {
        std::size_t gap = hash;
        if (value.size() > old_len) {
          gap = gap > value.size() - old_len ? gap - (value.size() - old_len) : 1;
          gap = std::max<std::size_t>(gap, 1);
        } else {
          gap += old_len - value.size();
        }
        suffix = std::string(gap, ' ') + suffix.substr(hash);
      }
      replace[k.first] = {k.last, first.substr(0, k.value_begin) + value + suffix};
      continue;
    }
    const auto dot = dotted.rfind('.');
    const std::string tname = dot == std::string::npos ? "" : dotted.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? dotted : dotted.substr(dot + 1);
    const std::string line = leaf + " = " + value;
    if (auto it = tables.find(tname); it != tables.end()) {
      const TableInfo& info = it->second;
      // A comment "# <key> defaults to ..." in the table described the absent key's default,
      // which no longer applies: the key takes that line's place.
      std::size_t default_comment = kNone;
      for (std::size_t i = info.header == kNone ? 0 : info.header + 1; i < lines.size(); ++i) {
        const std::string_view t = Trim(lines[i]);
        if (!t.empty() && t.front() == '[') break;
        if (t.starts_with("#") && !replace.count(i)) {
          const std::string_view c = Trim(t.substr(1));
          if (c.starts_with(leaf + " ") && c.find("default") != std::string_view::npos) {
            default_comment = i;
            break;
          }
        }
      }
      if (default_comment != kNone) {
        replace[default_comment] = {default_comment, line};
      } else if (tname.empty() && !info.has_keys) {
        // Root keys go before the first table (or at the end of a file without tables).
        const std::size_t at = first_header == kNone ? lines.size() : first_header;
        insert_after[at == 0 ? kNone : at - 1].push_back(line);
      } else {
        insert_after[info.last].push_back(line);
      }
    } else {
      bool added = false;
      for (auto& [name, body] : new_tables) {
        if (name == tname) {
          body.push_back(line);
          added = true;
        }
      }
      if (!added) new_tables.push_back({tname, {line}});
    }
  }

  std::string out;
  const auto emit = [&](const std::string& s) {
    out += s;
    out += eol;
  };
  if (auto it = insert_after.find(kNone); it != insert_after.end()) {
    for (const auto& s : it->second) emit(s);
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::size_t last = i;
    if (auto it = replace.find(i); it != replace.end()) {
      last = it->second.first;
      emit(it->second.second);
    } else {
      emit(lines[i]);
    }
    for (std::size_t j = i; j <= last; ++j) {
      if (auto it = insert_after.find(j); it != insert_after.end()) {
        for (const auto& s : it->second) emit(s);
      }
    }
    i = last;
  }
  for (const auto& [name, body] : new_tables) {
    if (!out.empty() && !out.ends_with(eol + eol)) out += eol;
    emit("[" + name + "]");
    for (const auto& s : body) emit(s);
  }
  if (!ends_with_newline && !out.empty() && new_tables.empty() && out.ends_with(eol)) {
    out.resize(out.size() - eol.size());
  }

  try {
    (void)toml::parse(out);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << e.description() << " at line " << e.source().begin.line;
    throw std::runtime_error("toml edit: the edited text does not parse: " + os.str());
  }
  return out;
}

}  // namespace tvc::tuner
