// Worlds, robots and problems: from files (dmg/io/world.hpp) or from NumPy arrays
// (dmg/scene/occupancy_grid.hpp, dmg/scene/shapes.hpp).
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <optional>

#include "bindings.hpp"
#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"
#include "dmg/scene/occupancy_grid.hpp"
#include "dmg/scene/problem.hpp"
#include "dmg/scene/shapes.hpp"

namespace dmg::python {
namespace {

py::tuple boxTuple(const Box2& b) { return py::make_tuple(b.minX, b.minY, b.maxX, b.maxY); }
py::tuple poseTuple(const Pose2& p) { return py::make_tuple(p.x, p.y, p.theta); }

World worldFromOccupancy(const py::array& cells, double resolution,
                         const std::array<double, 3>& origin, bool unknownIsObstacle,
                         int occupiedThreshold) {
  const bool int8 = cells.dtype().is(py::dtype::of<std::int8_t>());
  const bool uint8 = cells.dtype().is(py::dtype::of<std::uint8_t>());
  if (!int8 && !uint8)
    throw py::value_error("world_from_occupancy: expected an int8 or uint8 array, got dtype " +
                          py::str(cells.dtype()).cast<std::string>());
  if (cells.ndim() != 2)
    throw py::value_error("world_from_occupancy: expected a 2-D array (rows, columns), got shape " +
                          shapeText(cells));
  requireContiguous(cells, "world_from_occupancy");
  OccupancyGridInfo info;
  info.height = cells.shape(0);
  info.width = cells.shape(1);
  info.resolution = resolution;
  info.originX = origin[0], info.originY = origin[1], info.originYaw = origin[2];
  OccupancyGridOptions options;
  options.unknownIsObstacle = unknownIsObstacle;
  options.occupiedThreshold = occupiedThreshold;
  const std::size_t n = static_cast<std::size_t>(cells.size());
  const void* data = cells.data();
  py::gil_scoped_release release;  // the array is kept alive by the caller's reference
  return int8 ? worldFromOccupancyGrid(static_cast<const std::int8_t*>(data), n, info, options)
              : worldFromOccupancyGrid(static_cast<const std::uint8_t*>(data), n, info, options);
}

Robot robotFromArray(const py::array& points, const std::string& name) {
  if (!points.dtype().is(py::dtype::of<double>()))
    throw py::value_error("robot_from_points: expected a float64 array, got dtype " +
                          py::str(points.dtype()).cast<std::string>());
  if (points.ndim() != 2 || points.shape(1) != 2)
    throw py::value_error(
        "robot_from_points: expected an (n, 2) array of outline points, got shape " +
        shapeText(points));
  requireContiguous(points, "robot_from_points");
  const double* p = static_cast<const double*>(points.data());
  Ring ring(static_cast<std::size_t>(points.shape(0)));
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = {p[2 * i], p[2 * i + 1]};
  return robotFromPoints(ring, name);
}

/// One ring of world_from_polygons: a float64 (k, 2) C-contiguous array, as robot_from_points
/// takes (`where` names it in messages: "polygons[2][1]").
Ring ringFromArray(const py::handle& item, const std::string& where) {
  if (!py::isinstance<py::array>(item))
    throw py::value_error("world_from_polygons: " + where +
                          ": expected a float64 array of shape (k, 2), got " +
                          py::str(py::type::of(item)).cast<std::string>());
  const py::array a = py::reinterpret_borrow<py::array>(item);
  if (!a.dtype().is(py::dtype::of<double>()))
    throw py::value_error("world_from_polygons: " + where +
                          ": expected a float64 array, got dtype " +
                          py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw py::value_error("world_from_polygons: " + where +
                          ": expected a (k, 2) array of points, got shape " + shapeText(a));
  requireContiguous(a, ("world_from_polygons: " + where).c_str());
  const double* p = static_cast<const double*>(a.data());
  Ring ring(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = {p[2 * i], p[2 * i + 1]};
  return ring;
}

// polygons: a list whose items are an outer ring (an array), or a list/tuple [outer, hole, ...]
// of arrays, as the polygon YAML's `outer:` and `holes:` (dmg/scene/shapes.hpp).
World worldFromArrays(const py::sequence& polygons,
                      const std::optional<std::array<double, 4>>& bounds) {
  if (py::isinstance<py::array>(polygons))
    throw py::value_error(
        "world_from_polygons: polygons: expected a list of polygons (arrays, or lists "
        "[outer, hole, ...] of arrays), got an array (wrap one polygon in a list)");
  PolygonSet set;
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const py::object item = polygons[i];
    const std::string where = "polygons[" + std::to_string(i) + "]";
    Polygon poly;
    if (py::isinstance<py::array>(item)) {
      poly.outer = ringFromArray(item, where);
    } else if (py::isinstance<py::list>(item) || py::isinstance<py::tuple>(item)) {
      const py::sequence rings = py::reinterpret_borrow<py::sequence>(item);
      if (rings.size() == 0)
        throw py::value_error("world_from_polygons: " + where +
                              ": expected [outer, hole, ...], got an empty list");
      poly.outer = ringFromArray(rings[0], where + "[0]");
      for (std::size_t k = 1; k < rings.size(); ++k)
        poly.holes.push_back(ringFromArray(rings[k], where + "[" + std::to_string(k) + "]"));
    } else {
      throw py::value_error("world_from_polygons: " + where +
                            ": expected a (k, 2) float64 array or a list "
                            "[outer, hole, ...] of them, got " +
                            py::str(py::type::of(item)).cast<std::string>());
    }
    set.push_back(std::move(poly));
  }
  std::optional<Box2> box;
  if (bounds) box = Box2{(*bounds)[0], (*bounds)[1], (*bounds)[2], (*bounds)[3]};
  py::gil_scoped_release release;  // the union of many polygons takes a while
  return worldFromPolygons(set, box);
}

}  // namespace

void bindScenes(py::module_& m) {
  py::class_<World>(m, "World", "Planar obstacles (immutable once made)")
      .def_property_readonly("source", [](const World& w) { return w.source; })
      .def_property_readonly(
          "extent", [](const World& w) { return boxTuple(w.extent); },
          "(min_x, min_y, max_x, max_y): the map's own extent")
      .def_property_readonly("polygon_count", [](const World& w) { return w.obstacles.size(); })
      .def_property_readonly(
          "area", [](const World& w) { return area(w.obstacles); }, "obstacle area, m^2")
      .def("__repr__", [](const World& w) {
        return "<dmg.World " + std::to_string(w.obstacles.size()) + " polygons from '" + w.source +
               "'>";
      });
  py::class_<Robot>(m, "Robot", "A planar rigid robot in its body frame (immutable once made)")
      .def_property_readonly("name", [](const Robot& r) { return r.name; })
      .def_property_readonly("source", [](const Robot& r) { return r.source; })
      .def_property_readonly("area", [](const Robot& r) { return area(r.shape); })
      .def_property_readonly(
          "radius", [](const Robot& r) { return maxRadius(r.shape); },
          "the farthest point from the reference point, m")
      .def("__repr__",
           [](const Robot& r) { return "<dmg.Robot '" + r.name + "' from '" + r.source + "'>"; });
  py::class_<Problem>(m, "Problem", "An OMPL.app-style problem: world, robot, bounds, start, goal")
      .def_property_readonly("name", [](const Problem& p) { return p.name; })
      .def_property_readonly("source", [](const Problem& p) { return p.source; })
      .def_readonly("world", &Problem::world)
      .def_readonly("robot", &Problem::robot)
      .def_property_readonly(
          "bounds", [](const Problem& p) { return boxTuple(p.bounds); },
          "(min_x, min_y, max_x, max_y) of the state space")
      .def_property_readonly("start", [](const Problem& p) { return poseTuple(p.start); })
      .def_property_readonly("goal", [](const Problem& p) { return poseTuple(p.goal); });

  m.def(
      "load_world",
      [](const std::string& path, bool unknownIsObstacle) {
        WorldOptions o;
        o.unknownIsObstacle = unknownIsObstacle;
        return readingFile(path, [&] { return loadWorld(path, o); });
      },
      py::arg("path"), py::arg("unknown_is_obstacle") = true,
      "A world from a ROS map .yaml, a polygon world .yaml or a COLLADA .dae");
  m.def(
      "load_robot",
      [](const std::string& path) { return readingFile(path, [&] { return loadRobot(path); }); },
      py::arg("path"), "A robot from a robot .yaml (polygon, circle, ellipse) or a .dae mesh");
  m.def(
      "load_problem",
      [](const std::string& path, bool unknownIsObstacle) {
        WorldOptions o;
        o.unknownIsObstacle = unknownIsObstacle;
        return readingFile(path, [&] { return loadProblem(path, o); });
      },
      py::arg("path"), py::arg("unknown_is_obstacle") = true, "An OMPL.app-style problem .cfg");
  m.def("world_from_occupancy", &worldFromOccupancy, py::arg("cells"), py::arg("resolution"),
        py::arg("origin") = std::array<double, 3>{0, 0, 0}, py::arg("unknown_is_obstacle") = true,
        py::arg("occupied_threshold") = kOccupiedCellValue,
        "A world from a 2-D int8 (-1 unknown) or uint8 (255 unknown) array of 0..100 occupancy "
        "values, nav_msgs/OccupancyGrid's meaning: ROW 0 AT THE ORIGIN (flip an image first), "
        "origin = (x, y, yaw) of cell (0, 0)'s outer corner");
  m.def("world_from_polygons", &worldFromArrays, py::arg("polygons"),
        py::arg("bounds") = py::none(),
        "A world from polygons in world coordinates: a list whose items are (k, 2) float64 arrays "
        "(outer rings) or lists [outer, hole, ...] of them, in any orientation; overlaps are "
        "united and a self-crossing ring is the union of its lobes (worldFromPolygons, as the "
        "polygon world .yaml). bounds = (min_x, min_y, max_x, max_y) is the extent (default: the "
        "obstacles' bounding box). Bad input raises ValueError with the library's message");
  m.def("robot_from_points", &robotFromArray, py::arg("points"), py::arg("name") = "",
        "A polygon robot from its (n, 2) float64 outline in the body frame");
}

}  // namespace dmg::python
