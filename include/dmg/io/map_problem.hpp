// A problem from a map and a robot alone, for what needs no start or goal (`dmg cspace` and
// `dmg render` with --map and --robot instead of a problem file).
#pragma once

#include <string>

#include "dmg/io/world.hpp"

namespace dmg {

/// The world of `mapPath` (loadWorld) and the robot of `robotPath` (loadRobot), bounded by the
/// map's extent; no name, start, goal or planners. Throws as loadWorld and loadRobot.
Problem problemFromMap(const std::string& mapPath, const std::string& robotPath, const WorldOptions& options = {});

}  // namespace dmg
