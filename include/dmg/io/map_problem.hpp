// A problem from a map and a robot, without a problem file: for what needs no start or goal
// (`dmg cspace` and `dmg render` with --map and --robot), and the planning problem of
// `dmg plan --map --robot --start --goal [--volume]`, which the Python module's plan() shares.
#pragma once

#include <optional>
#include <string>

#include "dmg/core/se2.hpp"
#include "dmg/io/world.hpp"

namespace dmg {

/// The world of `mapPath` (loadWorld) and the robot of `robotPath` (loadRobot), bounded by the
/// map's extent; no name, start, goal or planners. Throws as loadWorld and loadRobot.
Problem problemFromMap(const std::string& mapPath, const std::string& robotPath,
                       const WorldOptions& options = {});

/// How the arguments of mapPlanningProblem are called in its messages: the CLI's options
/// ("--start") or the Python keywords ("start").
struct MapProblemNames {
  std::string start = "--start", goal = "--goal", volume = "--volume";
};

/// problemFromMap's problem named "<map stem>+<robot stem>", with its source the map, the
/// given start and goal, and `volume` instead of the map's extent when given. Throws
/// std::invalid_argument naming the argument unless |x|, |y| and the volume's corners are
/// within kMaxProblemCoordinate and |θ| within kMaxHeading (dmg/core/planning_limits.hpp, the
/// .cfg reader's bounds), and the volume has min < max; θ is kept as given (not wrapped).
Problem mapPlanningProblem(const std::string& mapPath, const std::string& robotPath,
                           const std::optional<Pose2>& start, const std::optional<Pose2>& goal,
                           const std::optional<Box2>& volume, const MapProblemNames& names = {});

/// The stem of the default grid cache of a problem from a map (defaultGridCache appends
/// ".<cell>-<N>.dmgc"): beside the map and named after the robot too, so that two robots on one
/// map keep two grids.
std::string mapGridCacheStem(const std::string& mapPath, const std::string& robotPath);

}  // namespace dmg
