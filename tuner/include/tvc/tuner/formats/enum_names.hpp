// The names the files give the enumerations of tvc/core/params.hpp: one {name, value} table per
// enumeration, the one place that spells them. The airframe reader parses with them, its
// "unknown shape ... (ogive, conical, ...)" messages and the key reference's doc strings
// (config_schema.cpp) list them, and an importer or writer can turn a value back into its name.
//
// A table's `note` is what the key reference adds in brackets after the name ("ogive (tangent)");
// empty for most.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "tvc/core/params.hpp"

namespace tvc::tuner {

template <class E>
struct EnumName {
  std::string_view name;
  E value;
  std::string_view note = "";
};

inline constexpr std::array<EnumName<NoseShape>, 8> kNoseShapeNames = {{
    {"ogive", NoseShape::kOgive, "tangent"},
    {"conical", NoseShape::kConical},
    {"parabolic", NoseShape::kParabolic, "paraboloid"},
    {"von_karman", NoseShape::kVonKarman},
    {"ellipsoid", NoseShape::kEllipsoid},
    {"power", NoseShape::kPower},
    {"parabolic_series", NoseShape::kParabolicSeries},
    {"haack", NoseShape::kHaack},
}};

inline constexpr std::array<EnumName<FinShape>, 3> kFinShapeNames = {{
    {"trapezoidal", FinShape::kTrapezoidal},
    {"elliptical", FinShape::kElliptical},
    {"freeform", FinShape::kFreeform},
}};

inline constexpr std::array<EnumName<FinCrossSection>, 3> kFinCrossSectionNames = {{
    {"square", FinCrossSection::kSquare},
    {"rounded", FinCrossSection::kRounded},
    {"airfoil", FinCrossSection::kAirfoil},
}};

// The value named `text` (exact, case-sensitive), or nullopt.
template <class E, std::size_t N>
constexpr std::optional<E> ParseEnum(const std::array<EnumName<E>, N>& table,
                                     std::string_view text) {
  for (const auto& e : table) {
    if (e.name == text) return e.value;
  }
  return std::nullopt;
}

// The name of `value`; "" for a value the table lacks.
template <class E, std::size_t N>
constexpr std::string_view NameOf(const std::array<EnumName<E>, N>& table, E value) {
  for (const auto& e : table) {
    if (e.value == value) return e.name;
  }
  return "";
}

// Every name in the table's order, ", " between: "trapezoidal, elliptical, freeform". With
// `notes`, each name followed by its note in brackets when it has one ("ogive (tangent), ...").
template <class E, std::size_t N>
std::string NameList(const std::array<EnumName<E>, N>& table, bool notes = false) {
  std::string out;
  for (const auto& e : table) {
    if (!out.empty()) out += ", ";
    out += e.name;
    if (notes && !e.note.empty()) {
      out += " (";
      out += e.note;
      out += ")";
    }
  }
  return out;
}

inline std::optional<NoseShape> ParseNoseShape(std::string_view text) {
  return ParseEnum(kNoseShapeNames, text);
}
inline std::optional<FinShape> ParseFinShape(std::string_view text) {
  return ParseEnum(kFinShapeNames, text);
}
inline std::optional<FinCrossSection> ParseFinCrossSection(std::string_view text) {
  return ParseEnum(kFinCrossSectionNames, text);
}

inline std::string_view Name(NoseShape v) { return NameOf(kNoseShapeNames, v); }
inline std::string_view Name(FinShape v) { return NameOf(kFinShapeNames, v); }
inline std::string_view Name(FinCrossSection v) { return NameOf(kFinCrossSectionNames, v); }

}  // namespace tvc::tuner
