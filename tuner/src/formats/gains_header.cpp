#include "tvc/tuner/formats/gains_header.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>

#include "tvc/fw/config_table.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/base/sha256.hpp"

namespace tvc::tuner {

namespace {

constexpr std::string_view kNamespaceOpen = "namespace tvc::gains {";
constexpr std::string_view kDoublePrefix = "inline constexpr double ";
constexpr std::string_view kCharPrefix = "inline constexpr char ";
// The tuned figures a header must carry (config_table.hpp; an optional one may be left out).
struct TunedName {
  const char* name;
  bool optional;
};
#define TVC_TUNER_TUNED_NAME(member, name, label, unit, scale, lo, hi, what, optional, fallback, \
                             tuning)                                                             \
  TunedName{#name, optional},
constexpr TunedName kTunedNames[] = {TVC_FW_TUNED_FIGURES(TVC_TUNER_TUNED_NAME)};
#undef TVC_TUNER_TUNED_NAME

bool IsIdentifier(std::string_view s) {
  if (s.empty() || s.size() > 100 || std::isdigit(static_cast<unsigned char>(s.front())))
    return false;
  for (const char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

// Drops a trailing "// ..." comment outside string literals.
std::string_view StripComment(std::string_view s) {
  bool in_string = false;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    if (in_string && s[i] == '\\') {
      ++i;
    } else if (s[i] == '"') {
      in_string = !in_string;
    } else if (!in_string && s[i] == '/' && s[i + 1] == '/') {
      return Trim(s.substr(0, i));
    }
  }
  return s;
}

std::string Escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The values of `double kName[] = {a, b, ...};` from `first` (the text after '=') and, while the
// closing "};" is not reached, the following lines (next_line). Trailing "// ..." comments are
// dropped, a trailing comma before '}' is allowed; errors name the line they are on.
template <class Fail, class NextLine>
std::vector<double> ParseArray(std::string_view first, const std::string& name,
                               std::size_t& line_no, const Fail& fail, const NextLine& next_line) {
  if (first.empty() || first.front() != '{') fail(line_no, name + ": expected '{' after '='");
  std::vector<double> values;
  const std::size_t first_line = line_no;
  bool want_value = true;  // after '{' or ','
  std::string_view piece = StripComment(first.substr(1));
  for (;;) {
    std::size_t i = 0;
    while (i < piece.size()) {
      const char c = piece[i];
      if (c == ' ' || c == '\t') {
        ++i;
      } else if (c == '}') {
        if (values.empty()) fail(line_no, name + ": an array needs at least one value");
        if (Trim(piece.substr(i + 1)) != ";") {
          fail(line_no, name + ": expected '};' after the values");
        }
        return values;
      } else if (!want_value) {
        if (c != ',') fail(line_no, name + ": expected ',' or '}' after a value");
        want_value = true;
        ++i;
      } else {
        if (c == ',') fail(line_no, name + ": a missing value before ','");
        const std::size_t e = piece.find_first_of(" \t,}", i);
        const std::string_view token = piece.substr(i, e == std::string_view::npos ? e : e - i);
        double v = 0.0;
        if (!ParseDouble(token, v)) {
          fail(line_no, name + ": not a number: '" + Excerpt(token) + "'");
        }
        if (!std::isfinite(v)) {
          fail(line_no, name + ": " + Excerpt(token) + " is not a finite number");
        }
        values.push_back(v);
        want_value = false;
        i += token.size();
      }
    }
    std::string_view line;
    do {
      if (!next_line(line)) fail(first_line, name + ": the array is not closed with '};'");
    } while (line.starts_with("//"));
    piece = StripComment(line);
  }
}

std::string NumberText(double v) {
  std::string s = FormatDouble(v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string GainsHeaderHash(std::string_view file_bytes) {
  return Sha256Hex(file_bytes).substr(0, kGainsHashDigits);
}

std::string GainsHeader::Where(std::string_view name) const {
  std::string where = source.empty() ? std::string("gains header") : source;
  for (const auto& [k, line] : lines) {
    if (k == name) {
      where += ':';
      where += std::to_string(line);
      break;
    }
  }
  where += ": ";
  where.append(name);
  return where;
}

double GainsHeader::Number(std::string_view name) const {
  for (const auto& [k, v] : numbers) {
    if (k == name) return v;
  }
  throw std::runtime_error((source.empty() ? std::string("gains header") : source) + ": missing " +
                           std::string(name));
}

const std::string& GainsHeader::String(std::string_view name) const {
  for (const auto& [k, v] : strings) {
    if (k == name) return v;
  }
  throw std::runtime_error((source.empty() ? std::string("gains header") : source) + ": missing " +
                           std::string(name));
}

const std::vector<double>& GainsHeader::Array(std::string_view name) const {
  for (const auto& [k, v] : arrays) {
    if (k == name) return v;
  }
  throw std::runtime_error((source.empty() ? std::string("gains header") : source) + ": missing " +
                           std::string(name));
}

bool GainsHeader::HasArray(std::string_view name) const {
  for (const auto& [k, v] : arrays) {
    if (k == name) return true;
  }
  return false;
}

void GainsHeader::SetArray(std::string_view name, std::vector<double> values) {
  for (auto& [k, v] : arrays) {
    if (k == name) {
      v = std::move(values);
      return;
    }
  }
  arrays.emplace_back(std::string(name), std::move(values));
}

bool GainsHeader::HasNumber(std::string_view name) const {
  for (const auto& [k, v] : numbers) {
    if (k == name) return true;
  }
  return false;
}

void GainsHeader::SetNumber(std::string_view name, double value) {
  for (auto& [k, v] : numbers) {
    if (k == name) {
      v = value;
      return;
    }
  }
  numbers.emplace_back(std::string(name), value);
}

void GainsHeader::SetString(std::string_view name, std::string_view value) {
  for (auto& [k, v] : strings) {
    if (k == name) {
      v = std::string(value);
      return;
    }
  }
  strings.emplace_back(std::string(name), std::string(value));
}

GainsHeader ParseGainsHeader(std::string_view text, std::string_view source_view) {
  GainsHeader h;
  h.source = std::string(source_view);
  h.file_hash = GainsHeaderHash(text);
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::runtime_error(h.source + ":" + std::to_string(line) + ": " + what);
  };
  bool pragma = false;
  enum { kBefore, kInside, kAfter } where = kBefore;
  std::size_t line_no = 0;
  std::size_t start = 0;
  const auto seen = [&](std::string_view name) {
    for (const auto& [k, v] : h.numbers) {
      if (k == name) return true;
    }
    for (const auto& [k, v] : h.strings) {
      if (k == name) return true;
    }
    for (const auto& [k, v] : h.arrays) {
      if (k == name) return true;
    }
    return false;
  };
  // The next line of the text, trimmed; false at the end.
  const auto next_line = [&](std::string_view& line) {
    if (start >= text.size()) return false;
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    line = Trim(text.substr(start, end - start));
    start = end + 1;
    ++line_no;
    return true;
  };
  std::string_view line;
  while (next_line(line)) {
    if (line.empty()) continue;
    if (line.starts_with("//")) {
      if (line == kGainsBanner) continue;
      std::string_view body = line.substr(2);
      if (!body.empty() && body.front() == ' ') body.remove_prefix(1);
      h.comment_lines.emplace_back(body);
      continue;
    }
    if (line == "#pragma once") {
      pragma = true;
      continue;
    }
    if (line == kNamespaceOpen || line == "namespace tvc::gains{") {
      if (where != kBefore) fail(line_no, "a second 'namespace tvc::gains {'");
      where = kInside;
      continue;
    }
    const std::string_view code = StripComment(line);
    if (code == "}") {
      if (where != kInside) fail(line_no, "'}' without 'namespace tvc::gains {'");
      where = kAfter;
      continue;
    }
    const bool is_double = code.starts_with(kDoublePrefix);
    const bool is_char = code.starts_with(kCharPrefix);
    if (!is_double && !is_char) fail(line_no, "cannot parse: " + Excerpt(line));
    if (where != kInside) fail(line_no, "value outside 'namespace tvc::gains { ... }'");
    if (is_double) {
      const std::string_view decl = code.substr(kDoublePrefix.size());
      const auto eq = decl.find('=');
      const std::string_view lhs = Trim(decl.substr(0, eq));
      if (eq != std::string_view::npos && lhs.ends_with("[]")) {
        const std::string name(Trim(lhs.substr(0, lhs.size() - 2)));
        if (!IsIdentifier(name)) fail(line_no, "not a C++ name: '" + Excerpt(name) + "'");
        if (seen(name)) fail(line_no, name + " defined twice");
        h.lines.emplace_back(name, line_no);
        h.arrays.emplace_back(
            name, ParseArray(Trim(decl.substr(eq + 1)), name, line_no, fail, next_line));
        continue;
      }
    }
    if (code.back() != ';') fail(line_no, "missing ';': " + Excerpt(line));
    std::string_view rest = code.substr(is_double ? kDoublePrefix.size() : kCharPrefix.size());
    rest.remove_suffix(1);
    const auto eq = rest.find('=');
    if (eq == std::string_view::npos) fail(line_no, "missing '=': " + Excerpt(line));
    std::string_view name = Trim(rest.substr(0, eq));
    const std::string_view value = Trim(rest.substr(eq + 1));
    if (is_char) {
      if (!name.ends_with("[]")) fail(line_no, "a char constant must be an array 'kName[]'");
      name = Trim(name.substr(0, name.size() - 2));
    }
    if (!IsIdentifier(name)) fail(line_no, "not a C++ name: '" + Excerpt(name) + "'");
    if (seen(name)) fail(line_no, std::string(name) + " defined twice");
    h.lines.emplace_back(std::string(name), line_no);
    if (is_double) {
      double v = 0.0;
      if (!ParseDouble(value, v)) {
        fail(line_no, std::string(name) + ": not a number: '" + Excerpt(value) + "'");
      }
      if (!std::isfinite(v)) {
        fail(line_no, std::string(name) + ": " + Excerpt(value) + " is not a finite number");
      }
      h.numbers.emplace_back(std::string(name), v);
    } else {
      if (value.size() < 2 || value.front() != '"' || value.back() != '"') {
        fail(line_no, std::string(name) + ": expected a string literal \"...\"");
      }
      std::string s;
      for (std::size_t i = 1; i + 1 < value.size(); ++i) {
        char c = value[i];
        if (c == '"') fail(line_no, std::string(name) + ": unescaped '\"' in the string");
        if (c == '\\') {
          if (i + 2 >= value.size()) fail(line_no, std::string(name) + ": dangling '\\'");
          const char e = value[++i];
          if (e == 'n') {
            c = '\n';
          } else if (e == 't') {
            c = '\t';
          } else if (e == '"' || e == '\\') {
            c = e;
          } else {
            fail(line_no, std::string(name) + ": unsupported escape '\\" + std::string(1, e) + "'");
          }
        }
        s += c;
      }
      h.strings.emplace_back(std::string(name), std::move(s));
    }
  }
  if (!pragma) fail(line_no, "missing '#pragma once'");
  if (where == kBefore) fail(line_no, "missing 'namespace tvc::gains {'");
  if (where == kInside) fail(line_no, "namespace tvc::gains is not closed with '}'");
  for (const TunedName& t : kTunedNames) {
    if (!t.optional && !h.HasNumber(t.name))
      throw std::runtime_error(h.source + ": missing " + t.name);
  }
  return h;
}

GainsHeader ReadGainsHeader(const std::filesystem::path& path) {
  return ParseGainsHeader(ReadFile(path, kMaxConfigBytes, "a gains header"), path.string());
}

std::string FormatGainsHeader(const GainsHeader& header) {
  std::string out(kGainsBanner);
  out += '\n';
  for (const auto& c : header.comment_lines) {
    if (c.find_first_of("\r\n") != std::string::npos) {
      throw std::runtime_error("gains header: a comment line holds a line break: " + c);
    }
    out += c.empty() ? std::string("//") : "// " + c;
    out += '\n';
  }
  out += "#pragma once\n\n";
  out += kNamespaceOpen;
  out += "\n\n";
  for (const auto& [name, value] : header.numbers) {
    if (!IsIdentifier(name)) throw std::runtime_error("gains header: not a C++ name: " + name);
    if (!std::isfinite(value)) {
      throw std::runtime_error("gains header: " + name + " is not finite (" + FormatDouble(value) +
                               ")");
    }
    out += kDoublePrefix;
    out += name + " = " + NumberText(value) + ";\n";
  }
  for (const auto& [name, values] : header.arrays) {
    if (!IsIdentifier(name)) throw std::runtime_error("gains header: not a C++ name: " + name);
    if (values.empty()) throw std::runtime_error("gains header: " + name + " is an empty array");
    // Wrapped at 100 columns, continuation lines indented by four spaces.
    constexpr std::size_t kColumns = 100;
    std::string row = std::string(kDoublePrefix) + name + "[] = {";
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) {
        throw std::runtime_error("gains header: " + name + "[" + std::to_string(i) +
                                 "] is not finite (" + FormatDouble(values[i]) + ")");
      }
      const std::string item = NumberText(values[i]) + (i + 1 < values.size() ? "," : "};");
      const bool opening = row.back() == '{';
      if (!opening && row.size() + 1 + item.size() > kColumns) {
        out += row + '\n';
        row = "    " + item;
      } else {
        row += (opening ? "" : " ") + item;
      }
    }
    out += row + '\n';
  }
  if (!header.strings.empty()) out += '\n';
  for (const auto& [name, value] : header.strings) {
    if (!IsIdentifier(name)) throw std::runtime_error("gains header: not a C++ name: " + name);
    out += kCharPrefix;
    out += name + "[] = \"" + Escape(value) + "\";\n";
  }
  out += "\n}  // namespace tvc::gains\n";
  return out;
}

}  // namespace tvc::tuner
