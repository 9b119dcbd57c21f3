// Which reader a world or robot file goes to, and the shared file helpers.
#include "dmg/io/world.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/detail/world_detail.hpp"
#include "io/detail/yaml_fields.hpp"

namespace dmg {

namespace detail {

std::string extensionOf(const std::string& path) {
  const auto slash = path.find_last_of("/\\");
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string resolveRelative(const std::string& baseFile, const std::string& relative) {
  if (!relative.empty() && relative[0] == '/') return relative;
  const auto slash = baseFile.find_last_of('/');
  if (slash == std::string::npos) return relative;
  return baseFile.substr(0, slash + 1) + relative;
}

YAML::Node loadYamlFile(const std::string& path) {
  constexpr std::size_t kMaxYamlBytes = std::size_t{64} << 20;  // descriptions, not data
  // Only a regular file (core/detail/input_file.hpp); duplicate keys, deep nesting and alias
  // bombs refused for every world and robot reader at once (yaml_fields.hpp).
  return parseYamlDocument(readTextFile(path, kMaxYamlBytes, "YAML file"), path);
}

}  // namespace detail

World loadWorld(const std::string& path, const WorldOptions& options) {
  const std::string ext = detail::extensionOf(path);
  if (ext == "dae") {
    World world;
    world.source = path;
    world.obstacles = detail::loadColladaOutline(path, nullptr);
    world.extent = bounds(world.obstacles);
    return world;
  }
  if (ext != "yaml" && ext != "yml")
    throw std::runtime_error(path +
                             ": expected a world file ending in .yaml, .yml (ROS map or "
                             "polygon world) or .dae (COLLADA), got '." +
                             ext + "'");
  const YAML::Node root = detail::loadYamlFile(path);
  try {
    if (!root.IsMap())
      throw std::runtime_error(path +
                               ": expected a mapping with 'image' (ROS map) or "
                               "'polygons' (polygon world)");
    if (root["image"]) return detail::loadRosMap(path, root, options);
    if (root["polygons"]) return detail::loadPolygonWorld(path, root);
    throw std::runtime_error(path +
                             ": field 'image' or 'polygons': missing; expected a ROS "
                             "map (image: ...) or a polygon world (polygons: ...)");
  } catch (const YAML::Exception& e) {  // anything the field checks did not anticipate
    throw std::runtime_error(path + ": malformed world description: " + e.what());
  }
}

Robot loadRobot(const std::string& path) {
  const std::string ext = detail::extensionOf(path);
  Robot robot;
  if (ext == "dae") {
    Point2 ref;
    const PolygonSet outline = detail::loadColladaOutline(path, &ref);
    // OMPL.app's reference point (the mean of the imported vertices) becomes the origin.
    robot.shape = transformed(outline, Pose2{-ref.x, -ref.y, 0.0});
    robot.source = path;
  } else if (ext == "yaml" || ext == "yml") {
    const YAML::Node root = detail::loadYamlFile(path);
    try {
      robot = detail::loadRobotYaml(path, root);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(path + ": malformed robot description: " + e.what());
    }
  } else {
    throw std::runtime_error(path +
                             ": expected a robot file ending in .yaml, .yml or .dae, "
                             "got '." +
                             ext + "'");
  }
  if (robot.name.empty()) robot.name = detail::fileStem(path);
  return robot;
}

}  // namespace dmg
