// Planning a discretely actuated arm among obstacles with OMPL: the setup that `dmg plan-arm`,
// the arm demo, the benchmark and the tests share, so that all of them plan the same way, in
// any arm state space (arm_space.hpp): ArmStateSpace (the stop lattice) or ArmJointStateSpace
// (continuous joint angles of a revolute arm).
//
// The setup (makeArmPlanningContext<Space>): the space, ArmValidityChecker (links vs map with
// per-link-shape overlap grids and FCL in their band, self-collision), the space's motion
// validator (on the lattice ArmMotionValidator: every lattice point and the continuous swing of
// each step proven free by clearance sums; in joint angles ArmJointMotionValidator, the same
// argument along the straight joint-angle motion: arm_motion_validator.hpp), the goal an
// ArmGoalRegion (end frame within tolerance of the goal frame) proposing density-guided or uniform
// goal configurations, and optionally the density state samplers. Planners: "dlp"
// (DensityLatticePlanner, lattice only) and OMPL's (planning.hpp's names).
//
// Only the space differs between the setups; everything a space supplies is its ArmSpace
// interface, so a further space plans with this same code.
//
// Thread safety: what the setup hands to OMPL (checker, goal region, samplers) may be called
// from several planning threads; the context itself is for one thread.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>

#include "dmg/arm/arm_body.hpp"
#include "dmg/arm/arm_ik.hpp"
#include "dmg/core/number_list.hpp"  // parsePose and the list rules of parseArmStates
#include "dmg/ompl/arm/arm_motion_validator.hpp"
#include "dmg/ompl/arm/arm_sampling.hpp"
#include "dmg/ompl/arm/arm_space.hpp"
#include "dmg/ompl/arm/arm_validity_checker.hpp"
#include "dmg/ompl/arm/joint_angle_state_space.hpp"
#include "dmg/ompl/arm/lattice_state_space.hpp"
#include "dmg/scene/world.hpp"

namespace dmg {

struct ArmPlanningOptions {
  Pose2 base;               ///< the arm's base in the world
  double linkWidth = 0.01;  ///< ArmBodyOptions::linkWidth
  bool selfCollision = true;
  /// The motion validator's resolution: the most any link point moves between two checked
  /// configurations (m); <= 0: the link width.
  double motionResolution = 0;
  double positionTolerance = 0.05;    ///< metres
  double orientationTolerance = 0.1;  ///< radians
  GoalProposal goalProposal = GoalProposal::Density;
  int goalAttempts = 0;  ///< ArmGoalOptions::attempts
  /// > 0: install DensityArmStateSampler (and the valid-state sampler) with this probability.
  double densitySamplingProbability = 0;
  /// ArmCheckerOptions: per-link-shape overlap grids in front of FCL (same answers, faster).
  bool useGrid = true;
  double gridCell = 0;  ///< 0: the grids' box side / 256 (arm_validity_checker.hpp)
  int gridOrientations = 72;
};

/// The body, checker and goal options the planning options imply.
ArmBodyOptions armBodyOptions(const ArmPlanningOptions& options);
ArmCheckerOptions armCheckerOptions(const ArmPlanningOptions& options);
ArmGoalOptions armGoalOptions(const ArmPlanningOptions& options);

/// A planning setup in the arm state space `Space` (an OMPL state space and an ArmSpace).
template <class Space>
struct ArmPlanningContext {
  using Configuration = typename Space::Configuration;
  Arm arm;
  World world;
  Configuration start;  ///< as the space holds it (joint angles wrapped)
  Pose2 goal;
  ArmPlanningOptions options;
  std::shared_ptr<const DensityIkSampler> sampler;
  std::shared_ptr<Space> space;
  std::shared_ptr<::ompl::geometric::SimpleSetup> setup;
  std::shared_ptr<ArmValidityChecker<Configuration>> checker;
  /// The space's motion validator (ArmSpace::allocArmMotionValidator), installed in the setup's
  /// SpaceInformation (SpaceInformation::setup() keeps a validator set before it).
  ::ompl::base::MotionValidatorPtr motionValidator;
  std::shared_ptr<ArmGoalRegion<Configuration>> goalRegion;
};

/// Builds the context. `sampler` (for this arm) may be shared between contexts; it may be null
/// only with GoalProposal::Uniform and no density sampling. Throws std::invalid_argument for an
/// arm the space cannot hold (ArmJointStateSpace: one that is not revolute) or a malformed
/// start (wrong count, state out of range), and std::runtime_error for an invalid start (naming
/// what collides).
template <class Space>
ArmPlanningContext<Space> makeArmPlanningContext(const Arm& arm, const World& world,
                                                 const typename Space::Configuration& start,
                                                 const Pose2& goal,
                                                 const ArmPlanningOptions& options,
                                                 std::shared_ptr<const DensityIkSampler> sampler) {
  using Config = typename Space::Configuration;
  static_assert(std::is_base_of_v<::ompl::base::StateSpace, Space> &&
                    std::is_base_of_v<ArmSpace<Config>, Space>,
                "an arm planning space is an OMPL state space and an ArmSpace (arm_space.hpp)");
  namespace ob = ::ompl::base;
  ArmPlanningContext<Space> c;
  c.arm = arm;
  c.world = world;
  c.goal = goal;
  c.options = options;
  c.sampler = std::move(sampler);
  c.space = std::make_shared<Space>(arm, armBodyOptions(options));
  if (options.densitySamplingProbability > 0) {
    if (!c.sampler)
      throw std::invalid_argument("arm planning: density sampling needs a DensityIkSampler");
    useDensityStateSampler(*c.space, c.sampler, goal, options.base,
                           options.densitySamplingProbability);
  }
  c.setup = std::make_shared<::ompl::geometric::SimpleSetup>(c.space);
  const ob::SpaceInformationPtr si = c.setup->getSpaceInformation();
  c.checker = std::make_shared<ArmValidityChecker<Config>>(
      si, world.obstacles, armBodyOptions(options), armCheckerOptions(options));
  c.setup->setStateValidityChecker(c.checker);
  c.motionValidator = c.space->allocArmMotionValidator(si, c.checker, options.motionResolution);
  si->setMotionValidator(c.motionValidator);
  if (options.densitySamplingProbability > 0)
    useDensityValidStateSampler(*si, c.sampler, goal, options.base,
                                options.densitySamplingProbability);

  ob::ScopedState<> s(c.space);
  c.space->fromVector(start, s.get());  // throws for a malformed start
  c.start = c.space->toVector(s.get());
  std::string why;
  if (!c.checker->check(c.start, &why))
    throw std::runtime_error("the start configuration is invalid: " + why);
  c.setup->setStartState(s);

  c.goalRegion =
      std::make_shared<ArmGoalRegion<Config>>(si, c.sampler, goal, armGoalOptions(options));
  c.setup->setGoal(c.goalRegion);
  c.setup->setup();
  return c;
}

/// "dlp" followed by planning.hpp's plannerNames().
std::vector<std::string> armPlannerNames();
/// Throws std::invalid_argument listing armPlannerNames() for an unknown name, and for "dlp" on
/// a space that is not the lattice (ArmStateSpace). A null `si` checks the name only and
/// returns null (so that a command refuses a bad name before any long work).
::ompl::base::PlannerPtr makeArmPlanner(const std::string& name,
                                        const ::ompl::base::SpaceInformationPtr& si);

/// What a solve reports, whatever the configurations.
struct ArmPlanSummary {
  std::string planner;
  bool solved = false;  ///< exact solution, valid path, end frame within tolerance
  double solveSeconds = 0;
  bool pathValid = false;    ///< PathGeometric::check()
  std::uint64_t checks = 0;  ///< validity checks during solve
  std::uint64_t goalProposals = 0;
};

template <class Config>
struct ArmPlanOutcome : ArmPlanSummary {
  std::vector<Config> path;  ///< waypoints
  /// The path at the space's validSegmentCount: the states OMPL's interpolation gives between
  /// the waypoints (on the lattice every lattice point of the walk, in joint angles the states
  /// at the motion resolution), consecutive equal states once.
  std::vector<Config> dense;
  ArmGoalSample<Config> end;  ///< the last configuration and its frame errors
};

/// The part of a solve that does not depend on the configurations: solves `setup` with the
/// planner named `planner` for up to `runtime` seconds, filling out's planner, solveSeconds,
/// checks (of `checker`, counted during the solve only) and, when there is a path, pathValid.
/// With `simplify`, an exact path of an OMPL planner (not DLP's, already a lattice path towards
/// the goal) is shortened by vertex reduction and shortcuts only: OMPL's full simplify()
/// (B-spline smoothing, checkAndRepair) left about one path in ten invalid in the asymmetric
/// lattice space, so a shortened path that fails its check is replaced by the planner's own.
struct ArmSolution {
  bool exact = false;                                    ///< PlannerStatus::EXACT_SOLUTION
  std::optional<::ompl::geometric::PathGeometric> path;  ///< none unless exact or approximate
};
ArmSolution solveArmSetup(::ompl::geometric::SimpleSetup& setup, ArmLinkChecker& checker,
                          const std::string& planner, double runtime, bool simplify,
                          ArmPlanSummary& out);

/// Plans with `planner` for up to `runtime` seconds (simplifying OMPL's paths when `simplify`).
template <class Space>
ArmPlanOutcome<typename Space::Configuration> solveArmPlan(ArmPlanningContext<Space>& context,
                                                           const std::string& planner,
                                                           double runtime, bool simplify = true) {
  ArmPlanOutcome<typename Space::Configuration> out;
  const std::uint64_t proposals0 = context.goalRegion->proposals();
  const ArmSolution solution =
      solveArmSetup(*context.setup, *context.checker, planner, runtime, simplify, out);
  out.goalProposals = context.goalRegion->proposals() - proposals0;
  if (!solution.path) return out;
  ::ompl::geometric::PathGeometric path =
      *solution.path;  // non-const: OMPL 1.5 has no const getStates()
  for (const ::ompl::base::State* s : path.getStates())
    out.path.push_back(context.space->toVector(s));
  path.interpolate();  // validSegmentCount per segment: the states a discrete motion check visits
  const ::ompl::base::State* previous = nullptr;
  for (const ::ompl::base::State* s : path.getStates()) {
    if (!previous || !context.space->equalStates(previous, s))
      out.dense.push_back(context.space->toVector(s));
    previous = s;
  }
  if (!out.path.empty()) out.end = context.goalRegion->evaluate(out.path.back());
  out.solved = solution.exact && out.pathValid && !out.path.empty() &&
               context.goalRegion->withinTolerance(out.end);
  return out;
}

/// What a picture of an arm plan shows (drawArmMotion, dmg/io/plan_pictures.hpp): the placed
/// links at the start and along outcome.dense, and the tip through every configuration the
/// motion validator checks (ArmSpace::checkedEndFrames).
struct ArmPlanDrawing {
  std::vector<ArmLink> start;
  std::vector<std::vector<ArmLink>> path;
  std::vector<Point2> trace;
};

template <class Space>
ArmPlanDrawing armPlanDrawing(const ArmPlanningContext<Space>& context,
                              const ArmPlanOutcome<typename Space::Configuration>& outcome) {
  using Config = typename Space::Configuration;
  const ArmBody& body = context.checker->body();
  ArmPlanDrawing d;
  d.start = context.checker->links(context.start);
  for (const Config& q : outcome.dense) d.path.push_back(context.checker->links(q));
  const std::vector<Config>& dense =
      outcome.dense.empty() ? std::vector<Config>{context.start} : outcome.dense;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    const std::vector<Pose2> ends =
        i > 0 && context.motionValidator
            ? context.space->checkedEndFrames(*context.motionValidator, body, dense[i - 1],
                                              dense[i])
            : std::vector<Pose2>{context.options.base * context.space->endFrame(dense[i])};
    for (const Pose2& e : ends) d.trace.push_back({e.x, e.y});
  }
  return d;
}

/// The outcome as text, as `dmg plan-arm` and the arm demo print it: whether the planner
/// reached the goal and what it cost, then the path (a waypoint a line, in stops on the
/// lattice, in radians in joint angles) and the end frame's errors.
template <class Config>
void printArmPlan(std::ostream& os, const ArmPlanOutcome<Config>& out) {
  constexpr bool radians = std::is_floating_point_v<typename Config::value_type>;
  const std::size_t states = out.dense.size(), steps = states ? states - 1 : 0;
  os << out.planner << (out.solved ? " reached the goal" : " did not reach the goal") << " in "
     << out.solveSeconds << " s; " << out.checks << " validity checks, " << out.goalProposals
     << " goal proposals\n";
  if (out.path.empty()) return;
  os << "path (" << out.path.size() << " waypoints"
     << (radians ? " in radians, " + std::to_string(states) + " states at the motion resolution"
                 : ", " + std::to_string(steps) + " lattice steps")
     << ", " << (out.pathValid ? "valid" : "INVALID") << "):\n";
  for (const Config& p : out.path)
    for (std::size_t i = 0; i < p.size(); ++i)
      os << (i ? "," : "") << p[i] << (i + 1 < p.size() ? "" : "\n");
  const auto& e = out.end;
  os << "end frame " << e.frame.x << " " << e.frame.y << " " << e.frame.theta << " (position error "
     << e.positionError << " m, orientation error " << e.orientationError << " rad)\n";
}

/// Parses "s0,s1,...": comma-separated integers (parseIntegerList, dmg/core/number_list.hpp:
/// its rules and messages). Throws std::invalid_argument naming `what`. parsePose, for the
/// goal and base frames, is dmg/core/number_list.hpp's.
std::vector<int> parseArmStates(const std::string& text, const std::string& what = "states");
/// Parses a goal tolerance "P,A" (position in metres, orientation in radians; two numbers
/// >= 0; parsePoseTolerance) into ArmPlanningOptions::positionTolerance and
/// orientationTolerance. Throws std::invalid_argument naming `what`.
void parseTolerance(const std::string& text, ArmPlanningOptions& options,
                    const std::string& what = "tolerance");

}  // namespace dmg
