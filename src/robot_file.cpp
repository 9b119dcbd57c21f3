// Robot descriptions in YAML, in the body frame (the reference point is the origin):
//   type: polygon   points: [[x, y], ...]   (simple, possibly non-convex, any orientation)
//   type: circle    radius: r
//   type: ellipse   a: semi-axis along body x, b: along body y
//   name: ...       (optional; default the file's stem)
// Curves become circumscribed polygons (geometry.hpp), so checks on them are conservative.
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

#include "world_detail.hpp"
#include "yaml_fields.hpp"

namespace dmg::detail {

Robot loadRobotYaml(const std::string& path, const YAML::Node& root) {
  const YamlFields f(path);
  if (!root.IsMap())
    f.fail("", root, "expected a robot mapping with 'type' (polygon, circle or ellipse)");
  const YAML::Node typeNode = f.require(root, "type", "polygon, circle or ellipse");
  const std::string type = f.text(typeNode, "type");
  PolygonSet raw;
  if (type == "polygon") {
    f.checkKeys(root, "", {"type", "name", "points"}, "a polygon robot");
    Polygon poly;
    poly.outer = f.ring(f.require(root, "points", "a list of at least 3 points [x, y]"), "points");
    raw.push_back(std::move(poly));
  } else if (type == "circle") {
    f.checkKeys(root, "", {"type", "name", "radius"}, "a circle robot");
    raw.push_back(circlePolygon(0, 0, f.positive(f.require(root, "radius", "a radius > 0"), "radius")));
  } else if (type == "ellipse") {
    f.checkKeys(root, "", {"type", "name", "a", "b"}, "an ellipse robot");
    const double a = f.positive(f.require(root, "a", "the semi-axis along x, > 0"), "a");
    const double b = f.positive(f.require(root, "b", "the semi-axis along y, > 0"), "b");
    raw.push_back(ellipsePolygon(a, b));
  } else {
    f.fail("type", typeNode, "expected polygon, circle or ellipse, got '" + type + "'");
  }
  Robot robot;
  robot.source = path;
  if (f.has(root, "name")) robot.name = f.text(root["name"], "name");
  try {
    robot.shape = normalize(raw);
  } catch (const std::exception& e) {
    f.fail(type == "polygon" ? "points" : "", root, std::string("invalid shape: ") + e.what());
  }
  if (robot.shape.empty() || !(area(robot.shape) > 0))
    f.fail(type == "polygon" ? "points" : "type", root, "expected a shape of positive area");
  return robot;
}

}  // namespace dmg::detail
