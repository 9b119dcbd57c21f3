// Planning a discretely actuated arm among obstacles with OMPL: the setup that `dmg plan-arm`,
// the arm demo, the benchmark and the tests share, so that all of them plan the same way.
//
// The state space is ArmStateSpace (lattice walks), validity ArmValidityChecker (links vs map
// with per-link-shape overlap grids and FCL in their band, self-collision), motions checked by
// ArmMotionValidator (every lattice point and the continuous swing of each step, at
// motionResolution), the goal an ArmGoalRegion
// (end frame within tolerance of the goal frame) proposing density-guided or uniform goal
// configurations. Planners: "dlp" (DensityLatticePlanner) and OMPL's (planning.hpp's names).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ompl/geometric/SimpleSetup.h>

#include "dmg/arm/arm_ik.hpp"
#include "dmg/ompl/arm/arm_motion_validator.hpp"
#include "dmg/ompl/arm/arm_sampling.hpp"
#include "dmg/ompl/arm/arm_state_space.hpp"
#include "dmg/ompl/arm/arm_validity_checker.hpp"
#include "dmg/io/world.hpp"

namespace dmg {

struct ArmPlanningOptions {
  Pose2 base;                       ///< the arm's base in the world
  double linkWidth = 0.01;          ///< ArmBodyOptions::linkWidth
  bool selfCollision = true;
  /// ArmMotionValidator's resolution: the most any link point moves between two checked
  /// configurations of a step (m); <= 0: the link width.
  double motionResolution = 0;
  double positionTolerance = 0.05;  ///< metres
  double orientationTolerance = 0.1;  ///< radians
  GoalProposal goalProposal = GoalProposal::Density;
  int goalAttempts = 0;             ///< ArmGoalOptions::attempts
  /// > 0: install DensityArmStateSampler (and the valid-state sampler) with this probability.
  double densitySamplingProbability = 0;
  /// ArmCheckerOptions: per-link-shape overlap grids in front of FCL (same answers, faster).
  bool useGrid = true;
  double gridCell = 0;              ///< 0: the grids' box side / 256 (arm_validity_checker.hpp)
  int gridOrientations = 72;
};

/// The body, checker and goal options the planning options imply (shared by the lattice and the
/// joint-angle setups).
ArmBodyOptions armBodyOptions(const ArmPlanningOptions& options);
ArmCheckerOptions armCheckerOptions(const ArmPlanningOptions& options);
ArmGoalOptions armGoalOptions(const ArmPlanningOptions& options);

struct ArmPlanningContext {
  Arm arm;
  World world;
  std::vector<int> start;
  Pose2 goal;
  ArmPlanningOptions options;
  std::shared_ptr<const DensityIkSampler> sampler;
  std::shared_ptr<ArmStateSpace> space;
  std::shared_ptr<::ompl::geometric::SimpleSetup> setup;
  std::shared_ptr<ArmValidityChecker> checker;
  std::shared_ptr<ArmMotionValidator> motionValidator;  ///< installed in the setup's SpaceInformation
  std::shared_ptr<ArmGoalRegion> goalRegion;
};

/// Builds the context. `sampler` (for this arm) may be shared between contexts; it may be null
/// only with GoalProposal::Uniform and no density sampling. Throws std::invalid_argument for a
/// malformed start (wrong count, state out of range) and std::runtime_error for an invalid start
/// (naming what collides).
ArmPlanningContext makeArmPlanningContext(const Arm& arm, const World& world, const std::vector<int>& start,
                                          const Pose2& goal, const ArmPlanningOptions& options,
                                          std::shared_ptr<const DensityIkSampler> sampler);

/// "dlp" followed by planning.hpp's plannerNames().
std::vector<std::string> armPlannerNames();
/// Throws std::invalid_argument listing armPlannerNames() for an unknown name.
::ompl::base::PlannerPtr makeArmPlanner(const std::string& name, const ::ompl::base::SpaceInformationPtr& si);

/// What a solve reports in both setups: the base of ArmPlanOutcome and of arm_joint_space.hpp's
/// ArmJointPlanOutcome, which differ only in the type of their configurations.
struct ArmPlanSummary {
  std::string planner;
  bool solved = false;        ///< exact solution, valid path, end frame within tolerance
  double solveSeconds = 0;
  bool pathValid = false;     ///< PathGeometric::check()
  std::uint64_t checks = 0;   ///< validity checks during solve
  std::uint64_t goalProposals = 0;
};

struct ArmPlanOutcome : ArmPlanSummary {
  std::vector<std::vector<int>> path;   ///< waypoints
  std::vector<std::vector<int>> dense;  ///< the lattice walk through them (every lattice point)
  IkSample end;               ///< the last configuration and its frame errors
};

/// Plans with `planner` for up to `runtime` seconds (simplifying OMPL's paths when `simplify`).
ArmPlanOutcome solveArmPlan(ArmPlanningContext& context, const std::string& planner, double runtime,
                            bool simplify = true);

/// A PNG: the map, the arm at several configurations along the path (start green, end orange),
/// the end-effector trace (red) and the goal frame (a red arrow).
void drawArmPlan(const ArmPlanningContext& context, const ArmPlanOutcome& outcome, const std::string& pngPath,
                 int maxPixels = 900);

/// Parses "s0,s1,...": comma-separated integers. Throws std::invalid_argument naming `what`.
std::vector<int> parseArmStates(const std::string& text, const std::string& what = "states");
/// Parses "x,y,theta" (three finite numbers). Throws std::invalid_argument naming `what`.
Pose2 parsePose(const std::string& text, const std::string& what = "pose");

}  // namespace dmg
