// End to end: `dmg plan-arm` on the bundled arm map reaches the goal frame, and its answer is
// checked here by the library's own forward kinematics; bad inputs name the option or file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dmg/arm/arm.hpp"
#include "dmg/io/png_image.hpp"
#include "dmg/io/arm_file.hpp"
#include "support/cli_run.hpp"

namespace {

using dmg::test::quoted;
using dmg::test::runDmg;

const std::string kArms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";

std::string args(const std::string& dir, const std::string& goal, const std::string& extra = "") {
  return "plan-arm --arm " + quoted(kArms + "vgt12.yaml") + " --map " + quoted(kArms + "obstacles.yaml") +
         " --start 0,0,0,0,0,0,0,0,0,0,0,0 --goal=" + goal + " --tails " + quoted(dir + "tails.dmgt") + " " + extra;
}

TEST(PlanArmCli, ReachesTheGoalFrameAndDrawsTheMotion) {
  const std::string dir = dmg::test::testDir("dmg_plan_arm_");
  const dmg::test::CliRun r = runDmg(dir, args(dir, "1.0,-1.3,-0.8", "--json --runtime 20 --png " + quoted(dir + "arm.png")));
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
  r = runDmg(dir, "plan-arm --arm " + quoted(dir + "missing.yaml") + " --map " + quoted(kArms + "obstacles.yaml") +
                      " --start 0 --goal=1,0,0");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  r = runDmg(dir, "plan-arm --arm " + quoted(kArms + "vgt12.yaml") + " --map " + quoted(kArms + "obstacles.yaml") +
                      " --start 0,0 --goal=1,0,0 --tails " + quoted(dir + "t.dmgt"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("start"), std::string::npos) << r.err;
}

}  // namespace
