// tvc-tune preflight (cli/preflight.hpp): the header's hash from the tuner to the image, the Intel
// HEX reader, and every NO-GO reason triggered on purpose, with the GO path on the corpus.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "tvc/fw/config.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/base/sha256.hpp"
#include "tvc/tuner/cli/preflight.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"
#include "tvc/tuner/formats/intel_hex.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ScratchDir;

const std::filesystem::path kRoot(TVC_SOURCE_DIR);

std::string Data(const std::string& rel) { return (kRoot / "data" / rel).string(); }

// FIPS 180-4's examples (one block, two blocks: the length no longer fits the first) and the
// empty message.
TEST(Sha256, KnownDigests) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// The host build hashes the header it compiles with CMake's file(SHA256) (firmware/
// gains_hash.cmake); the tuner's reading of the same file gives the same hash, and the
// configuration it makes from it carries it as the firmware's does.
TEST(HeaderHash, TheFirmwareBuildAndTheTunerHashTheHeaderAlike) {
  const std::string path = ReferenceGainsHeaderPath();
  const std::string hash = GainsHeaderHash(ReadFile(path));
  ASSERT_EQ(hash.size(), kGainsHashDigits);
  EXPECT_EQ(std::string(fw::DefaultConfig().header_hash), hash);
  EXPECT_EQ(std::string(fw::kGainsHeaderTag), std::string(kGainsHashTag) + hash);
  EXPECT_EQ(std::string(ConfigFromHeader(ReadGainsHeader(path)).header_hash), hash);
  // Any byte changes it, a comment's too; a header made in memory has none.
  std::string text = ReadFile(path);
  EXPECT_NE(GainsHeaderHash(text + "// x\n"), hash);
  EXPECT_EQ(ParseGainsHeader(text, "t.h").file_hash, hash);
  EXPECT_EQ(std::string(ConfigForAirframe(LoadAirframe(Data("airframes/default.toml")),
                                          GainsFromHeader(ReadGainsHeader(path)))
                            .header_hash),
            "");
}

// The verdict a tuning run records: "validated", or "forced: <why>" when --force wrote it; a
// header without one (written by hand, or before it was recorded) still reads.
TEST(HeaderHash, TheHeaderRecordsTheTuningVerdict) {
  const Airframe a = LoadAirframe(Data("airframes/default.toml"));
  const Gains g = GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath()));
  Provenance p;
  p.verdict = std::string(kVerdictForcedPrefix) + "the run was interrupted";
  const GainsHeader forced = ParseGainsHeader(FormatGainsHeader(MakeGainsHeader(a, g, p)), "f.h");
  EXPECT_EQ(forced.String("kProvenanceVerdict"), "forced: the run was interrupted");
  EXPECT_NE(std::find(forced.comment_lines.begin(), forced.comment_lines.end(),
                      "verdict: forced: the run was interrupted"),
            forced.comment_lines.end());
  EXPECT_FALSE(MakeGainsHeader(a, g, {}).strings.empty());
  for (const auto& [name, value] : MakeGainsHeader(a, g, {}).strings)
    EXPECT_NE(name, "kProvenanceVerdict");
  EXPECT_EQ(ReadGainsHeader(Data("examples/default_gains.h")).String("kProvenanceVerdict"),
            kVerdictValidated);
  EXPECT_EQ(ReadGainsHeader(Data("examples/finless_F39T_reference.h"))
                .String("kProvenanceVerdict")
                .rfind(kVerdictForcedPrefix, 0),
            0u);
}

// One Intel HEX record line.
std::string Record(std::uint16_t offset, int type, const std::string& data) {
  std::string line = fmt::format(":{:02X}{:04X}{:02X}", data.size(), offset, type);
  unsigned sum = static_cast<unsigned>(data.size()) + (offset >> 8) + (offset & 0xff) +
                 static_cast<unsigned>(type);
  for (const char c : data) {
    line += fmt::format("{:02X}", static_cast<unsigned char>(c));
    sum += static_cast<unsigned char>(c);
  }
  return line + fmt::format("{:02X}\r\n", (256 - sum % 256) % 256);
}

// Intel HEX records of `bytes` at `address`: an extended linear address record, data records of
// at most `per_record` bytes, the end-of-file record.
std::string IntelHex(std::uint32_t address, const std::string& bytes, std::size_t per_record) {
  std::string upper;
  upper += static_cast<char>(address >> 24);
  upper += static_cast<char>((address >> 16) & 0xff);
  std::string out = Record(0, 4, upper);
  for (std::size_t i = 0; i < bytes.size(); i += per_record)
    out +=
        Record(static_cast<std::uint16_t>((address & 0xffff) + i), 0, bytes.substr(i, per_record));
  return out + Record(0, 1, "");
}

TEST(IntelHex, TheTagIsFoundAcrossRecords) {
  const std::string hash = "0123456789abcdef";
  const std::string bytes = std::string(37, '\x7f') + std::string(kGainsHashTag) + hash +
                            std::string(1, '\0') + std::string(20, 'x');
  // 16 bytes a record: the tag and its hash straddle records.
  const HexImage image = ParseIntelHex(IntelHex(0x60001000, bytes, 16), "t.hex");
  ASSERT_EQ(image.runs.size(), 1u);
  EXPECT_EQ(image.runs[0].address, 0x60001000u);
  EXPECT_EQ(image.runs[0].bytes, bytes);
  EXPECT_EQ(FindGainsHashTags(image), std::vector<std::string>{hash});
  // No tag, or a tag without 16 hex digits after it: none found.
  EXPECT_TRUE(
      FindGainsHashTags(ParseIntelHex(IntelHex(0, std::string(100, 'a'), 16), "t")).empty());
  EXPECT_TRUE(FindGainsHashTags(ParseIntelHex(IntelHex(0, "TVCHDR:0123XYZ", 16), "t")).empty());
}

TEST(IntelHex, MalformedImagesAreRefusedWithTheLine) {
  const std::string good = IntelHex(0, "hello world", 4);
  std::string bad = good;
  bad[bad.find("\r\n:") + 11] ^= 1;  // '6' -> '7' in the first data byte of the second record
  EXPECT_NE(ErrorOf([&] { ParseIntelHex(bad, "t.hex"); }).find("t.hex:2: checksum mismatch"),
            std::string::npos);
  const std::string cut = good.substr(0, good.rfind(':'));
  EXPECT_NE(ErrorOf([&] { ParseIntelHex(cut, "t.hex"); }).find("no end-of-file record"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseIntelHex("garbage\n", "t.hex"); }).find("t.hex:1: not an Intel"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ParseIntelHex(good + Record(0, 0, "x"), "t.hex");
            }).find("t.hex:6: a record after the end-of-file record"),
            std::string::npos);
  const std::string overlap = Record(0, 0, "abcd") + Record(2, 0, "xy") + Record(0, 1, "");
  EXPECT_NE(ErrorOf([&] { ParseIntelHex(overlap, "t.hex"); }).find("two records write the byte"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ParseIntelHex(Record(0, 7, "") + Record(0, 1, ""), "t.hex");
            }).find("t.hex:1: unknown record type 7"),
            std::string::npos);
}

// Inputs of a preflight on `airframe` (under data/) with `header`; 4 flights per robustness row
// (the rows fly the same flights with both headers, and the headers checked here differ from
// their start by far more than the tolerance, docs/CORPUS.md).
PreflightInputs Inputs(const std::string& airframe, const std::string& header) {
  WorldArgs w;
  w.airframe = Data(airframe);
  PreflightInputs in;
  in.world = LoadWorld(w);
  in.gains_path = header;
  in.flights = 4;
  in.sil = MakeSilOptions(w, StopAt::kApogee);
  return in;
}

// A robustness report of `in`'s header and world whose one row is better than the start, so a
// test of another line flies no rows.
std::string QuietReport(const ScratchDir& dir, const PreflightInputs& in) {
  Json j = Json::object();
  j["command"] = "robustness";
  j["gains_header_hash"] = GainsHeaderHash(ReadFile(in.gains_path));
  j["airframe_hash"] = in.world.airframe.content_hash;
  j["scenario_hash"] = in.world.scenario.content_hash;
  Json row = Json::object();
  row["group"] = "none";
  row["change"] = "nominal hardware";
  row["gains"] = Json{{"failures", 0}};
  row["against"] = Json{{"failures", 0}};
  row["difference_percent"] = -10.0;
  j["rows"] = Json::array({row});
  return dir.Write("quiet.json", DumpJson(j)).string();
}

const PreflightCheck& Check(const PreflightResult& r, const std::string& name) {
  for (const PreflightCheck& c : r.checks)
    if (c.name == name) return c;
  static const PreflightCheck none{"missing", CheckStatus::kFail, "no such check", {}, ""};
  ADD_FAILURE() << "no check " << name;
  return none;
}

// The tag of `hash` in an image of the Teensy's flash.
std::string ImageOf(const std::string& hash) {
  return IntelHex(
      0x60000000,
      std::string(300, '\x11') + std::string(kGainsHashTag) + hash + std::string(1, '\0'), 32);
}

// Every committed corpus header is GO on its own airframe (the image check only warns without
// an image); the roll rows may warn, never fail, since the default scenario draws no roll.
TEST(Preflight, EveryCorpusHeaderIsGoOnItsAirframe) {
  const std::string corpus = ReadFile(Data("corpus.txt"));
  int airframes = 0;
  for (std::size_t start = 0; start < corpus.size();) {
    std::size_t end = corpus.find('\n', start);
    if (end == std::string::npos) end = corpus.size();
    const std::string line(Trim(std::string_view(corpus).substr(start, end - start)));
    start = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const std::string airframe = line.substr(0, line.find(' '));
    const std::string header(Trim(line.substr(line.find(' '))));
    SCOPED_TRACE(airframe);
    const PreflightResult r = Preflight(Inputs(airframe, Data(header)));
    EXPECT_TRUE(r.go());
    for (const PreflightCheck& c : r.checks) {
      const bool may_warn = c.name == "image" || c.name == "robustness";
      EXPECT_TRUE(c.status == CheckStatus::kPass || (may_warn && c.status == CheckStatus::kWarn))
          << c.name << ": " << c.summary;
    }
    EXPECT_EQ(Check(r, "image").status, CheckStatus::kWarn);
    ++airframes;
  }
  EXPECT_EQ(airframes, 6);
}

// The image built from exactly the header checked passes; one from another header, one without
// the tag and one that is not an image do not, and say how to rebuild.
TEST(Preflight, AnImageFromAnotherHeaderIsNoGo) {
  ScratchDir dir;
  const std::string header = Data("examples/default_gains.h");
  PreflightInputs in = Inputs("airframes/default.toml", header);
  in.robustness_report = QuietReport(dir, in);
  const std::string hash = GainsHeaderHash(ReadFile(header));
  in.image = dir.Write("same.hex", ImageOf(hash)).string();
  const PreflightResult same = Preflight(in);
  EXPECT_EQ(Check(same, "image").status, CheckStatus::kPass);
  EXPECT_TRUE(same.go());
  EXPECT_EQ(same.header_hash, hash);

  const std::string other = GainsHeaderHash(ReadFile(ReferenceGainsHeaderPath()));
  in.image = dir.Write("other.hex", ImageOf(other)).string();
  const PreflightResult r = Preflight(in);
  EXPECT_FALSE(r.go());
  const PreflightCheck& c = Check(r, "image");
  EXPECT_EQ(c.status, CheckStatus::kFail);
  EXPECT_NE(c.summary.find("built from another header (hash " + other + ")"), std::string::npos)
      << c.summary;
  EXPECT_NE(c.fix.find("teensy_build.sh"), std::string::npos);
  for (const PreflightCheck& k : r.checks) {
    if (k.name != "image") {
      EXPECT_NE(k.status, CheckStatus::kFail) << k.name;
    }
  }

  in.image = dir.Write("untagged.hex", IntelHex(0x60000000, std::string(500, 'z'), 32)).string();
  EXPECT_NE(Check(Preflight(in), "image").summary.find("carries no header hash"),
            std::string::npos);
  in.image = dir.Write("text.hex", "not a hex file\n").string();
  EXPECT_NE(Check(Preflight(in), "image").summary.find("not an Intel HEX record"),
            std::string::npos);
  in.image = (dir.path() / "missing.hex").string();
  EXPECT_NE(ErrorOf([&] { Preflight(in); }).find("no such image"), std::string::npos);
}

// A header written with --force after the tuner refused it (the hand-chosen gains on the finless
// example miss its margins: finless_F39T_reference.h) is NO-GO on the verdict and the margins.
TEST(Preflight, AForcedHeaderIsNoGo) {
  PreflightInputs in =
      Inputs("airframes/finless_F39T.toml", Data("examples/finless_F39T_reference.h"));
  in.flights = 2;
  const PreflightResult r = Preflight(in);
  EXPECT_FALSE(r.go());
  const PreflightCheck& v = Check(r, "verdict");
  EXPECT_EQ(v.status, CheckStatus::kFail);
  EXPECT_NE(v.summary.find("written with --force"), std::string::npos) << v.summary;
  EXPECT_NE(v.fix.find("tvc-tune --airframe"), std::string::npos) << v.fix;
  EXPECT_EQ(Check(r, "margins").status, CheckStatus::kFail);
  EXPECT_EQ(Check(r, "provenance").status, CheckStatus::kPass);  // made for this airframe
  // And the hand-chosen header itself records no verdict and no provenance at all.
  ScratchDir dir;
  PreflightInputs hand_in = Inputs("airframes/default.toml", ReferenceGainsHeaderPath());
  hand_in.robustness_report = QuietReport(dir, hand_in);
  const PreflightResult hand = Preflight(hand_in);
  EXPECT_EQ(Check(hand, "verdict").status, CheckStatus::kFail);
  EXPECT_NE(Check(hand, "verdict").summary.find("records no tuning verdict"), std::string::npos);
  EXPECT_EQ(Check(hand, "provenance").status, CheckStatus::kFail);
}

// Another airframe's header (the default rocket's on the heavy K rocket) is NO-GO on its
// provenance, naming the hash and the figures that differ.
TEST(Preflight, AnotherAirframesHeaderIsNoGo) {
  ScratchDir dir;
  PreflightInputs in = Inputs("airframes/heavy_K.toml", Data("examples/default_gains.h"));
  in.robustness_report = QuietReport(dir, in);
  const PreflightResult r = Preflight(in);
  EXPECT_FALSE(r.go());
  const PreflightCheck& p = Check(r, "provenance");
  EXPECT_EQ(p.status, CheckStatus::kFail);
  ASSERT_FALSE(p.details.empty());
  EXPECT_NE(p.details[0].find("tuned for another airframe or motor"), std::string::npos)
      << p.details[0];
  EXPECT_NE(p.fix.find("heavy_K.toml"), std::string::npos) << p.fix;
  // And on another scenario.
  PreflightInputs crosswind = Inputs("airframes/default.toml", Data("examples/default_gains.h"));
  WorldArgs w;
  w.scenario = Data("scenarios/crosswind.toml");
  crosswind.world = LoadWorld(w);
  crosswind.robustness_report = QuietReport(dir, crosswind);
  const PreflightResult rc = Preflight(crosswind);
  const PreflightCheck& s = Check(rc, "provenance");
  EXPECT_EQ(s.status, CheckStatus::kFail);
  EXPECT_NE(s.details[0].find("tuned on another scenario"), std::string::npos);
}

// The default rocket without its fins cannot be held in the scenario's wind (docs/EXAMPLES.md:
// full gimbal holds 1.7 deg of angle of attack at max q where the strongest steady wind makes
// 4.8 deg, 8.6 m/s at 463 m): NO-GO on the authority whatever the header, and the sum is the
// ratio of the sines. The finless F39T rocket, sized for its gimbal, holds 3.9 times the wind.
TEST(Preflight, AnAirframeWithoutAuthorityIsNoGo) {
  ScratchDir dir;
  PreflightInputs in = Inputs("airframes/finless.toml", Data("examples/default_gains.h"));
  in.robustness_report = QuietReport(dir, in);
  const PreflightResult r = Preflight(in);
  EXPECT_FALSE(r.go());
  const PreflightCheck& a = Check(r, "authority");
  EXPECT_EQ(a.status, CheckStatus::kFail);
  EXPECT_NE(a.summary.find("cannot hold"), std::string::npos) << a.summary;
  ASSERT_EQ(a.details.size(), 3u);  // rail exit, max q, burnout
  EXPECT_NE(a.details[1].find("max_q"), std::string::npos);
  EXPECT_NE(a.details[1].find("holds 1.7 deg"), std::string::npos) << a.details[1];
  EXPECT_NE(a.details[1].find("angle of attack 4.8 deg"), std::string::npos) << a.details[1];
  EXPECT_NE(a.fix.find("gimbal.max_angle_deg"), std::string::npos);

  PreflightInputs sized =
      Inputs("airframes/finless_F39T.toml", Data("examples/finless_F39T_gains.h"));
  sized.robustness_report = QuietReport(dir, sized);
  const PreflightResult rs = Preflight(sized);
  const PreflightCheck& held = Check(rs, "authority");
  EXPECT_EQ(held.status, CheckStatus::kPass);
  EXPECT_NE(held.summary.find("3.9"), std::string::npos) << held.summary;
}

// The sweep's report is read instead of flying: it must be this header's (by hash), and a row
// worse than the start beyond the tolerance fails, a roll row only warns on a scenario without
// roll.
TEST(Preflight, TheRobustnessReportIsJudgedRowByRow) {
  ScratchDir dir;
  const std::string header = Data("examples/default_gains.h");
  PreflightInputs in = Inputs("airframes/default.toml", header);
  const auto report = [&](const std::string& hash, double servo_diff, double roll_diff) {
    Json j = Json::object();
    j["command"] = "robustness";
    j["against_header"] = "reference.h";
    j["flights"] = 200;
    j["seed"] = 77;
    j["gains_header_hash"] = hash;
    j["airframe_hash"] = in.world.airframe.content_hash;
    j["scenario_hash"] = in.world.scenario.content_hash;
    Json rows = Json::array();
    const auto row = [&](const char* group, bool roll, double diff) {
      Json r = Json::object();
      r["group"] = group;
      r["change"] = "x2";
      r["roll"] = roll;
      r["gains"] = Json{{"failures", 0}};
      r["against"] = Json{{"failures", 0}};
      r["difference_percent"] = diff;
      rows.push_back(r);
    };
    row("servo rate", false, servo_diff);
    row("roll rate", true, roll_diff);
    j["rows"] = rows;
    return dir.Write("r.json", DumpJson(j)).string();
  };
  const std::string hash = GainsHeaderHash(ReadFile(header));
  in.robustness_report = report(hash, -20.0, -10.0);
  EXPECT_EQ(Check(Preflight(in), "robustness").status, CheckStatus::kPass);
  in.robustness_report = report(hash, -20.0, 50.0);
  const PreflightResult warned = Preflight(in);
  EXPECT_EQ(Check(warned, "robustness").status, CheckStatus::kWarn);
  EXPECT_TRUE(warned.go());
  in.robustness_report = report(hash, 3.5, -10.0);
  const PreflightResult rw = Preflight(in);
  const PreflightCheck& worse = Check(rw, "robustness");
  EXPECT_EQ(worse.status, CheckStatus::kFail);
  EXPECT_NE(worse.fix.find("tvc-tune robustness"), std::string::npos);
  in.robustness_report = report("0000000000000000", -20.0, -10.0);
  const PreflightResult ro = Preflight(in);
  const PreflightCheck& other = Check(ro, "robustness");
  EXPECT_EQ(other.status, CheckStatus::kFail);
  EXPECT_NE(other.summary.find("another header"), std::string::npos);
  in.robustness_report = dir.Write("bad.json", "{\"command\": \"evaluate\"}").string();
  EXPECT_NE(ErrorOf([&] { Preflight(in); }).find("not a report of tvc-tune robustness"),
            std::string::npos);
}

// A header that does not read is one FAIL naming its line; the image is still checked.
TEST(Preflight, AHeaderThatDoesNotReadIsNoGo) {
  ScratchDir dir;
  std::string text = ReadFile(Data("examples/default_gains.h"));
  const std::string kp = "kKp_per_s2 = ";
  text.replace(text.find(kp) + kp.size(), 17, "-1.0");
  const std::string header = dir.Write("bad.h", text).string();
  const PreflightResult r = Preflight(Inputs("airframes/default.toml", header));
  EXPECT_FALSE(r.go());
  ASSERT_EQ(r.checks.size(), 2u);
  EXPECT_EQ(r.checks[0].name, "header");
  EXPECT_EQ(r.checks[0].status, CheckStatus::kFail);
  EXPECT_NE(r.checks[0].summary.find("bad.h:"), std::string::npos) << r.checks[0].summary;
  EXPECT_EQ(r.checks[1].name, "image");
  const Json j = PreflightReportJson(Inputs("airframes/default.toml", header), r);
  EXPECT_EQ(j["verdict"], "NO-GO");
  EXPECT_EQ(j["checks"][0]["status"], "FAIL");
}

}  // namespace
}  // namespace tvc::tuner
