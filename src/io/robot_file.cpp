// Robot descriptions in YAML, in the body frame (the reference point is the origin):
//   type: polygon   points: [[x, y], ...]   (simple, possibly non-convex, any orientation)
//   type: circle    radius: r
//   type: ellipse   a: semi-axis along body x, b: along body y
//   name: ...       (optional; default the file's stem)
// Curves become circumscribed polygons (geometry.hpp), so checks on them are conservative.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "io/detail/world_detail.hpp"
#include "io/detail/yaml_fields.hpp"

namespace dmg::detail {

namespace {

/// The outline encloses each point of its region once, as a simple polygon does: the
/// magnitude of its signed (shoelace) area equals the area of the region it winds around
/// (normalize()'s non-zero rule). A crossing makes them differ — a bow-tie has signed area 0
/// and region 2 — while the test costs only the union of one ring.
bool enclosesOnce(const Ring& outline, const PolygonSet& region) {
  const double signedArea = area(Polygon{outline, {}});
  const double regionArea = area(region);
  return std::abs(signedArea - regionArea) <= 1e-9 * std::max(regionArea, 1e-300);
}

/// The first pair of non-adjacent edges that share a point, for the error message (quadratic:
/// only for outlines of up to 4096 points).
std::pair<std::size_t, std::size_t> crossingEdges(const Ring& r) {
  const std::size_t n = r.size();
  const auto orient = [](Point2 a, Point2 b, Point2 c) {
    const double v = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    return (v > 0) - (v < 0);
  };
  const auto onSegment = [](Point2 a, Point2 b, Point2 p) {
    return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
           p.y <= std::max(a.y, b.y);
  };
  for (std::size_t i = 0; i < n && n <= 4096; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      const Point2 a = r[i], b = r[(i + 1) % n], c = r[j], d = r[(j + 1) % n];
      const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
      if ((o1 != o2 && o3 != o4) || (o1 == 0 && onSegment(a, b, c)) ||
          (o2 == 0 && onSegment(a, b, d)) || (o3 == 0 && onSegment(c, d, a)) ||
          (o4 == 0 && onSegment(c, d, b)))
        return {i, j};
    }
  }
  return {n, n};
}

}  // namespace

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
    robot.shape = verifiedUnion(raw);
  } catch (const std::exception& e) {
    f.fail(type == "polygon" ? "points" : "", root, std::string("invalid shape: ") + e.what());
  }
  if (robot.shape.empty() || !(area(robot.shape) > 0))
    f.fail(type == "polygon" ? "points" : "type", root, "expected a shape of positive area");
  // A robot outline that crosses itself is almost always a vertex-order mistake; repairing it
  // (as obstacles are) would plan for a shape the user did not mean, so it is refused.
  if (type == "polygon" && !enclosesOnce(raw.front().outer, robot.shape)) {
    const auto [i, j] = crossingEdges(raw.front().outer);
    const std::string where = i < raw.front().outer.size()
                                  ? " (edges " + std::to_string(i) + " and " + std::to_string(j) +
                                        " cross, edge k running from point k to point k+1)"
                                  : "";
    f.fail("points", root["points"], "expected a simple polygon whose edges do not cross" + where);
  }
  return robot;
}

}  // namespace dmg::detail
