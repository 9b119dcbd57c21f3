// Robot descriptions in YAML, in the body frame (the reference point is the origin):
//   type: polygon   points: [[x, y], ...]   (simple, possibly non-convex, any orientation)
//   type: circle    radius: r
//   type: ellipse   a: semi-axis along body x, b: along body y
//   name: ...       (optional; default the file's stem)
// Curves become circumscribed polygons (geometry.hpp), so checks on them are conservative.
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "io/detail/world_detail.hpp"
#include "io/detail/yaml_fields.hpp"
#include "scene/detail/scene_checks.hpp"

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
    raw.push_back(
        circlePolygon(0, 0, f.positive(f.require(root, "radius", "a radius > 0"), "radius")));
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
  // The union, its check, positive area and (for an outline) no crossing edges: robotShape,
  // the path of robotFromPoints too (dmg/scene/shapes.hpp). A failure blames the key that
  // gave the shape.
  const char* field = type == "polygon" ? "points" : type == "circle" ? "radius" : "type";
  try {
    robot.shape = robotShape(raw, type == "polygon" ? &raw.front().outer : nullptr, field);
  } catch (const FieldError& e) {
    f.fail(e.field, root[field], e.what());
  }
  return robot;
}

}  // namespace dmg::detail
