// End-to-end tests of `dmg bench`: a short benchmark of one planner on a bundled problem
// writes one OMPL benchmark log per checker carrying dmg's own columns, and prints the table;
// a bad planner name is refused, naming it and the known planners, before any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;
using test::quoted;
using test::runDmg;

const std::string kProblem = std::string(DMG_SOURCE_DIR) + "/maps/worlds/bugtrap.cfg";

// A coarse grid keeps the build short; the grid cache goes to the test's folder.
std::string benchArgs(const std::string& out, const std::string& extra = "") {
  return "bench --problem " + quoted(kProblem) + " --runs 2 --time 1 --cell 0.2 --orientations 16 --out " +
         quoted(out) + " " + extra;
}

TEST(BenchCli, WritesLogsWithOurColumns) {
  const std::string dir = test::testDir();
  const test::CliRun r = runDmg(dir, benchArgs(dir + "out", "--planners rrtconnect"));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const std::string checker : {"grid", "fcl"}) {
    const std::string log = dir + "out/bugtrap-" + checker + ".log";
    ASSERT_TRUE(fs::exists(log)) << log;
    const std::string text = test::readAll(log);
    for (const char* needle : {"grid checks INTEGER", "fcl checks INTEGER", "checks per second REAL",
                               "2 runs per planner", "1 planners"})
      EXPECT_NE(text.find(needle), std::string::npos) << needle << " missing in " << log;
    EXPECT_NE(text.find("geometric_RRTConnect_" + checker), std::string::npos) << log;
  }
  EXPECT_NE(r.out.find("rrtconnect"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("built in"), std::string::npos) << r.out;
  // The grid was cached in --out, not beside the problem.
  bool cached = false;
  for (const auto& e : fs::directory_iterator(dir + "out")) cached = cached || e.path().extension() == ".dmgc";
  EXPECT_TRUE(cached);

  // A second run loads that grid and states the build time recorded beside it; --json.
  const test::CliRun again = runDmg(dir, benchArgs(dir + "out", "--planners rrtconnect --json"));
  ASSERT_EQ(again.code, 0) << again.err;
  const auto s = nlohmann::json::parse(again.out);
  EXPECT_FALSE(s["grid"]["rebuilt"].get<bool>());
  EXPECT_GT(s["grid"]["build_seconds"].get<double>(), 0);
  ASSERT_EQ(s["planners"].size(), 1u);
  EXPECT_EQ(s["planners"][0]["grid"]["runs"], 2);
  EXPECT_EQ(s["planners"][0]["fcl"]["grid_checks"], 0);
}

TEST(BenchCli, BadPlannerIsNamed) {
  const std::string dir = test::testDir();
  const test::CliRun r = runDmg(dir, benchArgs(dir + "out", "--planners rrtconnect,nosuch"));
  EXPECT_NE(r.code, 0);
  for (const char* needle : {"--planners", "nosuch", "rrtconnect, rrt"})
    EXPECT_NE(r.err.find(needle), std::string::npos) << "missing '" << needle << "' in: " << r.err;
  EXPECT_FALSE(fs::exists(dir + "out/bugtrap-grid.log"));
}

}  // namespace
}  // namespace dmg
