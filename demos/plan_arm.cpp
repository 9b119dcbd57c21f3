// Arm demo: the 12-module binary VGT plans round an obstacle to a goal end-effector frame with
// the density lattice planner (density-guided goal configurations, Ebert-Uphoff & Chirikjian
// 1996; workspace densities, Kyatkin & Chirikjian 1999), and draws the motion.
//
//   dmg_plan_arm_demo [--planner dlp|rrtconnect] [--goal 1.0,-1.3,-0.8] [--runtime 10] [--out
//   demo-out]
//
// Writes <out>/plan_arm.png: the map, the arm at several configurations along the path (start
// green, end orange), the end-effector trace (red) and the goal frame (red arrow).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include <ompl/util/Console.h>

#include "dmg/io/arm_file.hpp"
#include "dmg/io/plan_pictures.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Plan a discretely actuated arm among obstacles and draw its motion"};
  const std::string arms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";
  std::string armPath = arms + "vgt12.yaml", map = arms + "obstacles.yaml", planner = "dlp",
              goalText = "1.0,-1.3,-0.8";
  std::string out = "demo-out";
  double runtime = 10;
  app.add_option("--arm", armPath, "arm .yaml")->capture_default_str();
  app.add_option("--map", map, "world")->capture_default_str();
  app.add_option("--planner", planner, "dlp or an OMPL planner")->capture_default_str();
  app.add_option("--goal", goalText, "goal frame x,y,theta")->capture_default_str();
  app.add_option("--runtime", runtime, "seconds")->capture_default_str();
  app.add_option("--out", out, "output folder")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    std::filesystem::create_directories(out);
    const dmg::Arm arm = dmg::loadArm(armPath);
    dmg::IkOptions ik;
    ik.cachePath = out + "/" + arm.name + ".tails";
    auto sampler = std::make_shared<const dmg::DensityIkSampler>(arm, ik);
    dmg::ArmPlanningContext<dmg::ArmStateSpace> c = dmg::makeArmPlanningContext<dmg::ArmStateSpace>(
        arm, dmg::loadWorld(map), std::vector<int>(arm.modules(), 0),
        dmg::parsePose(goalText, "--goal"), {}, sampler);
    const dmg::ArmPlanOutcome<std::vector<int>> r = dmg::solveArmPlan(c, planner, runtime);
    dmg::printArmPlan(std::cout, r);
    const dmg::ArmPlanDrawing d = dmg::armPlanDrawing(c, r);
    dmg::drawArmMotion(c.checker->body(), c.world, d.start, d.path, d.trace, c.goal,
                       out + "/plan_arm.png");
    std::cout << "picture: " << out << "/plan_arm.png\n";
    return r.solved ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "dmg_plan_arm_demo: " << e.what() << "\n";
    return 1;
  }
}
