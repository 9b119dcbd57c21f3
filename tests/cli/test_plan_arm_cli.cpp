// End to end: `dmg plan-arm` on the bundled arm map reaches the goal frame, and its answer is
// checked here by the library's own forward kinematics; bad inputs name the option or file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dmg/arm/arm.hpp"
#include "dmg/io/arm_file.hpp"
#include "dmg/io/png_image.hpp"
#include "support/cli_run.hpp"

namespace {

using dmg::test::quoted;
using dmg::test::runDmg;

const std::string kArms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";

std::string args(const std::string& dir, const std::string& goal, const std::string& extra = "") {
  return "plan-arm --arm " + quoted(kArms + "vgt12.yaml") + " --map " +
         quoted(kArms + "obstacles.yaml") + " --start 0,0,0,0,0,0,0,0,0,0,0,0 --goal=" + goal +
         " --tails " + quoted(dir + "tails.dmgt") + " " + extra;
}

TEST(PlanArmCli, ReachesTheGoalFrameAndDrawsTheMotion) {
  const std::string dir = dmg::test::testDir("dmg_plan_arm_");
  const dmg::test::CliRun r = runDmg(
      dir, args(dir, "1.0,-1.3,-0.8", "--json --runtime 20 --png " + quoted(dir + "arm.png")));
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("path")) << r.out;
  const auto& last = j["path"].back();
  std::vector<int> states;
  for (const auto& v : last) states.push_back(v.get<int>());
  const dmg::Pose2 end = dmg::loadArm(kArms + "vgt12.yaml").forward(states);
  EXPECT_LE(std::hypot(end.x - 1.0, end.y + 1.3), 0.05 + 1e-9);
  EXPECT_LE(std::abs(dmg::wrapAngle(end.theta + 0.8)), 0.1 + 1e-9);
  EXPECT_GT(dmg::readPng(dir + "arm.png").width, 100);
}

TEST(PlanArmCli, BadInputsAreNamed) {
  const std::string dir = dmg::test::testDir("dmg_plan_arm_");
  dmg::test::CliRun r = runDmg(dir, args(dir, "1,2"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--goal"), std::string::npos) << r.err;
  r = runDmg(dir, "plan-arm --arm " + quoted(dir + "missing.yaml") + " --map " +
                      quoted(kArms + "obstacles.yaml") + " --start 0 --goal=1,0,0");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  r = runDmg(dir, "plan-arm --arm " + quoted(kArms + "vgt12.yaml") + " --map " +
                      quoted(kArms + "obstacles.yaml") + " --start 0,0 --goal=1,0,0 --tails " +
                      quoted(dir + "t.dmgt"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("start"), std::string::npos) << r.err;
}

/// The message of a refusal without the "dmg COMMAND: " before it.
std::string refusal(const dmg::test::CliRun& r) {
  const std::size_t colon = r.err.find(": ");
  return r.err.rfind("dmg ", 0) == 0 && colon != std::string::npos ? r.err.substr(colon + 2)
                                                                   : "(no refusal) " + r.err;
}

// One parser reads every pose option (dmg/core/number_list.hpp): a bad goal gets the same
// message from ik, plan-arm and plan, the option, the text and the bad item named in it.
TEST(PlanArmCli, ABadGoalGetsTheSameMessageFromIkPlanArmAndPlan) {
  const std::string dir = dmg::test::testDir("dmg_plan_arm_goal_");
  const std::string maps = std::string(DMG_SOURCE_DIR) + "/maps/";
  for (const std::string goal :
       {"1,2", "1,2,3,4", "1,,2", "1,2,3,", "a,b,c", "nan,0,0", "0,inf,0", "0,0,1e999", " "}) {
    SCOPED_TRACE("--goal='" + goal + "'");
    const dmg::test::CliRun ik = runDmg(
        dir, "ik --no-cache --arm " + quoted(kArms + "vgt12.yaml") + " --goal=" + quoted(goal));
    const dmg::test::CliRun arm = runDmg(dir, args(dir, quoted(goal)));
    const dmg::test::CliRun plan =
        runDmg(dir, "plan --map " + quoted(maps + "worlds/maze.yaml") + " --robot " +
                        quoted(maps + "robots/car.yaml") + " --grid " + quoted(dir + "g.dmgc") +
                        " --start 1,1,0 --goal=" + quoted(goal));
    EXPECT_EQ(ik.code, 1);
    EXPECT_EQ(
        refusal(ik).rfind(
            "--goal: expected x,y,theta (three finite numbers: m, m, rad), got '" + goal + "': ",
            0),
        0u)
        << ik.err;
    EXPECT_EQ(arm.code, 1);
    EXPECT_EQ(refusal(arm), refusal(ik));
    EXPECT_EQ(plan.code, 1);
    EXPECT_EQ(refusal(plan), refusal(ik));
  }
  // The tolerance and the start states too: the ik's and plan-arm's tolerance alike.
  const std::string tol = "--tolerance=0.1,-1";
  const dmg::test::CliRun ik =
      runDmg(dir, "ik --no-cache --arm " + quoted(kArms + "vgt12.yaml") + " --goal 1,0,0 " + tol);
  const dmg::test::CliRun arm = runDmg(dir, args(dir, "1,0,0", tol));
  EXPECT_EQ(refusal(ik),
            "--tolerance: expected POS,ANG (two non-negative numbers: m, rad), got '0.1,-1': ANG "
            "is below 0\n");
  EXPECT_EQ(refusal(arm), refusal(ik));
  const dmg::test::CliRun start =
      runDmg(dir, "plan-arm --arm " + quoted(kArms + "vgt12.yaml") + " --map " +
                      quoted(kArms + "obstacles.yaml") + " --start 0,0.5 --goal=1,0,0");
  EXPECT_NE(
      start.err.find(
          "--start: expected comma-separated integers (the module states s0,s1,...), got '0,0.5': "
          "item 2 is not an integer"),
      std::string::npos)
      << start.err;
}

}  // namespace
