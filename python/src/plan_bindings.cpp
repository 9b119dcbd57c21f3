// Planning an SE(2) problem from Python as `dmg plan` does (src/cli/plan_command.cpp): the same
// library calls (checkStartAndGoal, makePlanningContext, solvePlan and drawPlan of
// dmg/ompl/se2/planning.hpp and dmg/io/plan_pictures.hpp), the same defaults (rrtconnect,
// 5 s, the grid cached beside the problem) and the same rules for the grid argument.
//
//   plan(problem)                       a Problem from load_problem
//   plan(map=, robot=, start=, goal=)   `dmg plan --map --robot --start --goal`: the problem
//                                       is problemFromMap's (dmg/io/map_problem.hpp), bounded
//                                       by `volume` or the map's extent
//   grid=None      the CLI's default cache: beside the .cfg, or beside the map and named after
//                  the robot too; rebuilt when missing or stale
//   grid="f.dmgc"  the CLI's --grid: loaded if it fits, built and saved if missing, and a grid
//                  file of another map or robot is refused (ValueError), never overwritten
//   grid=Grid      a grid in memory, used as it is (PlanningOptions::prebuiltGrid)
//
// The GIL is released from the start/goal check to the picture: other Python threads run
// while OMPL plans. Each call has its own context, so calls from several threads are
// independent (two of them building the same missing cache file both build it).
//
// Ctrl-C: Python runs signal handlers only on the main thread (PyErr_CheckSignals is a no-op
// elsewhere, so OMPL's own condition thread could not see one). So a plan() called on the
// main thread solves on a worker thread (solveInterruptibly) while the calling thread waits,
// every kSignalPoll taking the GIL for PyErr_CheckSignals; a raised KeyboardInterrupt
// sets solvePlan's stop flag, planning and simplification end and plan() raises it. A grid
// build is not interrupted: the interrupt is raised when it ends. A plan() on another thread
// solves on that thread as before and is never interrupted (signals go to the main thread).
#include <ompl/util/Console.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bindings.hpp"
#include "dmg/core/planning_limits.hpp"
#include "dmg/io/map_problem.hpp"
#include "dmg/io/plan_pictures.hpp"
#include "dmg/ompl/se2/planning.hpp"

namespace dmg::python {
namespace {

/// The largest picture side plan() draws: 8192² RGB is 200 MB, beyond any screen; a larger
/// max_pixels is refused rather than allocated.
constexpr int kMaxPicturePixels = 8192;

/// How often a plan() on the main thread looks for Ctrl-C: well under the ~0.1 s a person
/// notices. Each look holds the GIL only for PyErr_CheckSignals (microseconds), 20 times a
/// second: a negligible share of other Python threads' time (reasoned, not measured).
constexpr std::chrono::milliseconds kSignalPoll{50};

/// The calling thread is Python's main thread, the one its signal handlers run on.
bool onMainThread() {
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

/// solvePlan on a worker thread while this one (the main thread, GIL released) polls
/// PyErr_CheckSignals. Returns false when a signal handler raised: the Python error is then
/// set, for the caller to throw with the GIL held. solvePlan's own exceptions are rethrown.
bool solveInterruptibly(PlanningContext& c, const std::string& planner, double time, bool simplify,
                        PlanOutcome& outcome) {
  std::atomic<bool> stop{false};
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::exception_ptr error;
  std::thread worker([&] {
    try {
      outcome = solvePlan(c, planner, time, simplify, [&] { return stop.load(); });
    } catch (...) {
      error = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(m);
    done = true;
    cv.notify_one();
  });
  {
    std::unique_lock<std::mutex> lock(m);
    while (!cv.wait_for(lock, kSignalPoll, [&] { return done; }) && !stop) {
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) stop = true;  // the handler's exception is now set
      }
      lock.lock();
    }
    cv.wait(lock, [&] { return done; });  // after a stop: solvePlan returns within a poll
  }
  worker.join();
  if (error) std::rethrow_exception(error);
  return !stop;
}

struct PlanResult {
  std::shared_ptr<const Problem> problem;
  PlanOutcome outcome;
  double gridSeconds = 0;
  bool gridRebuilt = false;
  std::string gridFile, gridReason;
};

py::array_t<double> posesArray(const std::vector<Pose2>& poses) {
  py::array_t<double> a({static_cast<py::ssize_t>(poses.size()), py::ssize_t{3}});
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < poses.size(); ++i)
    d[3 * i] = poses[i].x, d[3 * i + 1] = poses[i].y, d[3 * i + 2] = poses[i].theta;
  return a;
}

void requirePictureSize(int maxPixels) {
  if (maxPixels < 2 || maxPixels > kMaxPicturePixels)
    throw py::value_error("max_pixels: expected a picture side in [2, " +
                          std::to_string(kMaxPicturePixels) + "] pixels, got " +
                          std::to_string(maxPixels));
}

py::array_t<std::uint8_t> pictureArray(const PlanResult& r, int maxPixels) {
  requirePictureSize(maxPixels);
  RgbImage image;
  {
    py::gil_scoped_release release;
    image = planPicture(*r.problem, r.outcome.dense, maxPixels);
  }
  py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(image.height),
                               static_cast<py::ssize_t>(image.width), py::ssize_t{3}});
  std::copy(image.rgb.begin(), image.rgb.end(), a.mutable_data());
  return a;
}

/// A str or os.PathLike as a path string (TypeError otherwise, from os.fspath).
std::string pathOf(const py::object& p) {
  return py::module_::import("os").attr("fspath")(p).cast<std::string>();
}

Problem problemFromArgs(const py::object& problem, const py::object& map, const py::object& robot,
                        const std::optional<std::array<double, 3>>& start,
                        const std::optional<std::array<double, 3>>& goal,
                        const std::optional<std::array<double, 4>>& volume,
                        std::string& cacheStem) {
  if (!problem.is_none()) {
    if (!map.is_none() || !robot.is_none() || start || goal || volume)
      throw py::value_error(
          "plan: expected a problem, or map, robot, start and goal (and optionally volume), "
          "not both");
    if (!py::isinstance<Problem>(problem))
      throw py::type_error("plan: problem: expected a dmg.Problem (from dmg.load_problem), got " +
                           py::str(py::type::of(problem)).cast<std::string>());
    return problem.cast<Problem>();
  }
  if (map.is_none() || robot.is_none())
    throw py::value_error("plan: expected a problem, or map and robot (with start and goal)");
  if (!start || !goal)
    throw py::value_error("plan: map: expected start=(x, y, theta) and goal=(x, y, theta) as well");
  const std::string mapPath = pathOf(map), robotPath = pathOf(robot);
  const auto pose = [](const std::array<double, 3>& v) { return Pose2{v[0], v[1], v[2]}; };
  std::optional<Box2> box;
  if (volume) box = Box2{(*volume)[0], (*volume)[1], (*volume)[2], (*volume)[3]};
  const auto read = [&] {  // as `dmg plan --map` (dmg/io/map_problem.hpp), with the keywords' names
    return mapPlanningProblem(mapPath, robotPath, pose(*start), pose(*goal), box,
                              MapProblemNames{"start", "goal", "volume"});
  };
  cacheStem = mapGridCacheStem(mapPath, robotPath);
  std::error_code ec;
  // readingFile tells a missing file by its path: the robot's when it is the one missing.
  return readingFile(std::filesystem::exists(robotPath, ec) ? mapPath : robotPath, read);
}

PlanResult plan(const py::object& problemArg, const py::object& map, const py::object& robot,
                const std::optional<std::array<double, 3>>& start,
                const std::optional<std::array<double, 3>>& goal,
                const std::optional<std::array<double, 4>>& volume, const std::string& planner,
                double time, const py::object& grid, bool simplify, const py::object& png) {
  // Cheap checks first, before any file is read or grid built (the CLI's order).
  if (const auto known = plannerNames();
      std::find(known.begin(), known.end(), planner) == known.end())
    makePlanner(planner, nullptr);  // throws std::invalid_argument naming the known planners
  requirePlanningSeconds(time, "time");
  const std::optional<std::string> pngPath =
      png.is_none() ? std::nullopt : std::optional(pathOf(png));
  if (pngPath) {  // a typo in the folder should not cost the plan (the write's own rule is later)
    const std::filesystem::path folder = std::filesystem::path(*pngPath).parent_path();
    std::error_code ec;
    if (!folder.empty() && !std::filesystem::is_directory(folder, ec)) {
      PyErr_SetString(PyExc_FileNotFoundError,
                      ("png: " + *pngPath + ": no such folder '" + folder.string() + "'").c_str());
      throw py::error_already_set();
    }
  }
  std::string cacheStem;
  Problem problem = problemFromArgs(problemArg, map, robot, start, goal, volume, cacheStem);

  PlanningOptions options;  // the library's defaults, as `dmg plan` without options
  if (grid.is_none()) {
    if (!cacheStem.empty()) {  // from a map: beside it, named after the robot (the CLI's rule)
      options.gridCache = defaultGridCache(cacheStem, cspaceGrid(problem.bounds, options.grid));
      options.staleGrid = StaleGrid::Rebuild;
    }
  } else if (py::isinstance<OverlapGrid>(grid)) {
    options.prebuiltGrid = grid.cast<std::shared_ptr<OverlapGrid>>();
  } else if (py::isinstance<py::str>(grid) || py::hasattr(grid, "__fspath__")) {
    options.gridCache = pathOf(grid);  // the user's file: StaleGrid::Refuse
  } else {
    throw py::type_error("plan: grid: expected None, a dmg.Grid or a path, got " +
                         py::str(py::type::of(grid)).cast<std::string>());
  }

  PlanResult r;
  const bool interruptible = onMainThread();
  bool interrupted = false;
  try {
    py::gil_scoped_release release;
    // As the CLI: OMPL's info lines are noise here. Once, so that concurrent calls do not
    // race on OMPL's global level, and a level the user sets later stays theirs.
    static std::once_flag quiet;
    std::call_once(quiet, [] { ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN); });
    checkStartAndGoal(problem);  // exactly, before a grid build that can take minutes
    PlanningContext c = makePlanningContext(std::move(problem), options);
    if (interruptible)
      interrupted = !solveInterruptibly(c, planner, time, simplify, r.outcome);
    else
      r.outcome = solvePlan(c, planner, time, simplify);
    r.gridSeconds = c.gridSeconds;
    r.gridRebuilt = c.gridRebuilt;
    r.gridFile = c.gridPath;
    r.gridReason = c.gridReason;
    r.problem = std::make_shared<const Problem>(std::move(c.problem));
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {  // a bad start or goal, a grid file refused
    PyErr_SetString(PyExc_ValueError, e.what());
    throw py::error_already_set();
  }
  if (interrupted) throw py::error_already_set();  // KeyboardInterrupt, with the GIL held
  if (pngPath) writingFile([&] { drawPlan(*r.problem, r.outcome.dense, *pngPath); });
  return r;
}

}  // namespace

void bindPlanning(py::module_& m) {
  py::class_<PlanResult>(m, "PlanResult", "The outcome of dmg.plan (PlanOutcome)")
      .def_property_readonly(
          "solved", [](const PlanResult& r) { return r.outcome.solved; },
          "an exact solution was found (OMPL's approximate solutions count as not solved)")
      .def_property_readonly(
          "path_valid", [](const PlanResult& r) { return r.outcome.pathValid; },
          "the final path passed OMPL's PathGeometric::check()")
      .def_property_readonly(
          "path", [](const PlanResult& r) { return posesArray(r.outcome.path); },
          "float64 (m, 3): the (simplified) solution's waypoints (x, y, theta), as `dmg plan` "
          "prints them; (0, 3) when not solved")
      .def_property_readonly(
          "dense", [](const PlanResult& r) { return posesArray(r.outcome.dense); },
          "float64 (k, 3): the path interpolated at the motion-check resolution, as "
          "`dmg plan --png` draws it")
      .def_property_readonly("length", [](const PlanResult& r) { return r.outcome.length; })
      .def_property_readonly("planner", [](const PlanResult& r) { return r.outcome.planner; })
      .def_property_readonly("solve_seconds",
                             [](const PlanResult& r) { return r.outcome.solveSeconds; })
      .def_property_readonly("simplify_seconds",
                             [](const PlanResult& r) { return r.outcome.simplifySeconds; })
      .def_property_readonly(
          "grid_seconds", [](const PlanResult& r) { return r.gridSeconds; },
          "time to load or build the grid (0 for a Grid passed in)")
      .def_property_readonly("grid_rebuilt", [](const PlanResult& r) { return r.gridRebuilt; })
      .def_property_readonly(
          "grid_file", [](const PlanResult& r) { return r.gridFile; },
          "the grid cache used ('' for a Grid passed in)")
      .def_property_readonly("grid_checks",
                             [](const PlanResult& r) { return r.outcome.gridAnswers; })
      .def_property_readonly("exact_checks",
                             [](const PlanResult& r) { return r.outcome.exactAnswers; })
      .def_property_readonly(
          "problem", [](const PlanResult& r) { return *r.problem; }, "the Problem planned (a copy)")
      .def("picture", &pictureArray, py::arg("max_pixels") = 900,
           "uint8 (h, w, 3) RGB, row 0 at the top: the picture `png=` writes (planPicture), "
           "max_pixels along the longer side")
      .def("__repr__", [](const PlanResult& r) {
        return "<dmg.PlanResult " + r.outcome.planner +
               (r.outcome.solved ? " solved, " : " not solved, ") +
               std::to_string(r.outcome.path.size()) + " waypoints>";
      });

  m.def("plan", &plan, py::arg("problem") = py::none(), py::kw_only(), py::arg("map") = py::none(),
        py::arg("robot") = py::none(), py::arg("start") = py::none(), py::arg("goal") = py::none(),
        py::arg("volume") = py::none(), py::arg("planner") = "rrtconnect", py::arg("time") = 5.0,
        py::arg("grid") = py::none(), py::arg("simplify") = true, py::arg("png") = py::none(),
        "Plans an SE(2) problem as `dmg plan`: plan(problem) or plan(map=, robot=, start=(x, y, "
        "theta), "
        "goal=..., volume=(min_x, min_y, max_x, max_y) = the map's extent). planner: one of "
        "dmg.planner_names(); time: the limit in seconds; grid: None (cached beside the problem or "
        "map, as the CLI), a path (the CLI's --grid) or a dmg.Grid; simplify=False keeps the "
        "planner's raw path; png: a file to draw the plan in. A bad start or goal, an unknown "
        "planner or a refused grid file raises ValueError. The GIL is released while it plans; on "
        "the main thread, Ctrl-C stops it within ~0.1 s and raises KeyboardInterrupt");
  m.def("planner_names", &plannerNames, "The planner names plan() accepts (this build's OMPL)");
}

}  // namespace dmg::python
