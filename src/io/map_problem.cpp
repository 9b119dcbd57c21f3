#include "dmg/io/map_problem.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "dmg/core/number_list.hpp"
#include "dmg/core/planning_limits.hpp"

namespace dmg {

namespace {

bool withinCoordinates(double v) { return std::abs(v) <= kMaxProblemCoordinate; }

std::string numbers(std::initializer_list<double> v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : ", ") + shortestNumber(x);
  return "(" + out + ")";
}

Pose2 checkedPose(const Pose2& p, const std::string& name) {
  if (!(withinCoordinates(p.x) && withinCoordinates(p.y) && std::abs(p.theta) <= kMaxHeading))
    throw std::invalid_argument(
        name + ": expected x, y, theta with finite |x|, |y| <= 1e9 m and |theta| <= 1e6 rad, got " +
        numbers({p.x, p.y, p.theta}));
  return p;
}

}  // namespace

Problem problemFromMap(const std::string& mapPath, const std::string& robotPath,
                       const WorldOptions& options) {
  Problem p;
  p.world = loadWorld(mapPath, options);
  p.robot = loadRobot(robotPath);
  p.bounds = p.world.extent;
  return p;
}

Problem mapPlanningProblem(const std::string& mapPath, const std::string& robotPath,
                           const std::optional<Pose2>& start, const std::optional<Pose2>& goal,
                           const std::optional<Box2>& volume, const MapProblemNames& names) {
  // The cheap checks first: a bad pose should not cost reading a big map.
  if (start) checkedPose(*start, names.start);
  if (goal) checkedPose(*goal, names.goal);
  if (volume) {
    const Box2& b = *volume;
    if (!(b.minX < b.maxX && b.minY < b.maxY) || !withinCoordinates(b.minX) ||
        !withinCoordinates(b.minY) || !withinCoordinates(b.maxX) || !withinCoordinates(b.maxY))
      throw std::invalid_argument(
          names.volume +
          ": expected min_x, min_y, max_x, max_y with min_x < max_x and min_y < max_y "
          "within +-1e9 m, got " +
          numbers({b.minX, b.minY, b.maxX, b.maxY}));
  }
  Problem p = problemFromMap(mapPath, robotPath);
  p.name = std::filesystem::path(mapPath).stem().string() + "+" +
           std::filesystem::path(robotPath).stem().string();
  p.source = mapPath;
  if (start) p.start = *start;
  if (goal) p.goal = *goal;
  if (volume) p.bounds = *volume;
  return p;
}

std::string mapGridCacheStem(const std::string& mapPath, const std::string& robotPath) {
  return mapPath + "." + std::filesystem::path(robotPath).stem().string();
}

}  // namespace dmg
