// The {name, value} tables of enum_names.hpp: every value has one name, every name parses back
// to its value, the reader accepts each name and its messages and the key reference list them.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "io_test_util.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/config_schema.hpp"
#include "tvc/tuner/formats/enum_names.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;

const std::filesystem::path kDefaultAirframe =
    std::filesystem::path(TVC_DATA_DIR) / "airframes" / "default.toml";

// Names unique and non-empty, values unique, each round trip exact, `count` values in all (the
// enumeration's enumerators are 0 .. count - 1).
template <class E, std::size_t N>
void ExpectRoundTrip(const std::array<EnumName<E>, N>& table, int count) {
  ASSERT_EQ(static_cast<int>(N), count);
  std::set<std::string_view> names;
  std::set<int> values;
  for (const auto& e : table) {
    EXPECT_FALSE(e.name.empty());
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_TRUE(values.insert(static_cast<int>(e.value)).second) << e.name;
    EXPECT_EQ(NameOf(table, e.value), e.name);
    ASSERT_TRUE(ParseEnum(table, e.name)) << e.name;
    EXPECT_EQ(*ParseEnum(table, e.name), e.value) << e.name;
  }
  for (int v = 0; v < count; ++v) EXPECT_FALSE(NameOf(table, static_cast<E>(v)).empty()) << v;
  EXPECT_FALSE(ParseEnum(table, ""));
  EXPECT_FALSE(ParseEnum(table, std::string(table[0].name) + "x"));
}

TEST(EnumNames, EveryValueHasOneNameThatParsesBack) {
  ExpectRoundTrip(kNoseShapeNames, static_cast<int>(NoseShape::kHaack) + 1);
  ExpectRoundTrip(kFinShapeNames, static_cast<int>(FinShape::kFreeform) + 1);
  ExpectRoundTrip(kFinCrossSectionNames, static_cast<int>(FinCrossSection::kAirfoil) + 1);
  EXPECT_EQ(ParseNoseShape("von_karman"), NoseShape::kVonKarman);
  EXPECT_EQ(ParseFinShape("elliptical"), FinShape::kElliptical);
  EXPECT_EQ(ParseFinCrossSection("airfoil"), FinCrossSection::kAirfoil);
  EXPECT_EQ(Name(NoseShape::kParabolicSeries), "parabolic_series");
  EXPECT_EQ(Name(FinShape::kFreeform), "freeform");
  EXPECT_EQ(Name(FinCrossSection::kSquare), "square");
  EXPECT_FALSE(ParseNoseShape("Ogive"));  // case-sensitive, as the files are
}

TEST(EnumNames, ListsInTableOrderWithNotesOnRequest) {
  EXPECT_EQ(NameList(kFinShapeNames), "trapezoidal, elliptical, freeform");
  EXPECT_EQ(NameList(kFinCrossSectionNames), "square, rounded, airfoil");
  EXPECT_EQ(NameList(kNoseShapeNames),
            "ogive, conical, parabolic, von_karman, ellipsoid, power, parabolic_series, haack");
  EXPECT_EQ(NameList(kNoseShapeNames, true),
            "ogive (tangent), conical, parabolic (paraboloid), von_karman, ellipsoid, power, "
            "parabolic_series, haack");
}

TEST(EnumNames, TheReaderAcceptsEveryNameAndListsThemWhenOneIsWrong) {
  for (const auto& e : kNoseShapeNames) {
    EXPECT_EQ(LoadAirframe(kDefaultAirframe, {"nose.shape=" + std::string(e.name)}).nose.shape,
              e.value);
  }
  for (const auto& e : kFinCrossSectionNames) {
    const Airframe a =
        LoadAirframe(kDefaultAirframe, {"fins.cross_section=" + std::string(e.name)});
    EXPECT_EQ(a.fin_sets[0].cross_section, e.value);
  }
  EXPECT_EQ(LoadAirframe(kDefaultAirframe, {"fins.shape=elliptical"}).fin_sets[0].shape,
            FinShape::kElliptical);
  // The message lists the table: "unknown shape \"spiky\" (ogive, conical, ...)".
  const auto listed = [](const std::string& message, const std::string& names) {
    std::string bracketed = "(";
    bracketed += names;
    bracketed += ")";
    return message.find(bracketed) != std::string::npos;
  };
  const std::string nose = ErrorOf([] { LoadAirframe(kDefaultAirframe, {"nose.shape=spiky"}); });
  EXPECT_NE(nose.find("nose.shape: unknown shape \"spiky\""), std::string::npos) << nose;
  EXPECT_TRUE(listed(nose, NameList(kNoseShapeNames))) << nose;
  const std::string fin = ErrorOf([] { LoadAirframe(kDefaultAirframe, {"fins.shape=delta"}); });
  EXPECT_NE(fin.find("fins.shape: unknown fin shape \"delta\""), std::string::npos) << fin;
  EXPECT_TRUE(listed(fin, NameList(kFinShapeNames))) << fin;
  const std::string cs =
      ErrorOf([] { LoadAirframe(kDefaultAirframe, {"fins.cross_section=wedge"}); });
  EXPECT_NE(cs.find("fins.cross_section: unknown cross-section \"wedge\""), std::string::npos)
      << cs;
  EXPECT_TRUE(listed(cs, NameList(kFinCrossSectionNames))) << cs;
}

TEST(EnumNames, TheKeyReferenceListsTheNamesAndTheDefaults) {
  const std::string md = KeysMarkdown("airframe");
  EXPECT_NE(
      md.find("| `nose.shape` | text | ogive |  |  | " + NameList(kNoseShapeNames, true) + " |"),
      std::string::npos);
  EXPECT_NE(
      md.find("| `fins.shape` | text | trapezoidal |  |  | " + NameList(kFinShapeNames) + " |"),
      std::string::npos);
  EXPECT_NE(md.find("| `fins.cross_section` | text | rounded |  |  | " +
                    NameList(kFinCrossSectionNames) + ": for the drag estimate |"),
            std::string::npos);
}

}  // namespace
}  // namespace tvc::tuner
