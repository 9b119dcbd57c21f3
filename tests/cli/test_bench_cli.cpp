// End-to-end tests of `dmg bench`: a short benchmark of one planner on a bundled problem
// writes one OMPL benchmark log per checker carrying dmg's own columns, and prints the table;
// a problem file's [planner] entries run as separate planners with their own parameters and
// display names; a bad planner name or parameter is refused, naming it, before any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_run.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;
using test::quoted;
using test::runDmg;

const std::string kProblem = std::string(DMG_SOURCE_DIR) + "/maps/worlds/bugtrap.cfg";

// A coarse grid keeps the build short; the grid cache goes to the test's folder.
std::string benchArgs(const std::string& out, const std::string& extra = "") {
  return "bench --problem " + quoted(kProblem) +
         " --runs 2 --time 1 --cell 0.2 --orientations 16 --out " + quoted(out) + " " + extra;
}

TEST(BenchCli, WritesLogsWithOurColumns) {
  const std::string dir = test::testDir();
  const test::CliRun r = runDmg(dir, benchArgs(dir + "out", "--planners rrtconnect"));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const std::string checker : {"grid", "fcl"}) {
    const std::string log = dir + "out/bugtrap-" + checker + ".log";
    ASSERT_TRUE(fs::exists(log)) << log;
    const std::string text = test::readAll(log);
    for (const char* needle : {"grid checks INTEGER", "fcl checks INTEGER",
                               "checks per second REAL", "2 runs per planner", "1 planners"})
      EXPECT_NE(text.find(needle), std::string::npos) << needle << " missing in " << log;
    EXPECT_NE(text.find("geometric_RRTConnect_" + checker), std::string::npos) << log;
  }
  EXPECT_NE(r.out.find("rrtconnect"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("built in"), std::string::npos) << r.out;
  // The grid was cached in --out, not beside the problem.
  bool cached = false;
  for (const auto& e : fs::directory_iterator(dir + "out"))
    cached = cached || e.path().extension() == ".dmgc";
  EXPECT_TRUE(cached);

  // A second run loads that grid and states the build time recorded beside it; --json.
  const test::CliRun again = runDmg(dir, benchArgs(dir + "out", "--planners rrtconnect --json"));
  ASSERT_EQ(again.code, 0) << again.err;
  const auto s = nlohmann::json::parse(again.out);
  EXPECT_FALSE(s["grid"]["rebuilt"].get<bool>());
  // The build time recorded beside the grid is the first run's, as that run printed it.
  const std::size_t at = r.out.find("built in ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double printed = std::stod(r.out.substr(at + 9));
  EXPECT_NEAR(s["grid"]["build_seconds"].get<double>(), printed, 0.05 + 1e-9)
      << r.out;  // printed to 0.1 s
  ASSERT_EQ(s["planners"].size(), 1u);
  EXPECT_EQ(s["planners"][0]["grid"]["runs"], 2);
  EXPECT_EQ(s["planners"][0]["fcl"]["grid_checks"], 0);
}

/// The bundled bug trap (absolute world and robot paths) with `planner` as its [planner]
/// section, one run of at most 0.5 s per planner and checker: the file's own [benchmark].
std::string entriesProblem(const std::string& dir, const std::string& planner) {
  const std::string maps = std::string(DMG_SOURCE_DIR) + "/maps/";
  std::ofstream(dir + "entries.cfg")
      << "[problem]\nname = entries\nrobot = " << maps << "robots/lshape.yaml\nworld = " << maps
      << "worlds/bugtrap.yaml\nstart.x = 8.5\nstart.y = 10.0\ngoal.x = 17.0\ngoal.y = 16.0\n"
         "volume.min.x = 0\nvolume.min.y = 0\nvolume.max.x = 20\nvolume.max.y = 20\n"
         "objective = length\nobjective.threshold = 30\n"
         "[benchmark]\ntime_limit = 0.5\nmem_limit = 2000\nrun_count = 1\n[planner]\n"
      << planner;
  return dir + "entries.cfg";
}

std::string entriesArgs(const std::string& cfg, const std::string& out) {
  return "bench --problem " + quoted(cfg) + " --cell 0.2 --orientations 16 --out " + quoted(out);
}

TEST(BenchCli, RunsEachPlannerEntryWithItsParameters) {
  const std::string dir = test::testDir();
  // One type twice (as OMPL.app's Barriers.cfg lists aps), told apart by name and range.
  const std::string cfg =
      entriesProblem(dir,
                     "rrtconnect =\nrrtconnect.name = RCshort\nrrtconnect.range = 0.75\n"
                     "rrtconnect =\nrrtconnect.name = RClong\nrrtconnect.range = 3.5\n");
  const test::CliRun r = runDmg(dir, entriesArgs(cfg, dir + "out"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("1 runs per planner"), std::string::npos) << r.out;  // run_count = 1
  EXPECT_NE(r.out.find("0.5 s limit"), std::string::npos) << r.out;         // time_limit
  const std::size_t shortRow = r.out.find("\nRCshort "), longRow = r.out.find("\nRClong ");
  ASSERT_NE(shortRow, std::string::npos) << r.out;
  ASSERT_NE(longRow, std::string::npos) << r.out;
  EXPECT_LT(shortRow, longRow) << "file order";
  for (const std::string checker : {"grid", "fcl"}) {
    const std::string text = test::readAll(dir + "out/entries-" + checker + ".log");
    EXPECT_NE(text.find("2 planners"), std::string::npos) << text;
    // Each planner's block in the log: its name, then its parameters.
    const std::size_t a = text.find("geometric_RCshort_" + checker + "\n");
    const std::size_t b = text.find("geometric_RClong_" + checker + "\n");
    ASSERT_NE(a, std::string::npos) << text;
    ASSERT_NE(b, std::string::npos) << text;
    ASSERT_LT(a, b);
    const std::string first = text.substr(a, b - a), second = text.substr(b);
    EXPECT_NE(first.find("range = 0.75\n"), std::string::npos) << first;
    EXPECT_NE(second.find("range = 3.5\n"), std::string::npos) << second;
    EXPECT_EQ(first.find("range = 3.5\n"), std::string::npos) << first;
  }

  // --planners replaces the file's entries.
  const test::CliRun only = runDmg(dir, entriesArgs(cfg, dir + "out2") + " --planners rrt --json");
  ASSERT_EQ(only.code, 0) << only.err;
  const auto s = nlohmann::json::parse(only.out);
  ASSERT_EQ(s["planners"].size(), 1u);
  EXPECT_EQ(s["planners"][0]["planner"], "rrt");
  EXPECT_EQ(s["planners"][0]["grid"]["log_name"], "geometric_RRT_grid");
}

TEST(BenchCli, BadPlannerEntryIsNamedBeforeAnyWork) {
  const std::string dir = test::testDir();
  struct Case {
    std::string planner;
    std::vector<std::string> needles;
  };
  // [planner] is line 19 of entriesProblem's file, its first entry line 20.
  const std::vector<Case> cases = {
      {"rrtconnect =\nrrtconnect.rang = 2\n",
       {"line 21", "'rrtconnect.rang'", "has no parameter 'rang'", "range"}},
      {"rrtconnect =\nrrtconnect.name = RC\nrrtconnect.range = far\n",
       {"line 22", "'rrtconnect.range'", "planner 'rrtconnect' ('RC')", "refused the value 'far'"}},
      {"rrt =\nnosuch =\n", {"line 21", "planner 'nosuch'", "expected one of", "rrtconnect"}},
  };
  for (const Case& c : cases) {
    const std::string cfg = entriesProblem(dir, c.planner);
    const test::CliRun r = runDmg(dir, entriesArgs(cfg, dir + "out"));
    EXPECT_EQ(r.code, 1) << c.planner;
    EXPECT_NE(r.err.find(cfg + ": line"), std::string::npos) << r.err;
    for (const std::string& needle : c.needles)
      EXPECT_NE(r.err.find(needle), std::string::npos)
          << "missing '" << needle << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(dir + "out")) << "work started before the check: " << c.planner;
  }
}

TEST(BenchCli, BadPlannerIsNamed) {
  const std::string dir = test::testDir();
  const test::CliRun r = runDmg(dir, benchArgs(dir + "out", "--planners rrtconnect,nosuch"));
  EXPECT_NE(r.code, 0);
  for (const char* needle : {"--planners", "nosuch", "rrtconnect, rrt"})
    EXPECT_NE(r.err.find(needle), std::string::npos) << "missing '" << needle << "' in: " << r.err;
  EXPECT_FALSE(fs::exists(dir + "out/bugtrap-grid.log"));
}

// The same problem as --map --robot --start --goal --volume: no .cfg needed, the logs named
// after the map and the robot.
TEST(BenchCli, BenchmarksAMapAndARobotWithoutACfg) {
  const std::string dir = test::testDir();
  const std::string worlds = std::string(DMG_SOURCE_DIR) + "/maps/worlds/";
  const test::CliRun r =
      runDmg(dir, "bench --map " + quoted(worlds + "bugtrap.yaml") + " --robot " +
                      quoted(std::string(DMG_SOURCE_DIR) + "/maps/robots/lshape.yaml") +
                      " --start 8.5,10,0 --goal 17,16,1.5707963267949 --volume 0,0,20,20"
                      " --planners rrtconnect --runs 2 --time 1 --cell 0.2 --orientations 16"
                      " --json --out " +
                      quoted(dir + "out"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["problem"], worlds + "bugtrap.yaml with " + std::string(DMG_SOURCE_DIR) +
                              "/maps/robots/lshape.yaml");
  EXPECT_EQ(s["runs"], 2);
  EXPECT_TRUE(fs::exists(dir + "out/bugtrap+lshape-grid.log"));
  EXPECT_TRUE(fs::exists(dir + "out/bugtrap+lshape-fcl.log"));
  EXPECT_EQ(s["planners"][0]["grid"]["runs"], 2);
}

}  // namespace
}  // namespace dmg
