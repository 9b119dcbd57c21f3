// Planning a problem file with OMPL: the setup that the demo, `dmg plan`, `dmg check` and
// `dmg bench` share, so that all of them plan the same way.
//
// A problem (world.hpp) gives the world, the robot, the start, the goal and the x–y bounds.
// The state space is SE(2), Dubins or Reeds–Shepp (dmg's subclasses that count motion
// segments along the curve, state_spaces.hpp) with those bounds. The validity checker is the
// grid-first GridValidityChecker, whose motions are checked by the sound SweptMotionValidator
// (every placement along a motion proven free), or the FCL-only baseline, whose motions are
// sampled one cell apart as OMPL.app samples them (motion_validation.hpp). The grid is cached
// beside the problem:
// `<problem>.<cell>-<N>.dmgc`, rebuilt whenever it is missing, corrupt or stale.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/spaces/RealVectorBounds.h>
#include <ompl/geometric/SimpleSetup.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/ompl/se2/fcl_validity_checker.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/scene/problem.hpp"

namespace dmg {

enum class SpaceKind { SE2, Dubins, ReedsShepp };
enum class CheckerKind { Grid, Fcl };

const char* toString(CheckerKind c);

/// The grid planning builds by default: the bounds' longer side / 1024 × 144 orientations,
/// classes only. Why finer than `dmg cspace`'s 512 × 72: the share of a planner's checks that
/// fall in the band (and go to FCL) halves with the cell, and that share sets the speedup —
/// measured with `dmg bench`, the finer grid makes planners faster against FCL alone for a
/// build several times as long, done once and cached (docs/results.md#planning).
CspaceOptions planningGridOptions();

struct PlanningOptions {
  SpaceKind space = SpaceKind::SE2;
  double turningRadius = 1.0;  ///< Dubins / Reeds–Shepp
  CheckerKind checker = CheckerKind::Grid;
  GridCheckerOptions checkerOptions;  ///< the grid checker's band check and clearance reach
  CspaceOptions grid = planningGridOptions();
  std::string gridCache;  ///< "" = beside the problem file (see above)
  /// For a gridCache that is set: Refuse (the default) when the user named it, Rebuild when
  /// the caller named it after the inputs as defaultGridCache does. The default cache beside
  /// the problem is always Rebuild.
  StaleGrid staleGrid = StaleGrid::Refuse;
  /// A grid already in memory (the Python module's plan(grid=Grid)): used as it is, instead of
  /// gridCache and `grid`'s cell and N. It must have been built for the problem's world and
  /// robot (the checker refuses it otherwise); a pose outside its box is invalid.
  std::shared_ptr<const OverlapGrid> prebuiltGrid;
};

/// The OMPL planners `--planner` accepts (lower case): rrtconnect, rrt, rrtstar, prm,
/// prmstar, lazyprm, kpiece, bkpiece, lbkpiece, est, sbl, prrt, cforest, bitstar, aps
/// (AnytimePathShortening, which OMPL.app's benchmark files list), and, built against
/// OMPL >= 2.0, aorrtc (AORRTC) and blitstar (BLIT*): why these and not 2.0's TRRT* and
/// AT-RRT is in src/ompl/se2/detail/ompl_compat.hpp.
std::vector<std::string> plannerNames();
/// Throws std::invalid_argument listing plannerNames() for an unknown name.
::ompl::base::PlannerPtr makePlanner(const std::string& name,
                                     const ::ompl::base::SpaceInformationPtr& si);

/// Everything a planning run needs, ready to solve. Owns the checker it installs.
struct PlanningContext {
  Problem problem;
  std::shared_ptr<::ompl::geometric::SimpleSetup> setup;
  std::shared_ptr<GridValidityChecker> gridChecker;  ///< set with CheckerKind::Grid
  std::shared_ptr<FclValidityChecker> fclChecker;    ///< set with CheckerKind::Fcl
  std::shared_ptr<const OverlapGrid> grid;           ///< the grid (Grid checker only)
  double gridSeconds = 0;                            ///< load or build time
  bool gridRebuilt = false;
  std::string gridReason;  ///< why it was (re)built, or "cached"
  std::string gridPath;    ///< "" with options.prebuiltGrid

  /// Answers from the grid and from an exact check so far (the FCL-only checker's are all
  /// exact).
  std::uint64_t gridAnswers() const;
  std::uint64_t exactAnswers() const;
  void resetCounts();
  /// The validity answer for one pose with its source: "grid", or the exact check that
  /// answered ("exact" for the 2-D band check, "fcl").
  bool check(double x, double y, double theta, std::string* source) const;
};

/// Loads nothing: `problem` is already read. Sets start and goal from the problem.
PlanningContext makePlanningContext(Problem problem, const PlanningOptions& options);

/// OMPL's x–y bounds for a box (what an SE2StateSpace takes).
::ompl::base::RealVectorBounds realVectorBounds(const Box2& box);

/// One planning run's result.
struct PlanOutcome {
  std::string planner;
  bool solved = false;  ///< an exact solution was found
  double solveSeconds = 0;
  double simplifySeconds = 0;
  std::vector<Pose2> path;   ///< the (simplified) solution's waypoints
  std::vector<Pose2> dense;  ///< the same path interpolated at the motion-check resolution
  double length = 0;         ///< in the space's distance
  bool pathValid = false;    ///< PathGeometric::check() of the final path
  std::uint64_t gridAnswers = 0, exactAnswers = 0;  ///< during solve + simplify
};

/// Throws std::runtime_error when the problem's start or goal is not a valid state: the
/// message names the problem file, which of the two (both when both are), its pose
/// (x, y, theta) and why (collides with an obstacle, or lies outside the volume). The verdict
/// is the exact one (FclCollisionChecker on the real geometry, and the space's bounds), never
/// the grid's. Without it OMPL only logs "Skipping invalid start state" and the planner fails
/// after its whole time limit for a reason the user is never told.
void checkStartAndGoal(const PlanningContext& context);
/// The same check and message for a problem alone, with no grid: `dmg plan` and `dmg bench`
/// call it before makePlanningContext, so that a bad start or goal is refused before a grid
/// build that can take minutes.
void checkStartAndGoal(const Problem& problem);

/// Plans with `planner` for up to `runtime` seconds, simplifies, checks the final path.
/// Calls checkStartAndGoal() first (and throws as it does).
///
/// `stop`, when set, ends planning and simplification early as soon as it returns true (the
/// Python module's Ctrl-C): OMPL calls it as often as its time limit, from the planner's
/// threads (several at once for prrt, cforest and aps), so it must be cheap and thread-safe,
/// e.g. the load of an atomic flag. A stopped solve is reported as OMPL left it (not solved
/// unless an exact solution was already found); a stopped simplification still makes the one
/// pass OMPL's simplifier always makes. Unset (the default, and `dmg plan`): the time limit
/// alone, exactly as before.
PlanOutcome solvePlan(PlanningContext& context, const std::string& planner, double runtime,
                      bool simplify = true, const std::function<bool()>& stop = {});

/// The grid cache path for a problem file and grid options.
std::string defaultGridCache(const std::string& problemPath, const GridSpec& spec);

}  // namespace dmg
