// Polygon worlds and robot shapes: the normalisation and checks shared by the in-memory
// builders (dmg/scene/shapes.hpp) and the polygon-world and robot file readers.
#include "dmg/scene/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "scene/detail/scene_checks.hpp"

namespace dmg {
namespace detail {

namespace {

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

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
      const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
                o4 = orient(c, d, b);
      if ((o1 != o2 && o3 != o4) || (o1 == 0 && onSegment(a, b, c)) ||
          (o2 == 0 && onSegment(a, b, d)) || (o3 == 0 && onSegment(c, d, a)) ||
          (o4 == 0 && onSegment(c, d, b)))
        return {i, j};
    }
  }
  return {n, n};
}

}  // namespace

void checkRingPoints(const Ring& ring, const std::string& field) {
  // The file readers' wording (YamlFields::ring and ::number), which these checks repeat for
  // rings that come from memory.
  if (ring.size() < 3)
    throw FieldError(field, "expected a list of at least 3 points [x, y], got a list of " +
                                std::to_string(ring.size()));
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const double xy[2] = {ring[i].x, ring[i].y};
    for (int k = 0; k < 2; ++k)
      if (!std::isfinite(xy[k]))
        throw FieldError(field + "[" + std::to_string(i) + "][" + std::to_string(k) + "]",
                         "expected a finite number, got " + num(xy[k]));
  }
}

World polygonWorld(const PolygonSet& raw, const std::optional<Box2>& bounds) {
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const std::string field = "polygons[" + std::to_string(i) + "]";
    checkRingPoints(raw[i].outer, field + ".outer");
    for (std::size_t h = 0; h < raw[i].holes.size(); ++h)
      checkRingPoints(raw[i].holes[h], field + ".holes[" + std::to_string(h) + "]");
  }
  World world;
  try {
    world.obstacles = verifiedUnion(raw);
  } catch (const std::exception& e) {
    throw FieldError("polygons", std::string("invalid polygons: ") + e.what());
  }
  if (bounds) {
    const Box2& b = *bounds;
    for (double v : {b.minX, b.minY, b.maxX, b.maxY})
      if (!std::isfinite(v)) throw FieldError("bounds", "expected finite numbers, got " + num(v));
    if (!(b.minX < b.maxX && b.minY < b.maxY))
      throw FieldError("bounds", "expected min_x < max_x and min_y < max_y");
    world.extent = b;
  } else {
    if (world.obstacles.empty())
      throw FieldError("bounds", "missing; expected bounds when there are no obstacles");
    world.extent = dmg::bounds(world.obstacles);
  }
  return world;
}

PolygonSet robotShape(const PolygonSet& raw, const Ring* outline, const std::string& field) {
  if (outline) checkRingPoints(*outline, field);
  PolygonSet shape;
  try {
    shape = verifiedUnion(raw);
  } catch (const std::exception& e) {
    throw FieldError(field, std::string("invalid shape: ") + e.what());
  }
  if (shape.empty() || !(area(shape) > 0))
    throw FieldError(field, "expected a shape of positive area");
  // A robot outline that crosses itself is almost always a vertex-order mistake; repairing it
  // (as obstacles are) would plan for a shape the user did not mean, so it is refused.
  if (outline && !enclosesOnce(*outline, shape)) {
    const auto [i, j] = crossingEdges(*outline);
    const std::string where = i < outline->size()
                                  ? " (edges " + std::to_string(i) + " and " + std::to_string(j) +
                                        " cross, edge k running from point k to point k+1)"
                                  : "";
    throw FieldError(field, "expected a simple polygon whose edges do not cross" + where);
  }
  return shape;
}

}  // namespace detail

World worldFromPolygons(const PolygonSet& polygons, const std::optional<Box2>& bounds) {
  try {
    World w = detail::polygonWorld(polygons, bounds);
    w.source = "polygons";
    return w;
  } catch (const detail::FieldError& e) {
    detail::throwNamed("polygon world", e);
  }
}

Robot robotFromPoints(const Ring& points, const std::string& name) {
  Robot robot;
  try {
    robot.shape = detail::robotShape(PolygonSet{Polygon{points, {}}}, &points, "points");
  } catch (const detail::FieldError& e) {
    detail::throwNamed("robot", e);
  }
  robot.name = name;
  robot.source = "points";
  return robot;
}

}  // namespace dmg
