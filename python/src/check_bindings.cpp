// Batched validity checks: dmg.Checker wraps a GridScene (dmg/ompl/se2/grid_scene.hpp), the
// grid plus the exact check of its band, with no OMPL space.
//
// check(states) (batch_check.hpp) takes an (n, 3) C-contiguous float64 array of (x, y, θ) and
// refuses anything else with ValueError (no silent conversion or copy: the message says how to
// convert). It releases the GIL and splits the batch over the hardware threads (the library's
// parallelFor) when it is big enough to pay for them; the scene is immutable, so several Python
// threads may call it at once. A pose with a NaN or infinite coordinate is invalid (the scene's
// rule).
//
// clearance(states) takes the same arrays and gives GridScene::clearance per state (the
// distance to the obstacles, 0 in collision, capped at the scene's clearanceReach), or the
// planar checker's distance up to a reach the caller names.
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "batch_check.hpp"
#include "bindings.hpp"
#include "core/detail/parallel.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/ompl/se2/grid_scene.hpp"

namespace dmg::python {
namespace {

/// The same for clearance(), an exact local search of 0.3-1.1 µs per state on the bundled
/// mazes (python/bench/bench_clearance.py): a chunk of this size takes 0.6-2 ms.
constexpr long kClearancesPerThread = 2048;

struct Checker {
  std::shared_ptr<const GridScene> scene;
};

py::object check(const Checker& c, const py::array& states, bool returnSource, unsigned threads) {
  return checkBatch(*c.scene, states, returnSource, threads);
}

// reach None: GridScene::clearance (capped at the scene's clearanceReach); a number: the
// planar checker's clearance searched up to it (+inf: exact at any distance). A pose with a
// non-finite coordinate gets 0, as an invalid one does (GridScene::clearance's rule, which
// the planar checker does not have: its placement of a NaN pose decides nothing).
py::array_t<double> clearance(const Checker& c, const py::array& states,
                              std::optional<double> reach, unsigned threads) {
  if (reach && !(*reach > 0))
    throw py::value_error(
        "reach: expected a distance > 0 in metres (or math.inf, or None for the "
        "checker's clearance_reach), got " +
        std::to_string(*reach));
  long n = 0;
  const double* s = batchStates(states, n);
  py::array_t<double> out(n);
  double* d = out.mutable_data();
  const GridScene& scene = *c.scene;
  const PlanarCollisionChecker& planar = scene.planarChecker();
  const double r = reach.value_or(0);
  {
    py::gil_scoped_release release;  // `states` stays referenced by the caller's frame
    detail::parallelFor(
        n,
        [&](long begin, long end) {
          for (long i = begin; i < end; ++i) {
            const double x = s[3 * i], y = s[3 * i + 1], theta = s[3 * i + 2];
            if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta))
              d[i] = 0.0;
            else
              d[i] = reach ? planar.clearance(x, y, theta, r) : scene.clearance(x, y, theta);
          }
        },
        threadsFor(n, kClearancesPerThread, threads));
  }
  return out;
}

/// Checker._clearance_loop_seconds (python/bench/bench_clearance.py, not an API): the
/// per-state loop of clearance() on one thread over `states`, timed in C++ alone, so that the
/// bench can tell the binding's cost from the geometry's.
double clearanceLoopSeconds(const Checker& c, const py::array& states) {
  long n = 0;
  const double* s = batchStates(states, n);
  std::vector<double> d(static_cast<std::size_t>(n));
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) d[i] = c.scene->clearance(s[3 * i], s[3 * i + 1], s[3 * i + 2]);
  const auto t1 = std::chrono::steady_clock::now();
  volatile double sink = n ? d[n - 1] : 0.0;  // keeps the loop
  (void)sink;
  return std::chrono::duration<double>(t1 - t0).count();
}

}  // namespace

void bindChecks(py::module_& m) {
  py::class_<Checker>(
      m, "Checker",
      "Validity of poses: the grid's answer, or the exact check in its band. Immutable; "
      "safe to call from several threads")
      .def(py::init([](std::shared_ptr<OverlapGrid> grid, const World& world, const Robot& robot) {
             py::gil_scoped_release release;  // the exact check's index is built here
             return Checker{std::make_shared<const GridScene>(std::move(grid), world, robot)};
           }),
           py::arg("grid"), py::arg("world"), py::arg("robot"),
           "grid must have been built for world and robot (ValueError otherwise)")
      .def(
          "check", &check, py::arg("states"), py::arg("return_source") = false,
          py::arg("threads") = 0u,
          "valid = check(states): an (n, 3) C-contiguous float64 array of (x, y, theta) -> bool "
          "(n,). "
          "With return_source=True, (valid, source) with source uint8 (n,): 0 grid, 1 exact check. "
          "threads 0 = as many as the batch pays for, up to all")
      .def(
          "check_one",
          [](const Checker& c, double x, double y, double theta) {
            AnswerSource a = AnswerSource::Grid;
            const bool ok = c.scene->check(x, y, theta, &a);
            return py::make_tuple(ok, a == AnswerSource::Grid ? 0 : 1);
          },
          py::arg("x"), py::arg("y"), py::arg("theta"),
          "(valid, source) for one pose: GridScene::check called directly")
      .def(
          "clearance", &clearance, py::arg("states"), py::arg("reach") = py::none(),
          py::arg("threads") = 0u,
          "d = clearance(states, reach=None): an (n, 3) C-contiguous float64 array of (x, y, "
          "theta) "
          "-> float64 (n,), the Euclidean distance in metres between the robot placed at each pose "
          "and the obstacles (unsigned, >= 0): 0 when they touch or overlap (collision), exact up "
          "to `reach` and `reach` itself beyond it (a lower bound), +inf with no obstacles. "
          "reach=None: the checker's clearance_reach (GridScene::clearance); math.inf: exact at "
          "any distance. It is the geometry's distance, not the grid's: a pose outside the grid's "
          "box gets its distance although check() calls it invalid. A NaN or infinite coordinate "
          "gives 0. States as for check(); the GIL is released and the batch split over the "
          "threads (threads 0 = as many as the batch pays for)")
      .def(
          "clearance_one",
          [](const Checker& c, double x, double y, double theta, std::optional<double> reach) {
            if (reach && !(std::isfinite(x) && std::isfinite(y) && std::isfinite(theta)))
              return 0.0;
            return reach ? c.scene->planarChecker().clearance(x, y, theta, *reach)
                         : c.scene->clearance(x, y, theta);
          },
          py::arg("x"), py::arg("y"), py::arg("theta"), py::arg("reach") = py::none(),
          "clearance of one pose: GridScene::clearance (or the planar checker's, up to reach) "
          "called directly; 0 for a non-finite pose as in clearance()")
      .def("_clearance_loop_seconds", &clearanceLoopSeconds, py::arg("states"),
           "benchmark hook (bench_clearance.py): the C++ loop of clearance() alone, seconds")
      .def_property_readonly(
          "clearance_reach", [](const Checker& c) { return c.scene->options().clearanceReach; },
          "clearance()'s default reach, metres: twice the robot's radius")
      .def_property_readonly("grid", [](const Checker& c) {
        return std::const_pointer_cast<OverlapGrid>(c.scene->sharedGrid());
      });
}

}  // namespace dmg::python
