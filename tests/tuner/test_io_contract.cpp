// The output contract (outputs staged in temporary files and published together), the input size
// limit, and the gains header's figures checked as strictly as an airframe file's.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>

#include "io_test_util.hpp"
#include "tvc/core/physics_step.hpp"
#include "tvc/core/sensors.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ReadText;
using testing::Replace;
using testing::ScratchDir;

int Entries(const std::filesystem::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(OutputFiles, PublishesEveryOutputTogether) {
  ScratchDir dir;
  dir.Write("a.json", "old a");
  OutputFiles out;
  out.Add(dir.path() / "a.json", "new a");
  out.Add(dir.path() / "sub" / "b.csv", "new b", true);
  out.Stage();
  // Staged: the targets are untouched, the contents wait in temporary files beside them.
  EXPECT_EQ(ReadText(dir.path() / "a.json"), "old a");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "sub" / "b.csv"));
  EXPECT_EQ(ReadText(out.StagedPath(0)), "new a");
  EXPECT_EQ(out.StagedPath(0).parent_path(), dir.path());
  EXPECT_TRUE(out.Publish());
  EXPECT_EQ(ReadText(dir.path() / "a.json"), "new a");
  EXPECT_EQ(ReadText(dir.path() / "sub" / "b.csv"), "new b");
  EXPECT_EQ(Entries(dir.path()), 2);  // a.json and sub/: no temporary file
}

TEST(OutputFiles, AFailingOutputLeavesEveryOldOutputAndNoTemporary) {
  ScratchDir dir;
  dir.Write("report.json", "old report");
  {
    OutputFiles out;
    out.Add(dir.path() / "report.json", "new report");
    out.Add(dir.path() / "missing" / "residuals.csv", "rows");  // its directory does not exist
    const std::string e = ErrorOf([&] { out.Commit(); });
    EXPECT_NE(e.find("residuals.csv: cannot write: directory"), std::string::npos) << e;
  }
  EXPECT_EQ(ReadText(dir.path() / "report.json"), "old report");
  EXPECT_EQ(Entries(dir.path()), 1);
  // A directory made for an output is removed again when the publication does not happen.
  {
    OutputFiles out;
    out.Add(dir.path() / "made" / "deeper" / "x.csv", "x", true);
    out.Add(dir.path(), "a directory is no file");
    EXPECT_NE(ErrorOf([&] { out.Commit(); }).find("is a directory"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "made"));
  EXPECT_EQ(Entries(dir.path()), 1);
}

TEST(OutputFiles, AStopRequestBeforeTheFirstRenamePublishesNothing) {
  ScratchDir dir;
  dir.Write("tvc_gains.h", "old header");
  std::atomic<bool> stop{false};
  OutputFiles out;
  out.Add(dir.path() / "tvc_gains.h", "new header");
  out.Add(dir.path() / "report.json", "report");
  out.Stage();
  stop = true;  // as a SIGINT during the write does
  EXPECT_FALSE(out.Publish(&stop));
  EXPECT_EQ(ReadText(dir.path() / "tvc_gains.h"), "old header");
  EXPECT_EQ(Entries(dir.path()), 1);
}

TEST(OutputFiles, StaleTemporariesOfDeadProcessesAreRemoved) {
  ScratchDir dir;
  // A pid that is surely gone: a child that has exited and been reaped.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  int status = 0;
  ::waitpid(child, &status, 0);
  const std::string dead = std::to_string(child);
  dir.Write(".tvc_gains.h.tmp-" + dead + "-0", "half a header");
  dir.Write(".tvc_gains.h.tmp-" + dead + "-7", "half a header");
  dir.Write(".tvc_gains.h.tmp-1-0", "pid 1 is alive: another run's file");
  dir.Write(".other.h.tmp-" + dead + "-0", "another target's file");
  dir.Write("tvc_gains.h", "old");
  WriteFileAtomic(dir.path() / "tvc_gains.h", "new");
  EXPECT_EQ(ReadText(dir.path() / "tvc_gains.h"), "new");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / (".tvc_gains.h.tmp-" + dead + "-0")));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / (".tvc_gains.h.tmp-" + dead + "-7")));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / ".tvc_gains.h.tmp-1-0"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / (".other.h.tmp-" + dead + "-0")));
}

TEST(OutputFiles, WhatIsNotARegularFileIsWrittenThrough) {
  ScratchDir dir;
  // A FIFO stays a FIFO: the content goes to its reader.
  const auto fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string got;
  std::thread reader([&] { got = ReadText(fifo); });
  WriteFileAtomic(fifo, "through the pipe");
  reader.join();
  EXPECT_EQ(got, "through the pipe");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  // A character device (as /dev/stdout is when it is a terminal): written, never replaced.
  WriteFileAtomic("/dev/null", "discarded");
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  // A symlink to a regular file: the file is replaced, the link kept.
  dir.Write("real.json", "old");
  std::filesystem::create_symlink(dir.path() / "real.json", dir.path() / "link.json");
  WriteFileAtomic(dir.path() / "link.json", "new");
  EXPECT_TRUE(std::filesystem::is_symlink(dir.path() / "link.json"));
  EXPECT_EQ(ReadText(dir.path() / "real.json"), "new");
}

TEST(ReadFile, RefusesMoreThanItsLimitNamingTheFile) {
  const std::string e = ErrorOf([] { ReadFile("/dev/zero", 1 << 20, "a gains header"); });
  EXPECT_EQ(e, "/dev/zero: larger than 1 MiB (a gains header is not that large)");
  const std::string h = ErrorOf([] { ReadGainsHeader("/dev/zero"); });
  EXPECT_NE(h.find("/dev/zero: larger than"), std::string::npos) << h;
}

TEST(Excerpt, CutsLongTextAndHidesControlCharacters) {
  EXPECT_EQ(Excerpt("short"), "short");
  EXPECT_EQ(Excerpt(std::string(100000, 'x')), std::string(60, 'x') + "...");
  EXPECT_EQ(Excerpt("a\rb\x01"), "a?b?");
}

TEST(PhysicsStep, OnlyStepsThatDivideTheControlTick) {
  for (const double ok : {0.01, 0.005, 0.0025, 0.002, 0.001, 1e-5})
    EXPECT_TRUE(tvc::IsValidPhysicsStep(ok));
  for (const double bad : {std::nan(""), 1e30, 0.0, -0.01, 0.003, 0.02, HUGE_VAL, 1e-6})
    EXPECT_FALSE(tvc::IsValidPhysicsStep(bad)) << bad;
  EXPECT_EQ(tvc::PhysicsStepsPerTick(0.002, 0.01), 5);
  EXPECT_EQ(tvc::PhysicsStepsPerTick(0.01, 0.02), 2);  // a 50 Hz flight computer
  EXPECT_EQ(tvc::PhysicsStepsPerTick(0.003, 0.01), 0);
  EXPECT_EQ(tvc::PhysicsStepsPerTick(0.01, 0.005), 0);
  WorldArgs w;
  w.step_s = std::nan("");
  EXPECT_NE(ErrorOf([&] { MakeSilOptions(w, StopAt::kApogee); }).find("--step nan"),
            std::string::npos);
}

// The reference header with one figure's text replaced.
GainsHeader Edited(const std::string& from, const std::string& to) {
  const std::string text = ReadText(TVC_SOURCE_DIR "/firmware/reference/tvc_gains.h");
  return ParseGainsHeader(Replace(text, from, to), "edited.h");
}

// The line of `needle` in the reference header, for the expected messages.
int LineOf(const std::string& needle) {
  const std::string text = ReadText(TVC_SOURCE_DIR "/firmware/reference/tvc_gains.h");
  const auto pos = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

TEST(GainsHeaderFigures, AreCheckedNamingFileLineAndKey) {
  EXPECT_NO_THROW(ConfigFromHeader(Edited("kKp_per_s2 = 100.0", "kKp_per_s2 = 100.0")));
  struct Case {
    const char* from;
    const char* to;
    const char* key;
    const char* says;
  };
  const Case cases[] = {
      {"kControlRate_hz = 100.0", "kControlRate_hz = -100.0", "kControlRate_hz", "[10, 1000]"},
      {"kCutoff_hz = 15.0", "kCutoff_hz = 60.0", "kCutoff_hz", "Nyquist"},
      {"kPropellantMass_kg = 0.272", "kPropellantMass_kg = -0.272", "kPropellantMass_kg",
       "[0, 1000]"},
      {"kMaxGimbal_deg = 5.0", "kMaxGimbal_deg = -5.0", "kMaxGimbal_deg", "(0, 30]"},
      {"kExhaustVelocity_mps = 1789.3585974264706", "kExhaustVelocity_mps = 0.0",
       "kExhaustVelocity_mps", "(0, 10000]"},
      {"kKp_per_s2 = 100.0", "kKp_per_s2 = 1e300", "kKp_per_s2", "[0, 1e+06]"},
      {"kPivot_m = 1.35", "kPivot_m = 0.5", "kPivot_m", "centre of mass"},
      {"kBiquadB0 = 0.13110643991662588", "kBiquadB0 = 0.2", "kBiquadB0", "Butterworth"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf([&] { ConfigFromHeader(Edited(c.from, c.to)); });
    const std::string where = "edited.h:" + std::to_string(LineOf(c.from)) + ": " + c.key + ": ";
    EXPECT_TRUE(e.starts_with(where)) << e << "\n  expected to start with " << where;
    EXPECT_NE(e.find(c.says), std::string::npos) << e;
  }
}

TEST(GainsHeaderMessages, QuoteAtMostAShortExcerptOfALongLine) {
  const std::string text = ReadText(TVC_SOURCE_DIR "/firmware/reference/tvc_gains.h");
  const std::string e =
      ErrorOf([&] { ParseGainsHeader(text + std::string(100000, 'z') + "\n", "long.h"); });
  EXPECT_LT(e.size(), 200u) << e.size();
  EXPECT_NE(e.find("long.h:"), std::string::npos) << e;
}

TEST(Flight, ARocketThatNeverLeavesTheRailFails) {
  const Airframe heavy = LoadAirframe(
      TVC_DATA_DIR "/airframes/default.toml",
      {"mass.mass_kg=100", "mass.inertia_transverse_kgm2=20", "mass.inertia_axial_kgm2=1"});
  const fw::Config config = ConfigForAirframe(heavy, {100.0, 50.0, 15.0, 15.0});
  SilOptions o;
  o.stop = StopAt::kApogee;
  o.max_time_s = 30.0;
  const FlightRecord r = FlySil(heavy, config, Disturbances{}, o);
  EXPECT_TRUE(r.metrics.no_liftoff);
  EXPECT_TRUE(r.metrics.failed());
  EXPECT_EQ(r.metrics.apogee_m, 0.0);
}

TEST(Scenario, ABarometerRateBeyondItsRangeIsRefusedNotCast) {
  // 1e100 Hz once overflowed the float -> int64 cast of the barometer's tick counter.
  const std::string e = ErrorOf(
      [] { LoadScenario(TVC_DATA_DIR "/scenarios/default.toml", {"sensors.baro_rate_hz=1e100"}); });
  EXPECT_NE(e.find("sensors.baro_rate_hz: must lie in (0, 1000] Hz, got 1e+100"), std::string::npos)
      << e;
  SensorScenario s;
  s.baro_rate_hz = 1e100;
  EXPECT_THROW(Barometer(s, 0.0, Rng(1, 0)), std::runtime_error);
}

}  // namespace
}  // namespace tvc::tuner
