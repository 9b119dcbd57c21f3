// C-space grids (dmg/cspace/cspace.hpp): build, save, load, the spec, and the classes and
// overlap values as read-only NumPy arrays.
//
// Lifetimes: a grid is held by a std::shared_ptr (its Python object, every Checker made from
// it, and every overlap view share it), so a view stays valid after `del grid`. The overlap
// view is zero-copy (the array's base is the grid); the classes are packed 2 bits per sample,
// so classes() unpacks them into a new array (one byte per sample).
#include <pybind11/stl.h>

#include <array>
#include <memory>
#include <optional>

#include "bindings.hpp"
#include "dmg/cspace/cspace.hpp"

namespace dmg::python {
namespace {

using GridPtr = std::shared_ptr<OverlapGrid>;

std::vector<py::ssize_t> gridShape(const GridSpec& g) { return {g.orientations, g.ny, g.nx}; }

py::array classesOf(const OverlapGrid& grid) {
  const GridSpec& g = grid.spec();
  py::array_t<std::uint8_t> out(gridShape(g));
  std::uint8_t* dst = out.mutable_data();
  const std::uint8_t* packed = grid.classData();
  const std::size_t n = g.size();
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) dst[i] = (packed[i / 4] >> (2 * (i % 4))) & 3u;
  }
  return readOnly(out);
}

py::array overlapView(const GridPtr& grid, py::handle self) {
  if (!grid->hasOverlap())
    throw py::value_error("grid has no overlap values (build it with overlap=True)");
  const GridSpec& g = grid->spec();
  // base = the grid's Python object: NumPy holds a reference to it as long as the view lives.
  return readOnly(py::array(py::dtype::of<float>(), gridShape(g), {}, grid->overlapData(), self));
}

GridPtr build(const World& world, const Robot& robot, const std::optional<std::array<double, 4>>& bounds,
              double cell, int orientations, bool overlap, unsigned threads) {
  const Box2 box = bounds ? Box2{(*bounds)[0], (*bounds)[1], (*bounds)[2], (*bounds)[3]} : world.extent;
  CspaceOptions o;
  o.cell = cell;
  o.orientations = orientations;
  o.storeOverlap = overlap;
  o.threads = threads;
  o.progress = false;  // a progress bar for Python is not done yet (docs/python.md)
  py::gil_scoped_release release;
  return std::make_shared<OverlapGrid>(buildOverlapGrid(world, robot, box, o));
}

}  // namespace

void bindGrids(py::module_& m) {
  py::class_<GridSpec>(m, "GridSpec", "The sampling of a grid: nx x ny cells of side `cell` times N orientations")
      .def_readonly("nx", &GridSpec::nx)
      .def_readonly("ny", &GridSpec::ny)
      .def_readonly("orientations", &GridSpec::orientations)
      .def_readonly("cell", &GridSpec::cell)
      .def_property_readonly("origin", [](const GridSpec& g) { return py::make_tuple(g.originX, g.originY); },
                             "world (x, y) of the centre of cell (0, 0)")
      .def("__repr__", [](const GridSpec& g) { return "<dmg.GridSpec " + g.describe() + ">"; });

  py::class_<OverlapGrid, GridPtr>(m, "Grid", "A C-space grid (immutable; thread-safe)")
      .def_property_readonly("spec", [](const OverlapGrid& g) { return g.spec(); })
      .def_property_readonly("has_overlap", &OverlapGrid::hasOverlap)
      .def_property_readonly("margin", [](const OverlapGrid& g) { return g.info().margin; })
      .def("class_fractions", &OverlapGrid::classFractions, "(free, band, collision) fractions of the samples")
      .def("classes", &classesOf,
           "The classes (0 free, 1 band, 2 collision), uint8 (N, ny, nx), read-only; a copy (the "
           "grid packs them 2 bits per sample)")
      .def("overlap",
           [](py::object self) { return overlapView(self.cast<GridPtr>(), self); },
           "The overlap values c, float32 (N, ny, nx), a read-only view without a copy that keeps "
           "the grid alive")
      .def("save",
           [](const OverlapGrid& g, const std::string& path) { writingFile([&] { saveOverlapGrid(path, g); }); },
           py::arg("path"))
      .def("__repr__", [](const OverlapGrid& g) { return "<dmg.Grid " + g.spec().describe() + ">"; });

  m.def("build_grid", &build, py::arg("world"), py::arg("robot"), py::arg("bounds") = py::none(),
        py::arg("cell") = 0.0, py::arg("orientations") = 144, py::arg("overlap") = false,
        py::arg("threads") = 0u,
        "Builds the C-space grid for bounds (min_x, min_y, max_x, max_y), default the world's "
        "extent; cell 0 = the longer side / 512; threads 0 = all");
  m.def("load_grid",
        [](const std::string& path) {
          return readingFile(path, [&] { return std::make_shared<OverlapGrid>(loadOverlapGrid(path)); });
        },
        py::arg("path"), "A grid file (.dmgc), memory-mapped and checked");
}

}  // namespace dmg::python
