// Polygon worlds in YAML: obstacles drawn directly in world coordinates (metres).
//   polygons:
//     - outer: [[x, y], ...]          # any orientation, at least 3 points
//       holes: [[[x, y], ...], ...]   # optional
//   bounds: [min_x, min_y, max_x, max_y]   # optional; else the obstacles' bounding box
//   name: ...                              # optional
// Overlapping polygons are allowed: the world is their union (normalize()).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "io/detail/world_detail.hpp"
#include "io/detail/yaml_fields.hpp"
#include "scene/detail/scene_checks.hpp"

namespace dmg::detail {

World loadPolygonWorld(const std::string& path, const YAML::Node& root) {
  const YamlFields f(path);
  f.checkKeys(root, "", {"polygons", "bounds", "name"}, "a polygon world");
  const YAML::Node list = f.require(root, "polygons", "a list of {outer, holes}");
  if (!list.IsSequence())
    f.fail("polygons", list,
           "expected a list of {outer, holes}, got " + YamlFields::describe(list));
  PolygonSet raw;
  raw.reserve(list.size());
  // YAML aliases (`- *name`) give one node many times: a big polygon is read once and copied
  // (yaml-cpp takes ~0.2 s per 1e5 points). Only polygons of more than 64 outer points are
  // remembered, which keeps the identity tests few.
  std::vector<std::pair<YAML::Node, std::size_t>> big;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "polygons[" + std::to_string(i) + "]";
    const YAML::Node item = list[i];
    if (!item.IsMap())
      f.fail(field, item, "expected a mapping {outer, holes}, got " + YamlFields::describe(item));
    const auto seen =
        std::find_if(big.begin(), big.end(), [&](const auto& b) { return b.first.is(item); });
    if (seen != big.end()) {
      Polygon copy = raw[seen->second];
      raw.push_back(std::move(copy));
      continue;
    }
    f.checkKeys(item, field, {"outer", "holes"}, "a polygon");
    Polygon poly;
    poly.outer = f.ring(f.require(item, "outer", "a list of at least 3 points"), field + ".outer");
    if (f.has(item, "holes")) {
      const YAML::Node holes = item["holes"];
      if (!holes.IsSequence())
        f.fail(field + ".holes", holes,
               "expected a list of rings, got " + YamlFields::describe(holes));
      for (std::size_t h = 0; h < holes.size(); ++h)
        poly.holes.push_back(f.ring(holes[h], field + ".holes[" + std::to_string(h) + "]"));
    }
    if (poly.outer.size() > 64) big.emplace_back(item, raw.size());
    raw.push_back(std::move(poly));
  }
  std::optional<Box2> bounds;
  if (f.has(root, "bounds")) {
    const YAML::Node b = root["bounds"];
    if (!b.IsSequence() || b.size() != 4)
      f.fail("bounds", b, "expected [min_x, min_y, max_x, max_y], got " + YamlFields::describe(b));
    bounds = Box2{f.number(b[0], "bounds[0]"), f.number(b[1], "bounds[1]"),
                  f.number(b[2], "bounds[2]"), f.number(b[3], "bounds[3]")};
  }
  // The union, its check and the extent rule: polygonWorld, the path of worldFromPolygons
  // too (dmg/scene/shapes.hpp), its fields named after this file's keys.
  World world;
  try {
    world = polygonWorld(raw, bounds);
  } catch (const FieldError& e) {
    if (e.field == "bounds") f.fail("bounds", bounds ? root["bounds"] : root, e.what());
    f.fail(e.field, list, e.what());
  }
  world.source = path;
  return world;
}

}  // namespace dmg::detail
