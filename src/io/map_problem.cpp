#include "dmg/io/map_problem.hpp"

namespace dmg {

Problem problemFromMap(const std::string& mapPath, const std::string& robotPath, const WorldOptions& options) {
  Problem p;
  p.world = loadWorld(mapPath, options);
  p.robot = loadRobot(robotPath);
  p.bounds = p.world.extent;
  return p;
}

}  // namespace dmg
