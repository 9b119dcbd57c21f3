// C-space grids (dmg/cspace/cspace.hpp): build, save, load, the spec, and the classes and
// overlap values as read-only NumPy arrays.
//
// Lifetimes: a grid is held by a std::shared_ptr (its Python object, every Checker made from
// it, and every overlap view share it), so a view stays valid after `del grid`. The overlap
// view is zero-copy (the array's base is the grid); the classes are packed 2 bits per sample,
// so classes() unpacks them into a new array (one byte per sample).
//
// build_grid takes `dmg cspace`'s options under their snake_case names and ranges. Defaults
// are the CLI's but for two that this module had before them, kept so that no caller's grid
// changes: orientations=144 (the CLI's 72) and overlap=False (the CLI stores c unless
// --no-overlap), which is also what a LiveGrid needs. The progress bar is the library's
// (core/progress.hpp), drawn by the build's workers while the GIL is released.
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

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

/// progress: None = on when stderr is a terminal (the library's rule), True = always (a pipe,
/// a file, a notebook's captured stderr), False = never.
void setProgress(CspaceOptions& o, const py::object& progress) {
  if (progress.is_none()) {
    o.progress = true, o.progressAlways = false;
  } else if (py::isinstance<py::bool_>(progress)) {
    o.progress = progress.cast<bool>(), o.progressAlways = o.progress;
  } else {
    throw py::type_error("option 'progress': expected None (on a terminal), True or False, got " +
                         py::repr(progress).cast<std::string>());
  }
}

/// rim: (V, k), two numbers (each >= 1: the library's checkOptions says so, naming V or k).
std::array<double, 2> rimOf(const py::object& rim) {
  const auto refuse = [&] {
    return py::value_error("option 'rim': expected (V, k), two numbers >= 1 (1, 1: no rim), got " +
                           py::repr(rim).cast<std::string>());
  };
  if (!py::isinstance<py::sequence>(rim) || py::isinstance<py::str>(rim) || py::len(rim) != 2)
    throw refuse();
  std::array<double, 2> v{};
  for (std::size_t i = 0; i < 2; ++i) {
    try {
      v[i] = py::object(rim[py::int_(i)]).cast<double>();  // anything with __float__
    } catch (const py::cast_error&) {
      throw refuse();
    }
  }
  return v;
}

struct BuildArgs {
  std::optional<std::array<double, 4>> bounds;
  double cell = 0;
  int orientations = 0;
  std::string method;
  int nphi = 0;
  std::array<double, 2> rim{};
  double margin = 0, memoryLimit = 0;
  bool overlap = false;
  unsigned threads = 0;
  py::object progress;
};

/// The CLI's options, validated here where the CLI's parser validates them (the same ranges),
/// and by the library for everything that depends on the map and robot (its messages name the
/// option too: "option 'margin': 0.01 m is below the worst-case displacement ...").
GridPtr build(const World& world, const Robot& robot, const BuildArgs& a) {
  CspaceOptions o;
  o.cell = finiteIn("cell", a.cell, 0, 1e6, "a cell size in metres (0: the longer side / 512)");
  o.orientations = a.orientations;  // 1..4096: cspaceGrid's message
  o.method = parseOverlapMethod(a.method);
  if (a.nphi < 0 || a.nphi > 100000)
    throw py::value_error(
        "option 'nphi': expected polar angles per rotation step in [0, 100000] "
        "(0: automatic), got " +
        std::to_string(a.nphi));
  o.nphi = a.nphi;
  o.rimValue = a.rim[0], o.rimScale = a.rim[1];  // >= 1 each: checkOptions' messages
  o.margin = finiteIn("margin", a.margin, 0, 1e6, "a band margin in metres (0: the worst case)");
  const double gib = finiteIn("memory_limit", a.memoryLimit, 0, 1e6, "GiB (0: 80% of available)");
  o.memoryLimit = memoryLimitFromGiB(gib);
  o.storeOverlap = a.overlap;
  o.threads = a.threads;
  setProgress(o, a.progress);
  const Box2 box = a.bounds ? Box2{(*a.bounds)[0], (*a.bounds)[1], (*a.bounds)[2], (*a.bounds)[3]}
                            : world.extent;
  try {
    // The bar is drawn by the build's worker threads on stderr (fd 2), so the GIL is free while
    // it is drawn and other Python threads run.
    py::gil_scoped_release release;
    return std::make_shared<OverlapGrid>(buildOverlapGrid(world, robot, box, o));
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {  // the memory limit: "the grid ... needs ..."
    PyErr_SetString(PyExc_MemoryError, e.what());
    throw py::error_already_set();
  }
}

}  // namespace

void bindGrids(py::module_& m) {
  py::class_<GridSpec>(m, "GridSpec",
                       "The sampling of a grid: nx x ny cells of side `cell` times N orientations")
      .def_readonly("nx", &GridSpec::nx)
      .def_readonly("ny", &GridSpec::ny)
      .def_readonly("orientations", &GridSpec::orientations)
      .def_readonly("cell", &GridSpec::cell)
      .def_property_readonly(
          "origin", [](const GridSpec& g) { return py::make_tuple(g.originX, g.originY); },
          "world (x, y) of the centre of cell (0, 0)")
      .def("__repr__", [](const GridSpec& g) { return "<dmg.GridSpec " + g.describe() + ">"; });

  py::class_<OverlapGrid, GridPtr>(m, "Grid", "A C-space grid (immutable; thread-safe)")
      .def_property_readonly("spec", [](const OverlapGrid& g) { return g.spec(); })
      .def_property_readonly("has_overlap", &OverlapGrid::hasOverlap)
      .def_property_readonly("margin", [](const OverlapGrid& g) { return g.info().margin; })
      .def("class_fractions", &OverlapGrid::classFractions,
           "(free, band, collision) fractions of the samples")
      .def("classes", &classesOf,
           "The classes (0 free, 1 band, 2 collision), uint8 (N, ny, nx), read-only; a copy (the "
           "grid packs them 2 bits per sample)")
      .def(
          "overlap", [](py::object self) { return overlapView(self.cast<GridPtr>(), self); },
          "The overlap values c, float32 (N, ny, nx), a read-only view without a copy that keeps "
          "the grid alive")
      .def(
          "save",
          [](const OverlapGrid& g, const std::string& path) {
            writingFile([&] { saveOverlapGrid(path, g); });
          },
          py::arg("path"))
      .def("__repr__",
           [](const OverlapGrid& g) { return "<dmg.Grid " + g.spec().describe() + ">"; });

  m.def(
      "build_grid",
      [](const World& world, const Robot& robot, std::optional<std::array<double, 4>> bounds,
         double cell, int orientations, bool overlap, unsigned threads, const std::string& method,
         int nphi, const py::object& rim, double margin, double memoryLimit, py::object progress) {
        return build(world, robot,
                     BuildArgs{bounds, cell, orientations, method, nphi, rimOf(rim), margin,
                               memoryLimit, overlap, threads, std::move(progress)});
      },
      py::arg("world"), py::arg("robot"), py::arg("bounds") = py::none(), py::arg("cell") = 0.0,
      py::arg("orientations") = 144, py::arg("overlap") = false, py::arg("threads") = 0u,
      py::kw_only(), py::arg("method") = "rotate", py::arg("nphi") = 0,
      py::arg("rim") = py::make_tuple(1.0, 1.0), py::arg("margin") = 0.0,
      py::arg("memory_limit") = 0.0, py::arg("progress") = py::none(),
      "Builds the C-space grid (dmg cspace's options):\n"
      "  bounds (min_x, min_y, max_x, max_y): default the world's extent\n"
      "  cell: metres, 0 = the longer side / 512; orientations: N in 1..4096\n"
      "  overlap: keep c (float32 per sample) besides the classes (LiveGrid needs False)\n"
      "  threads: 0 = all hardware threads\n"
      "  method: 'rotate' (Kavraki 1995), 'dmg' (the paper's), 'direct' (the sum; small grids)\n"
      "  nphi: dmg only, polar angles per rotation step, 0 = automatic\n"
      "  rim (V, k): weight V >= 1 between the robot and its copy scaled by 1/k, k >= 1\n"
      "  margin: the band's margin in metres, 0 = the worst-case displacement (not less)\n"
      "  memory_limit: GiB the build may use, 0 = 80% of available (MemoryError above it)\n"
      "  progress: None = a bar on stderr when it is a terminal, True = always, False = never");
  m.def(
      "load_grid",
      [](const std::string& path) {
        return readingFile(path,
                           [&] { return std::make_shared<OverlapGrid>(loadOverlapGrid(path)); });
      },
      py::arg("path"), "A grid file (.dmgc), memory-mapped and checked");
}

}  // namespace dmg::python
