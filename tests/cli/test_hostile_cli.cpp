// End-to-end: values beyond what a consumer represents are refused with the real reason and
// the maximum (core/planning_limits.hpp, kMaxGridSamples in cspace.hpp, the .cfg bounds in
// world.hpp), and the CLI's own weak answers name what was wrong. No timing is asserted.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/detail/hash.hpp"
#include "dmg/core/planning_limits.hpp"
#include "dmg/cspace/cspace.hpp"
#include "support/cli_run.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;
using test::quoted;
using test::runDmg;

const std::string kMaps = std::string(DMG_SOURCE_DIR) + "/maps/";

/// The bug trap problem (20 m square) with absolute world and robot paths, `edit` applied:
/// each pair replaces the first line starting with its key.
std::string writeProblem(const std::string& dir,
                         const std::vector<std::pair<std::string, std::string>>& edit = {}) {
  std::string text =
      "[problem]\nrobot = " + kMaps + "robots/lshape.yaml\nworld = " + kMaps +
      "worlds/bugtrap.yaml\nstart.x = 8.5\nstart.y = 10.0\nstart.theta = 0.0\n"
      "goal.x = 17.0\ngoal.y = 16.0\ngoal.theta = 1.5707963267949\nvolume.min.x = 0.0\n"
      "volume.min.y = 0.0\nvolume.max.x = 20.0\nvolume.max.y = 20.0\n"
      "[benchmark]\ntime_limit = 0.2\nrun_count = 1\n[planner]\nrrtconnect =\n";
  for (const auto& [key, line] : edit) {
    const auto at = text.find("\n" + key + " ") + 1;
    text.replace(at, text.find('\n', at) - at, line);
  }
  const std::string path = dir + "p.cfg";
  std::ofstream(path) << text;
  return path;
}

void expectNames(const test::CliRun& r, const std::vector<std::string>& parts) {
  EXPECT_NE(r.code, 0) << r.out;
  for (const std::string& p : parts)
    EXPECT_NE(r.err.find(p), std::string::npos) << "lacks '" << p << "': " << r.err;
}

TEST(HostileCli, AnUnknownCommandIsNamedWithTheKnownOnes) {
  const std::string dir = test::testDir();
  const test::CliRun r = runDmg(dir, "frobnicate");
  expectNames(r, {"unknown command 'frobnicate'", "expected one of: ", "cspace", "plan", "check",
                  "bench", "plan-arm"});
  EXPECT_EQ(r.err.find("A subcommand is required"), std::string::npos) << r.err;
  // A known command's own errors are CLI11's as before.
  expectNames(runDmg(dir, "plan --problem p.cfg --bogus"), {"--bogus"});
  EXPECT_EQ(runDmg(dir, "plan --problem p.cfg --bogus").err.find("unknown command"),
            std::string::npos);
}

TEST(HostileCli, OptionErrorsStateTheMaximum) {
  const std::string dir = test::testDir();
  const std::string p = quoted(writeProblem(dir));
  // "expected GiB >= 0, got 1e30" said nothing of the maximum.
  expectNames(
      runDmg(dir, "cspace --problem " + p + " --memory-limit 1e30 -o " + quoted(dir + "g.dmgc")),
      {"--memory-limit", "GiB (0: 80% of available) in [0, 1e6], got 1e30"});
  // The planning times share the library's maximum (requirePlanningSeconds).
  expectNames(runDmg(dir, "plan --problem " + p + " --runtime 1e10"),
              {"--runtime", "seconds in (0, 1e9], got 1e10"});
  expectNames(runDmg(dir, "bench --problem " + p + " --time 1e10 --out " + quoted(dir + "b")),
              {"--time", "seconds in (0, 1e9], got 1e10"});
  expectNames(runDmg(dir, "bench --problem " + p + " --runs 100001 --out " + quoted(dir + "b")),
              {"--runs", "100001", "100000"});
  EXPECT_FALSE(fs::exists(dir + "b"));
}

TEST(HostileCli, ATimeLimitOmplCannotRepresentIsRefusedBeforeAnyRun) {
  // time_limit = 1e10 made every run "fail" in 6 ms (OMPL's deadline overflowed); 1e9 ran.
  const std::string dir = test::testDir();
  const std::string p = writeProblem(dir, {{"time_limit", "time_limit = 1e10"}});
  const test::CliRun r = runDmg(dir, "bench --problem " + quoted(p) +
                                         " --cell 0.5 --orientations 8 --out " + quoted(dir + "b"));
  expectNames(r, {p + ": line 15: [benchmark] key 'time_limit': expected a number of seconds in "
                      "[0, 1e9], got '1e10'",
                  "64-bit nanoseconds"});
  EXPECT_FALSE(fs::exists(dir + "b/p-grid.log"));
}

TEST(HostileCli, AHugeVolumeNamesTheVolume) {
  // It blamed the robot's margin (grid) and "set the space's bounds first" (--checker fcl).
  const std::string dir = test::testDir();
  const std::string p = writeProblem(
      dir, {{"volume.min.x", "volume.min.x = -1e200"}, {"volume.max.x", "volume.max.x = 1e200"}});
  for (const char* checker : {"grid", "fcl"}) {
    const test::CliRun r = runDmg(dir, "plan --problem " + quoted(p) + " --checker " + checker);
    expectNames(r, {p + ": line 10: [problem] key 'volume.min.x'", "beyond +-1e9 m"});
    EXPECT_EQ(r.err.find("margin"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("segmentFractionForCell"), std::string::npos) << r.err;
  }
}

TEST(HostileCli, TooManySamplesAreRefusedBeforeAnyWorkAtFullPrecision) {
  const std::string dir = test::testDir();
  // The 45 m maze at 0.06 m and 4096 orientations: 750 x 750 x 4096 = 2.3e9 samples, which the
  // builder wrote and the reader refused (so `dmg check --grid` rebuilt it on every call).
  const std::string big = dir + "big.dmgc";
  test::CliRun r = runDmg(
      dir, "cspace --problem " + quoted(kMaps + "ompl-mazes/normal.cfg") +
               " --cell 0.06 --orientations 4096 --no-overlap --memory-limit 2 -o " + quoted(big));
  expectNames(
      r,
      {"option 'cell': a cell of 0.059999999999999998 m gives 750 x 750 cells x 4096 orientations",
       "expected at most 2147483647 samples", "kMaxGridSamples"});
  EXPECT_EQ(r.err.find("building"), std::string::npos) << "refused after it started: " << r.err;
  EXPECT_FALSE(fs::exists(big));
  // "a cell of 0.000000 m": now the cell as given.
  r = runDmg(dir,
             "cspace --problem " + quoted(writeProblem(dir)) + " --cell 1e-300 -o " + quoted(big));
  expectNames(r, {"a cell of 1e-300 m gives"});
}

/// A small grid file whose header claims nx x ny x N samples, with the header checksum
/// recomputed (the reader's own hash), so that only the sample limit can refuse it.
std::string gridClaiming(const std::string& dir, std::int32_t nx, std::int32_t ny, std::int32_t n) {
  const std::string path = dir + "claims.dmgc";
  const test::CliRun built =
      runDmg(dir, "cspace --problem " + quoted(writeProblem(dir)) +
                      " --cell 0.5 --orientations 4 --no-overlap -o " + quoted(path));
  EXPECT_EQ(built.code, 0) << built.err;
  std::string bytes = test::readAll(path);
  EXPECT_GE(bytes.size(), 512u);
  std::memcpy(&bytes[24], &nx, 4);  // the GridSpec follows magic, version and header size
  std::memcpy(&bytes[28], &ny, 4);
  std::memcpy(&bytes[32], &n, 4);
  detail::Hasher64 h;
  h.update(bytes.data(), 512 - 8);
  const std::uint64_t sum = h.digest();
  std::memcpy(&bytes[512 - 8], &sum, 8);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

TEST(HostileCli, AGridFileClaimingMoreSamplesIsRefusedNamingTheSameLimit) {
  const std::string dir = test::testDir();
  std::ofstream(dir + "s.csv") << "1,1,0\n";
  const std::string path = gridClaiming(dir, 1000, 1000, 4096);
  const test::CliRun r =
      runDmg(dir, "query " + quoted(path) + " --states " + quoted(dir + "s.csv"));
  expectNames(r, {"grid file '" + path + "'", "1000 x 1000 x 4096 samples",
                  "more than the 2147483647", "kMaxGridSamples"});
  // At the limit the header passes that check and fails on the data it lacks.
  const std::string atLimit = gridClaiming(dir, 65535, 32769, 1);  // 2147516415 > limit
  expectNames(runDmg(dir, "query " + quoted(atLimit) + " --states " + quoted(dir + "s.csv")),
              {"kMaxGridSamples"});
  const std::string under = gridClaiming(dir, 46340, 46340, 1);  // 2147395600 <= limit
  const test::CliRun u =
      runDmg(dir, "query " + quoted(under) + " --states " + quoted(dir + "s.csv"));
  EXPECT_NE(u.code, 0);
  EXPECT_EQ(u.err.find("kMaxGridSamples"), std::string::npos) << u.err;
  EXPECT_NE(u.err.find("class section"), std::string::npos) << u.err;
}

TEST(HostileCli, AFifoOrAFolderGivenAsAGridIsNotARegularFile) {
  const std::string dir = test::testDir();
  std::ofstream(dir + "s.csv") << "1,1,0\n";
  ASSERT_EQ(::mkfifo((dir + "fifo.dmgc").c_str(), 0600), 0);
  fs::create_directories(dir + "folder.dmgc");
  for (const char* name : {"fifo.dmgc", "folder.dmgc"}) {
    const test::CliRun r =
        runDmg(dir, "query " + quoted(dir + name) + " --states " + quoted(dir + "s.csv"));
    expectNames(r, {"grid file '" + dir + name + "'", "not a regular file"});
  }
}

}  // namespace
}  // namespace dmg
