// Planning a discretely actuated arm among obstacles: success rate and median time to
// reach the goal frame within tolerance on the bundled arm map, for
//   (a) DLP, the density lattice planner (density-guided goal configurations + lattice A*),
//   (b) RRTConnect with the density-guided goal sampler (ArmGoalRegion, GoalProposal::Density),
//   (c) RRTConnect with uniform goal sampling (uniform configurations kept when their end frame
//       is within tolerance and they are valid: GoalProposal::Uniform);
// and on the revolute arm (maps/arms/revolute6.yaml, start straight up: stops 15,0,0,0,0,0; the
// same goal), (d) RRTConnect with density goals on the lattice against RRTConnect in
// continuous joint angles (joint_angle_state_space.hpp) with
//   (e) density goals: lattice configurations from the density sampler, as angles,
//   (f) uniform goals: uniformly random angles kept when within tolerance and valid.
// In continuous joint space "steps" counts the states at the motion resolution (the link
// width), i.e. what OMPL's DiscreteMotionValidator checks along the path.
// Every run builds a fresh planning context (no goals carried over); the tail densities are
// computed once. "median s" and the checks and steps are over successful runs ("-" when none
// succeeded), which flatters a planner that often fails; "median, fails at T" is over all runs,
// a failed run counted at the time limit T (a lower bound on its time). Motions are checked
// by ArmMotionValidator's sweep (every placement of the swing proven free by clearance sums),
// so "checks" counts the lattice states only; the sweep's own configurations are counted by
// ArmMotionValidator::sweepConfigurations().
//
//   bench_arm_planning [--runs 20] [--time 5] [--goal 1.0,-1.3,-0.8] [--tolerance 0.05,0.1]
//   [--quick]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "dmg/io/arm_file.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"
#include "dmg/ompl/arm/joint_angle_state_space.hpp"

namespace {

struct Variant {
  const char* label;
  const char* planner;
  dmg::GoalProposal proposal;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// One table row: success rate, medians over the successful runs ("-" when none), and the
/// median over all runs with each failure counted at the time limit.
void printRow(const char* label, int ok, int runs, double limit, const std::vector<double>& seconds,
              const std::vector<double>& checks, const std::vector<double>& steps) {
  char med[32] = "-", mx[32] = "-", mc[32] = "-", ms[32] = "-", censored[32];
  std::vector<double> all = seconds;
  all.resize(static_cast<std::size_t>(runs), limit);
  const double m = median(all);  // the limit itself when half the runs or more failed: a bound
  std::snprintf(censored, sizeof censored, "%s%.3f", m >= limit ? ">=" : "", m);
  if (ok > 0) {
    std::snprintf(med, sizeof med, "%.3f", median(seconds));
    std::snprintf(mx, sizeof mx, "%.3f", *std::max_element(seconds.begin(), seconds.end()));
    std::snprintf(mc, sizeof mc, "%.0f", median(checks));
    std::snprintf(ms, sizeof ms, "%.0f", median(steps));
  }
  char rate[32];
  std::snprintf(rate, sizeof rate, "%d/%d", ok, runs);
  std::printf("%-40s %9s %12s %18s %12s %14s %14s\n", label, rate, med, censored, mx, mc, ms);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Arm planning among obstacles: DLP vs RRTConnect with density / uniform goal sampling"};
  int runs = 20;
  double time = 5;
  std::string goalText = "1.0,-1.3,-0.8", tolText = "0.05,0.1";
  bool quick = false;
  app.add_option("--runs", runs, "runs per planner")->capture_default_str();
  app.add_option("--time", time, "time limit per run (s)")->capture_default_str();
  app.add_option("--goal", goalText, "goal frame x,y,theta")->capture_default_str();
  app.add_option("--tolerance", tolText, "position (m), orientation (rad)")->capture_default_str();
  app.add_flag("--quick", quick, "3 runs of at most 2 s (smoke test)");
  CLI11_PARSE(app, argc, argv);
  if (quick) {
    runs = 3;
    time = 2;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  try {
    const std::string arms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";
    const dmg::Arm arm = dmg::loadArm(arms + "vgt12.yaml");
    const dmg::World world = dmg::loadWorld(arms + "obstacles.yaml");
    const dmg::Pose2 goal = dmg::parsePose(goalText, "--goal");
    const dmg::Pose2 tol2 = dmg::parsePose(tolText + ",0", "--tolerance");
    dmg::IkOptions ik;
    ik.cachePath = std::string(DMG_BINARY_DIR) + "/bench_arm_planning_vgt12.tails";
    ik.progress = false;
    const auto sampler = std::make_shared<const dmg::DensityIkSampler>(arm, ik);
    dmg::ArmPlanningOptions options;
    options.positionTolerance = tol2.x;
    options.orientationTolerance = tol2.y;
    std::printf(
        "arm %s, map %s, start all 0, goal (%g, %g, %g), tolerance %g m / %g rad; %d runs of <= %g "
        "s\n",
        arm.name.c_str(), "maps/arms/obstacles.yaml", goal.x, goal.y, goal.theta, tol2.x, tol2.y,
        runs, time);
    const Variant variants[] = {
        {"(a) DLP (density lattice planner)", "dlp", dmg::GoalProposal::Density},
        {"(b) RRTConnect + density goal sampler", "rrtconnect", dmg::GoalProposal::Density},
        {"(c) RRTConnect + uniform goal sampling", "rrtconnect", dmg::GoalProposal::Uniform}};
    std::printf("%-40s %9s %12s %18s %12s %14s %14s\n", "planner", "success", "median s",
                "median, fails at T", "max s", "median checks", "median steps");
    bool anyFailure = false;
    for (const Variant& v : variants) {
      int ok = 0;
      std::vector<double> seconds, checks, steps;
      for (int r = 0; r < runs; ++r) {
        dmg::ArmPlanningOptions o = options;
        o.goalProposal = v.proposal;
        dmg::ArmPlanningContext<dmg::ArmStateSpace> c =
            dmg::makeArmPlanningContext<dmg::ArmStateSpace>(arm, world, std::vector<int>(12, 0),
                                                            goal, o, sampler);
        const dmg::ArmPlanOutcome<std::vector<int>> out = dmg::solveArmPlan(c, v.planner, time);
        if (!out.solved) continue;
        ++ok;
        seconds.push_back(out.solveSeconds);
        checks.push_back(static_cast<double>(out.checks));
        steps.push_back(static_cast<double>(out.dense.size() - 1));
      }
      printRow(v.label, ok, runs, time, seconds, checks, steps);
      if (v.proposal == dmg::GoalProposal::Density && ok == 0) anyFailure = true;
    }

    // The revolute arm: the lattice against continuous joint angles.
    const dmg::Arm rev = dmg::loadArm(arms + "revolute6.yaml");
    dmg::IkOptions revIk = ik;
    revIk.cachePath = std::string(DMG_BINARY_DIR) + "/bench_arm_planning_revolute6.tails";
    const auto revSampler = std::make_shared<const dmg::DensityIkSampler>(rev, revIk);
    const std::vector<int> revStart{15, 0, 0, 0, 0, 0};
    const std::vector<double> revStartAngles = dmg::ArmJointStateSpace(rev).anglesOf(revStart);
    std::printf("\narm %s, start 15,0,0,0,0,0 (straight up), same goal and tolerance\n",
                rev.name.c_str());
    const Variant revVariants[] = {
        {"(d) lattice RRTConnect + density goals", "lattice", dmg::GoalProposal::Density},
        {"(e) joint-angle RRTConnect + density", "continuous", dmg::GoalProposal::Density},
        {"(f) joint-angle RRTConnect + uniform", "continuous", dmg::GoalProposal::Uniform}};
    for (const Variant& v : revVariants) {
      int ok = 0;
      std::vector<double> seconds, checks, steps;
      // Both outcomes have solved, solveSeconds, checks and dense (lattice points / checked
      // states).
      auto record = [&](const auto& out) {
        if (!out.solved) return;
        ++ok;
        seconds.push_back(out.solveSeconds);
        checks.push_back(static_cast<double>(out.checks));
        steps.push_back(static_cast<double>(out.dense.size()) - 1);
      };
      for (int r = 0; r < runs; ++r) {
        dmg::ArmPlanningOptions o = options;
        o.goalProposal = v.proposal;
        if (std::string(v.planner) == "lattice") {
          dmg::ArmPlanningContext<dmg::ArmStateSpace> c =
              dmg::makeArmPlanningContext<dmg::ArmStateSpace>(rev, world, revStart, goal, o,
                                                              revSampler);
          record(dmg::solveArmPlan(c, "rrtconnect", time));
        } else {
          dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c =
              dmg::makeArmPlanningContext<dmg::ArmJointStateSpace>(rev, world, revStartAngles, goal,
                                                                   o, revSampler);
          record(dmg::solveArmPlan(c, "rrtconnect", time));
        }
      }
      printRow(v.label, ok, runs, time, seconds, checks, steps);
      if (v.proposal == dmg::GoalProposal::Density && ok == 0) anyFailure = true;
    }
    // The smoke test fails when the density-guided planners never reach the goal.
    return anyFailure ? 2 : 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_arm_planning: " << e.what() << "\n";
    return 1;
  }
}
