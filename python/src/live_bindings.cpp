// dmg.LiveGrid: a map that changes while other threads check poses (dmg/ompl/se2/live_grid.hpp).
// update(new_world) makes the new world current: the grid is updated only where the change
// reaches, and the new scene is published whole. check(states) answers a whole batch from
// one scene, the one current when the call began, and can return that scene's version, so a
// caller knows which world every answer of the batch is for. update() and check() release
// the GIL; updates are serialised and checks never wait for them.
//
// dmg._bench holds benchmark hooks only (not an API): the per-state C++ loop of check() timed
// in C++ alone, so that python/bench/bench_check.py measures the Python call against the same
// loop in the same process.
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "batch_check.hpp"
#include "bindings.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/ompl/se2/live_grid.hpp"

namespace dmg::python {
namespace {

using LivePtr = std::shared_ptr<LiveGrid>;

py::dict reportDict(const LiveGrid::UpdateReport& r) {
  py::dict d;
  d["version"] = r.version;
  d["grid_seconds"] = r.gridSeconds;
  d["exact_seconds"] = r.exactSeconds;
  d["total_seconds"] = r.totalSeconds;
  d["polygons_removed"] = r.grid.polygonsRemoved;
  d["polygons_added"] = r.grid.polygonsAdded;
  d["rows_rasterized"] = r.grid.rowsRasterized;
  d["changed_pixels"] = r.grid.changedPixels;
  d["recomputed_samples"] = r.grid.recomputedSamples;
  d["changed_samples"] = r.grid.changedSamples;
  return d;
}

py::object check(const LiveGrid& live, const py::array& states, bool returnSource, unsigned threads,
                 bool returnVersion) {
  // One scene for the whole batch (held here, so an update may replace it meanwhile).
  std::shared_ptr<const GridScene> scene;
  {
    py::gil_scoped_release release;  // scene() takes a mutex an update may hold briefly
    scene = live.scene();
  }
  py::object answer = checkBatch(*scene, states, returnSource, threads);
  if (!returnVersion) return answer;
  if (returnSource) {
    py::tuple t = answer.cast<py::tuple>();
    return py::make_tuple(t[0], t[1], scene->version());
  }
  return py::make_tuple(answer, scene->version());
}

/// dmg._bench.check_loop_cpp: checkRows over all of `states` against live's current scene,
/// into a buffer allocated before the clock starts; (seconds, valid count).
py::tuple checkLoopCpp(const LiveGrid& live, const py::array& states) {
  long n = 0;
  const double* s = batchStates(states, n);
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(n) + 1);  // not vector<bool>
  bool* valid = reinterpret_cast<bool*>(buffer.data());
  double seconds = 0;
  long count = 0;
  {
    py::gil_scoped_release release;
    const std::shared_ptr<const GridScene> scene = live.scene();
    const auto start = std::chrono::steady_clock::now();
    checkRows(*scene, s, 0, n, valid, nullptr);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (long i = 0; i < n; ++i) count += valid[i];
  }
  return py::make_tuple(seconds, count);
}

}  // namespace

void bindLive(py::module_& m) {
  py::class_<LiveGrid, LivePtr>(
      m, "LiveGrid",
      "A grid whose world changes: update(new_world) replaces the scene whole while other "
      "threads check(); every batch answers from one world's scene")
      .def(py::init([](std::shared_ptr<OverlapGrid> grid, const World& world, const Robot& robot) {
             if (grid && grid->hasOverlap())  // GridUpdater's rule, in this module's words
               throw py::value_error(
                   "LiveGrid: the grid holds overlap values c, which a local update cannot "
                   "reproduce; build it with build_grid(..., overlap=False)");
             py::gil_scoped_release release;  // the updater's rasters and the band's index
             return std::make_shared<LiveGrid>(std::move(grid), world, robot);
           }),
           py::arg("grid"), py::arg("world"), py::arg("robot"),
           "grid: built for world and robot with overlap=False (ValueError otherwise)")
      .def(
          "update",
          [](LiveGrid& live, const World& world) {
            LiveGrid::UpdateReport r;
            {
              py::gil_scoped_release release;
              r = live.update(world);
            }
            return reportDict(r);
          },
          py::arg("new_world"),
          "Makes new_world current; returns a dict: version, grid_seconds, exact_seconds, "
          "total_seconds, polygons_removed, polygons_added, rows_rasterized, changed_pixels, "
          "recomputed_samples, changed_samples. On an error the current world stays")
      .def("check", &check, py::arg("states"), py::arg("return_source") = false,
           py::arg("threads") = 0u, py::arg("return_version") = false,
           "As Checker.check, from the scene current when the call began; with "
           "return_version=True the scene's version is appended: (valid, version) or "
           "(valid, source, version)")
      .def("version", &LiveGrid::version, "The current scene's version: 0, then +1 per update")
      .def(
          "grid",
          [](const LiveGrid& live) {
            return std::const_pointer_cast<OverlapGrid>(live.scene()->sharedGrid());
          },
          "The current world's grid")
      .def(
          "world",
          [](const LiveGrid& live) {
            py::gil_scoped_release release;  // waits for a running update
            return live.world();
          },
          "A copy of the current world")
      .def_property_readonly("robot", &LiveGrid::robot);

  py::module_ bench = m.def_submodule(
      "_bench", "Benchmark hooks (python/bench/bench_check.py), not part of the API");
  bench.def("check_loop_cpp", &checkLoopCpp, py::arg("live"), py::arg("states"),
            "(seconds, valid count): LiveGrid.check's per-state loop over states on one thread, "
            "timed in C++ alone (no Python call, no output array)");
}

}  // namespace dmg::python
