// The tuner's --report files: JSON documents built with nlohmann-json.
//
// Objects keep their keys in insertion order (ordered_json), so a report reads in the order it was
// built and is byte-for-byte reproducible. Numbers are written with text that reads back as the
// same double, integers (64-bit, signed or unsigned) exactly; NaN and infinities, which JSON
// cannot represent, are written as null. Strings are escaped per RFC 8259; UTF-8 passes through
// and an invalid byte becomes U+FFFD instead of an error.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace tvc::tuner {

using Json = nlohmann::ordered_json;

// The document as a report file's text: two spaces per level, ending with a newline.
std::string DumpJson(const Json& j);

// `text` as a quoted, escaped JSON string (also a valid TOML basic string).
std::string JsonQuote(std::string_view text);

// A square matrix over named rows and columns (an estimate's correlations), as
// {"names": [...], "matrix": [[...], ...]}.
Json NamedMatrixJson(const std::vector<std::string>& names,
                     const std::vector<std::vector<double>>& rows);

}  // namespace tvc::tuner
