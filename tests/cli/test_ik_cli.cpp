// End-to-end tests of `dmg ik`: the built executable on small arm files written here; its
// answers are checked with the library's forward kinematics, unreachable goals exit 3, and
// malformed goals, tolerances and arms fail with messages naming the option or file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/io/arm_file.hpp"
#include "support/cli_run.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;
using test::quoted;
using test::runDmg;

std::string writeArm(const std::string& dir) {
  const std::string path = dir + "vgt6.yaml";
  std::ofstream(path) << "name: vgt6\ntype: binary_vgt\nmodules: 6\nl_min: 0.12\nl_max: 0.2\ns: "
                         "0.2\nsplit: [3, 3]\n";
  return path;
}

void expectFailure(const test::CliRun& r, std::initializer_list<std::string> needles) {
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  for (const std::string& n : needles)
    EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "' in: " << r.err;
}

TEST(IkCli, AnswersReachTheirFramesAndTheCacheIsReused) {
  const std::string dir = test::testDir("dmg_ik_cli_");
  const std::string armPath = writeArm(dir);
  const Arm arm = loadArm(armPath);
  const Pose2 goal = arm.forward({1, 2, 3, 4, 5, 6});
  char g[128];
  std::snprintf(g, sizeof g, "--goal=%.17g,%.17g,%.17g", goal.x, goal.y, goal.theta);
  const std::string args = "ik --arm " + quoted(armPath) + " " + g + " --samples 20 --top 3 --json";
  const test::CliRun r = runDmg(dir, args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["reachable"].get<bool>());
  EXPECT_FALSE(j["cache"]["loaded"].get<bool>());
  ASSERT_EQ(j["results"].size(), 3u);
  double previous = 0;
  for (const auto& res : j["results"]) {
    const std::vector<int> states = res["states"];
    const Pose2 f = arm.forward(states);
    EXPECT_NEAR(f.x, res["frame"][0].get<double>(), 1e-12);
    EXPECT_NEAR(f.y, res["frame"][1].get<double>(), 1e-12);
    EXPECT_NEAR(f.theta, res["frame"][2].get<double>(), 1e-12);
    const double pos = res["position_error"], ang = res["orientation_error"];
    EXPECT_NEAR(pos, std::hypot(f.x - goal.x, f.y - goal.y), 1e-12);
    EXPECT_NEAR(ang, std::abs(wrapAngle(f.theta - goal.theta)), 1e-12);
    const double cost = pos + j["orientation_weight"].get<double>() * ang;
    EXPECT_GE(cost, previous);  // best first
    previous = cost;
  }
  EXPECT_LT(j["results"][0]["position_error"].get<double>(), 0.02);
  EXPECT_TRUE(fs::exists(armPath + ".tails-0-0.dmgt"));

  const test::CliRun again = runDmg(dir, args);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(nlohmann::json::parse(again.out)["cache"]["loaded"].get<bool>());
  EXPECT_EQ(nlohmann::json::parse(again.out)["results"], j["results"]);  // same seed, same answer

  // Text output names the frames and says reachable.
  const test::CliRun text = runDmg(dir, "ik --arm " + quoted(armPath) + " " + g + " --samples 5");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("reachable within 0.05 m and 0.1 rad"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("ms per sample"), std::string::npos) << text.out;
}

TEST(IkCli, UnreachableGoalExits3) {
  const std::string dir = test::testDir("dmg_ik_cli_");
  const std::string armPath = writeArm(dir);
  const test::CliRun r =
      runDmg(dir, "ik --arm " + quoted(armPath) + " --goal 5,1,0 --samples 5 --no-cache");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.out.find("unreachable"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(armPath + ".tails-0-0.dmgt"));  // --no-cache writes nothing
  const test::CliRun j =
      runDmg(dir, "ik --arm " + quoted(armPath) + " --goal 5,1,0 --samples 5 --no-cache --json");
  EXPECT_EQ(j.code, 3);
  EXPECT_FALSE(nlohmann::json::parse(j.out)["reachable"].get<bool>());
  // A goal on the arm's own frame, but asking for a tolerance it cannot meet in orientation
  // on a one-segment arm, is unreachable too; with a loose tolerance it is not.
  const std::string one = dir + "one.yaml";
  std::ofstream(one) << "type: revolute\nstops: 4\nlinks: [0.5]\n";
  EXPECT_EQ(runDmg(dir, "ik --arm " + quoted(one) + " --goal 0.5,0,0.5 --tolerance 0.01,0.1").code,
            3);
  EXPECT_EQ(runDmg(dir, "ik --arm " + quoted(one) + " --goal 0.5,0,0.5 --tolerance 0.01,0.6").code,
            0);
}

TEST(IkCli, SplitCutsAnArmWithoutSplitBeforeItIsBuilt) {
  // 8^11 configurations in one segment: refused as the file stands, solved with --split 5,6.
  const std::string dir = test::testDir("dmg_ik_cli_");
  const std::string text = "type: binary_vgt\nmodules: 11\nl_min: 0.12\nl_max: 0.2\ns: 0.2\n";
  std::ofstream(dir + "vgt11.yaml") << text;
  std::ofstream(dir + "ref.yaml") << text << "split: [5, 6]\n";
  const Arm ref = loadArm(dir + "ref.yaml");
  const std::vector<int> states = {1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3};
  const Pose2 goal = ref.forward(states);
  char g[128];
  std::snprintf(g, sizeof g, "--goal=%.17g,%.17g,%.17g", goal.x, goal.y, goal.theta);
  const std::string args = "ik --no-cache --arm " + quoted(dir + "vgt11.yaml") + " " + g +
                           " --cell 0.1 --orientations 8 --samples 5 --top 2 --json";
  const test::CliRun alone = runDmg(dir, args);
  EXPECT_EQ(alone.code, 1);
  EXPECT_NE(alone.err.find("brute-force limit"), std::string::npos) << alone.err;
  const test::CliRun r = runDmg(dir, args + " --split 5,6");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["reachable"].get<bool>());
  ASSERT_FALSE(j["results"].empty());
  const std::vector<int> best = j["results"][0]["states"];
  ASSERT_EQ(best.size(), 11u);  // one state per module of the whole arm
  const Pose2 f = ref.forward(best);
  EXPECT_NEAR(f.x, j["results"][0]["frame"][0].get<double>(), 1e-12);
  EXPECT_NEAR(f.y, j["results"][0]["frame"][1].get<double>(), 1e-12);
}

TEST(IkCli, BadInputsAreNamed) {
  const std::string dir = test::testDir("dmg_ik_cli_");
  const std::string armPath = writeArm(dir);
  const std::string arm = "ik --no-cache --arm " + quoted(armPath);
  for (const char* goal : {"1,2", "a,b,c", "nan,0,0", "1,2,3,4", "1,,2", "1,2,3,", "inf,0,0"})
    expectFailure(runDmg(dir, arm + " --goal=" + quoted(goal)), {"--goal", "x,y,theta", goal});
  expectFailure(runDmg(dir, arm + " --goal 0.5,0,0 --tolerance 0.1"), {"--tolerance", "POS,ANG"});
  expectFailure(runDmg(dir, arm + " --goal 0.5,0,0 --tolerance=-1,0.1"),
                {"--tolerance", "non-negative"});
  expectFailure(runDmg(dir, arm + " --goal 0.5,0,0 --split 2,2"),
                {"--split 2,2 of", "summing to 6"});
  expectFailure(runDmg(dir, "ik --arm " + quoted(dir + "missing.yaml") + " --goal 0,0,0"),
                {"missing.yaml"});
  const std::string typo = dir + "typo.yaml";
  std::ofstream(typo)
      << "type: binary_vgt\nmodules: 3\nl_min: 0.12\nl_max: 0.2\ns: 0.2\nsplt: [1, 2]\n";
  expectFailure(runDmg(dir, "ik --arm " + quoted(typo) + " --goal 0,0,0"), {"typo.yaml", "splt"});
  const std::string big = dir + "big.yaml";
  std::ofstream(big) << "type: binary_vgt\nmodules: 9\nl_min: 0.12\nl_max: 0.2\ns: 0.2\n";
  expectFailure(runDmg(dir, "ik --arm " + quoted(big) + " --goal 0,0,0"), {"big.yaml", "2^24"});
  const test::CliRun missing = runDmg(dir, "ik --arm " + quoted(armPath));
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("--goal"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace dmg
