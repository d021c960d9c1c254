// JSON and CSV writers, number formatting, atomic file writes and content hashes.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <limits>

#include "io_test_util.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/csv_writer.hpp"
#include "tvc/tuner/formats/json_writer.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ReadText;
using testing::ScratchDir;

TEST(JsonWriter, WritesObjectsInInsertionOrder) {
  Json report = Json::object();
  report["apogee_m"] = 1012.25;
  report["name"] = "L2 \"TVC\"\n";
  report["flights"] = 3;
  report["ok"] = true;
  report["missing"] = nullptr;
  report["series"] = std::vector<double>{1.5, 0.5};
  Json event = Json::object();
  event["state"] = "ASCENT";
  event["t_s"] = 0.25;
  report["events"].push_back(event);
  report["empty"] = Json::array();
  report["apogee_m"] = 1000.5;  // replacing keeps the position
  EXPECT_EQ(DumpJson(report),
            "{\n  \"apogee_m\": 1000.5,\n  \"name\": \"L2 \\\"TVC\\\"\\n\",\n  \"flights\": 3,\n"
            "  \"ok\": true,\n  \"missing\": null,\n  \"series\": [\n    1.5,\n    0.5\n  ],\n"
            "  \"events\": [\n    {\n      \"state\": \"ASCENT\",\n      \"t_s\": 0.25\n    }\n"
            "  ],\n  \"empty\": []\n}\n");
}

TEST(JsonWriter, NumbersRoundTripAndNonFiniteIsNull) {
  const double values[] = {0.1,  1.0 / 3.0,          1e-300, 6.02214076e23,
                           -0.0, 1789.3585974264706, 5e-324, 1.7976931348623157e308,
                           1.0,  0.01 * 3.0};
  for (const double v : values) {
    const std::string text = Json(v).dump();
    const double back = std::strtod(text.c_str(), nullptr);
    EXPECT_EQ(back, v) << text;
    EXPECT_EQ(std::signbit(back), std::signbit(v)) << text;
    // And through the parser, as a report's reader sees it.
    EXPECT_EQ(Json::parse(DumpJson(Json::array({v})))[0].get<double>(), v) << text;
  }
  EXPECT_EQ(Json(std::nan("")).dump(), "null");
  EXPECT_EQ(Json(std::numeric_limits<double>::infinity()).dump(), "null");
  EXPECT_EQ(Json(std::int64_t{-7}).dump(), "-7");
  // Seeds are 64-bit unsigned: the largest one is written exactly, not as a double.
  EXPECT_EQ(Json(std::numeric_limits<std::uint64_t>::max()).dump(), "18446744073709551615");
}

TEST(JsonWriter, EscapesControlCharactersAndReplacesInvalidUtf8) {
  EXPECT_EQ(JsonQuote(std::string("a\\b\t\x01", 5)), "\"a\\\\b\\t\\u0001\"");
  EXPECT_EQ(JsonQuote("\xc3\xa9"), "\"\xc3\xa9\"");  // UTF-8 passes through
  // A file name with a byte that is not UTF-8 still gives a valid document.
  EXPECT_EQ(JsonQuote("a\xff"), "\"a\xef\xbf\xbd\"");
}

TEST(CsvWriter, WritesHeaderRowsAndQuotes) {
  CsvWriter csv({"time_s", "note"}, {"# truth 1"});
  csv.Cell(0.1).Cell("a, \"b\"").EndRow();
  csv.Cell(std::nan("")).Cell("plain").EndRow();
  EXPECT_EQ(csv.str(), "# truth 1\ntime_s,note\n0.1,\"a, \"\"b\"\"\"\nnan,plain\n");
  EXPECT_EQ(csv.rows(), 2u);
  CsvWriter fixed({"x", "y"});
  fixed.set_decimals(3);
  fixed.AddRow({1.0, -2.5});
  EXPECT_EQ(fixed.str(), "x,y\n1.000,-2.500\n");
  EXPECT_THROW(fixed.AddRow({1.0}), std::logic_error);
  EXPECT_THROW(fixed.Cell(1.0).Cell(2.0).Cell(3.0), std::logic_error);
}

TEST(AtomicWrite, ReplacesTheFileAndLeavesNoTemporary) {
  ScratchDir dir;
  const auto path = dir.path() / "out.json";
  WriteFileAtomic(path, "first");
  WriteFileAtomic(path, "second");
  EXPECT_EQ(ReadText(path), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicWrite, FailureNamesThePathAndKeepsTheOldFile) {
  ScratchDir dir;
  std::string e = ErrorOf([&] { WriteFileAtomic(dir.path() / "no" / "x.h", "x"); });
  EXPECT_NE(e.find((dir.path() / "no" / "x.h").string()), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  // A directory that refuses new files: the old content survives.
  const auto locked = dir.path() / "locked";
  std::filesystem::create_directories(locked);
  WriteFileAtomic(locked / "gains.h", "old");
  ::chmod(locked.c_str(), 0555);
  if (::access(locked.c_str(), W_OK) != 0) {  // root ignores the mode; the check is moot then
    e = ErrorOf([&] { WriteFileAtomic(locked / "gains.h", "new"); });
    EXPECT_NE(e.find("gains.h: cannot create a temporary file"), std::string::npos) << e;
    EXPECT_EQ(ReadText(locked / "gains.h"), "old");
  }
  ::chmod(locked.c_str(), 0755);
  e = ErrorOf([&] { WriteFileAtomic(locked, "x"); });
  EXPECT_NE(e.find("is a directory"), std::string::npos) << e;
}

TEST(ContentHash, MatchesTheFnv1aReferenceVectors) {
  // Published FNV-1a 64 test vectors (Fowler/Noll/Vo reference code).
  EXPECT_EQ(HexHash(Fnv1a64("")), "cbf29ce484222325");
  EXPECT_EQ(HexHash(Fnv1a64("a")), "af63dc4c8601ec8c");
  EXPECT_EQ(HexHash(Fnv1a64("foobar")), "85944171f73967e8");
  EXPECT_EQ(Fnv1a64Update(Fnv1a64("foo"), "bar"), Fnv1a64("foobar"));
}

TEST(NumberText, ShortestRoundTripAndStrictParse) {
  EXPECT_EQ(FormatDouble(0.45), "0.45");
  EXPECT_EQ(FormatDouble(16.0), "16");
  EXPECT_EQ(FormatDouble(1e-5), "1e-05");
  double v = 0.0;
  EXPECT_TRUE(ParseDouble(" +1.5e3 ", v));
  EXPECT_EQ(v, 1500.0);
  EXPECT_FALSE(ParseDouble("1.5x", v));
  EXPECT_FALSE(ParseDouble("", v));
  EXPECT_TRUE(ParseDouble("NaN", v));
  EXPECT_TRUE(std::isnan(v));
}

}  // namespace
}  // namespace tvc::tuner
